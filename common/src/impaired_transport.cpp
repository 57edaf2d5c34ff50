#include "common/impaired_transport.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fastdds/rtps/common/LocatorList.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

namespace neuroloco::dds {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorsIterator;
using eprosima::fastrtps::rtps::octet;
using eprosima::fastrtps::rtps::SenderResource;

// ---------------------------------------------------------------------------------------------------------------
// The spec

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

double parse_number(const std::string& key, const std::string& value) {
  const std::string what = "impairment '" + key + "=" + value + "'";
  if (value.empty()) throw std::invalid_argument(what + ": no value");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(what + ": not a finite number");
  return v;
}

std::uint64_t parse_seed(const std::string& value) {
  const std::string what = "impairment 'seed=" + value + "'";
  if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument(what + ": not a non-negative integer");
  errno = 0;
  const unsigned long long v = std::strtoull(value.c_str(), nullptr, 10);
  if (errno == ERANGE) throw std::invalid_argument(what + ": out of range of a 64-bit seed");
  return static_cast<std::uint64_t>(v);
}

}  // namespace

Impairment parse_impairment(const std::string& spec) {
  Impairment imp;
  if (trim(spec).empty()) return imp;
  std::set<std::string> seen;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = spec.find(',', start);
    const std::string item = trim(spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item.empty()) throw std::invalid_argument("impairment '" + spec + "': empty item (stray comma?)");
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("impairment item '" + item + "' is not key=value (keys: delay_ms, jitter_ms, loss, seed)");
    const std::string key = trim(item.substr(0, eq));
    const std::string value = trim(item.substr(eq + 1));
    if (!seen.insert(key).second) throw std::invalid_argument("impairment key '" + key + "' given twice");
    if (key == "delay_ms") {
      imp.delay_ms = parse_number(key, value);
      if (imp.delay_ms < 0) throw std::invalid_argument("impairment 'delay_ms=" + value + "': a delay cannot be negative");
    } else if (key == "jitter_ms") {
      imp.jitter_ms = parse_number(key, value);
      if (imp.jitter_ms < 0) throw std::invalid_argument("impairment 'jitter_ms=" + value + "': a jitter cannot be negative");
    } else if (key == "loss") {
      imp.loss = parse_number(key, value);
      if (imp.loss < 0 || imp.loss > 1) throw std::invalid_argument("impairment 'loss=" + value + "': not a probability in [0, 1]");
    } else if (key == "seed") {
      imp.seed = parse_seed(value);
    } else {
      throw std::invalid_argument("impairment key '" + key + "' is unknown (keys: delay_ms, jitter_ms, loss, seed)");
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return imp;
}

std::string to_string(const Impairment& imp) {
  std::ostringstream s;
  s << "delay_ms=" << imp.delay_ms << ",jitter_ms=" << imp.jitter_ms << ",loss=" << imp.loss << ",seed=" << imp.seed;
  return s.str();
}

// ---------------------------------------------------------------------------------------------------------------
// The schedule

ImpairmentSchedule::ImpairmentSchedule(const Impairment& impairment) : impairment_(impairment), state_(impairment.seed) {}

double ImpairmentSchedule::uniform() {
  // splitmix64 (Steele, Lea and Flood 2014): a full-period 64-bit stream, the same everywhere.
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

ImpairmentSchedule::Decision ImpairmentSchedule::next() {
  Decision d;
  d.drop = uniform() < impairment_.loss;  // loss 0: never; loss 1: always (uniform() < 1)
  double ms = impairment_.delay_ms;
  if (impairment_.jitter_ms > 0) ms += uniform() * impairment_.jitter_ms;  // drawn for dropped ones too
  d.delay = std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(ms * 1e6)));
  return d;
}

// ---------------------------------------------------------------------------------------------------------------
// Counts

ImpairmentCounts ImpairmentStats::counts() const {
  ImpairmentCounts c;
  c.sent = sent.load();
  c.dropped = dropped.load();
  c.delayed = delayed.load();
  c.delivered = delivered.load();
  c.discarded = discarded.load();
  c.overflowed = overflowed.load();
  return c;
}

namespace {
ImpairmentStats& totals() {
  static ImpairmentStats t;
  return t;
}
}  // namespace

const ImpairmentStats& impairment_totals() { return totals(); }

// ---------------------------------------------------------------------------------------------------------------
// The descriptor

namespace {
std::shared_ptr<rtps::TransportDescriptorInterface> or_udpv4(std::shared_ptr<rtps::TransportDescriptorInterface> d) {
  return d ? d : std::make_shared<rtps::UDPv4TransportDescriptor>();
}
}  // namespace

ImpairedTransportDescriptor::ImpairedTransportDescriptor(const Impairment& imp,
                                                         std::shared_ptr<rtps::TransportDescriptorInterface> low_level)
    : ChainingTransportDescriptor(or_udpv4(std::move(low_level))), impairment(imp) {}

rtps::TransportInterface* ImpairedTransportDescriptor::create_transport() const { return new ImpairedTransport(*this); }

// ---------------------------------------------------------------------------------------------------------------
// The transport

namespace {

// The one sender resource a participant gets from an impaired transport: it hands every send to the transport
// (which drops, queues or sends it through the lower channels it owns).
class ImpairedSenderResource : public SenderResource {
 public:
  explicit ImpairedSenderResource(ImpairedTransport& transport) : SenderResource(transport.kind()), owner_(&transport) {
    clean_up = [] {};
    send_lambda_ = [t = &transport](const octet* data, uint32_t size, LocatorsIterator* begin, LocatorsIterator* end,
                                    const std::chrono::steady_clock::time_point& timeout) {
      return t->send(nullptr, data, size, begin, end, timeout);
    };
  }
  const ImpairedTransport* owner() const { return owner_; }

 private:
  const ImpairedTransport* owner_;
};

}  // namespace

ImpairedTransport::ImpairedTransport(const ImpairedTransportDescriptor& descriptor)
    : ChainingTransport(descriptor),
      configuration_(descriptor),
      stats_(descriptor.stats ? descriptor.stats : std::make_shared<ImpairmentStats>()),
      schedule_(descriptor.impairment) {
  if (configuration_.impairment.delays()) thread_ = std::thread(&ImpairedTransport::run, this);
}

ImpairedTransport::~ImpairedTransport() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
    count(&ImpairmentStats::discarded, queue_.size());
    queue_.clear();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  // Our lower channels close now, while the lower transport (a base-class member) still exists.
  std::lock_guard<std::mutex> lock(out_mutex_);
  out_.clear();
}

void ImpairedTransport::count(std::atomic<std::uint64_t> ImpairmentStats::*counter, std::uint64_t n) {
  if (n == 0) return;
  ((*stats_).*counter).fetch_add(n, std::memory_order_relaxed);
  (totals().*counter).fetch_add(n, std::memory_order_relaxed);
}

bool ImpairedTransport::OpenOutputChannel(rtps::SendResourceList& sender_resource_list, const Locator_t& locator) {
  if (!IsLocatorSupported(locator)) return false;
  {
    // The lower transport opens its sockets into our own list (once; later calls find them there and add only
    // what a new network interface needs).
    std::lock_guard<std::mutex> lock(out_mutex_);
    if (!low_level_transport_->OpenOutputChannel(out_, locator)) return false;
  }
  for (const auto& r : sender_resource_list) {
    const auto* ours = dynamic_cast<const ImpairedSenderResource*>(r.get());
    if (ours && ours->owner() == this) return true;
  }
  sender_resource_list.emplace_back(new ImpairedSenderResource(*this));
  return true;
}

bool ImpairedTransport::send(SenderResource* /*low_sender_resource*/, const octet* send_buffer,
                             uint32_t send_buffer_size, LocatorsIterator* destination_locators_begin,
                             LocatorsIterator* destination_locators_end,
                             const std::chrono::steady_clock::time_point& timeout) {
  count(&ImpairmentStats::sent);
  const Clock::time_point now = Clock::now();
  ImpairmentSchedule::Decision d;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    d = schedule_.next();
  }
  if (d.drop) {
    count(&ImpairmentStats::dropped);
    return true;  // as a lossy network would: the sender does not know
  }
  // The destinations are iterators into the caller's lists, valid only during this call: copy them.
  std::vector<Locator_t> destinations;
  for (LocatorsIterator& it = *destination_locators_begin; it != *destination_locators_end; ++it)
    destinations.push_back(*it);

  if (!configuration_.impairment.delays()) {
    deliver(send_buffer, send_buffer_size, destinations, timeout);
    return true;
  }
  Datagram g;
  g.data.assign(send_buffer, send_buffer + send_buffer_size);
  g.destinations = std::move(destinations);
  g.budget = std::min(std::max(timeout - now, Clock::duration::zero()),
                      std::chrono::duration_cast<Clock::duration>(std::chrono::seconds(1)));
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (stopping_) {
      count(&ImpairmentStats::discarded);
      return true;
    }
    if (queue_.size() >= kMaxQueued) {
      count(&ImpairmentStats::overflowed);
      return true;
    }
    queue_.emplace(std::make_pair(now + d.delay, next_order_++), std::move(g));
  }
  count(&ImpairmentStats::delayed);
  wake_.notify_one();
  return true;
}

void ImpairedTransport::deliver(const octet* data, uint32_t size, const std::vector<Locator_t>& destinations,
                                Clock::time_point timeout) {
  std::lock_guard<std::mutex> lock(out_mutex_);
  // As the participant does with its own list: every lower channel gets the datagram and the destinations, and
  // sends to those it serves (UDPv4: one socket for unicast, one per interface for multicast).
  for (const auto& r : out_) {
    rtps::Locators begin(destinations.cbegin());
    rtps::Locators end(destinations.cend());
    r->send(data, size, &begin, &end, timeout);
  }
  count(&ImpairmentStats::delivered);
}

void ImpairedTransport::run() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  while (!stopping_) {
    if (queue_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const Clock::time_point due = queue_.begin()->first.first;
    if (Clock::now() < due) {
      wake_.wait_until(lock, due);  // a datagram queued meanwhile with an earlier due time wakes us too
      continue;
    }
    auto node = queue_.extract(queue_.begin());
    lock.unlock();
    const Datagram& g = node.mapped();
    deliver(g.data.data(), static_cast<uint32_t>(g.data.size()), g.destinations, Clock::now() + g.budget);
    lock.lock();
  }
}

void ImpairedTransport::receive(rtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
                                uint32_t receive_buffer_size, const Locator_t& local_locator,
                                const Locator_t& remote_locator) {
  // Incoming datagrams are not impaired: each side impairs what it sends.
  next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
}

}  // namespace neuroloco::dds
