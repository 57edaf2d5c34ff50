// The impaired transport (common/impaired_transport.hpp): its spec parser, its seeded schedule, the transport
// alone against a plain UDP socket (what the schedule keeps arrives, in order, no sooner than the delay), and
// two DDS participants of this process, the writer's impaired, with best-effort endpoints so that nothing is
// repaired: the measured loss is the configured one within a binomial tolerance, and the delay is seen in the
// one-way latency. Only properties are asserted, never how fast this machine is.
#include <gtest/gtest.h>

#include <algorithm>
#include <arpa/inet.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <netinet/in.h>
#include <stdexcept>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/rtps/common/LocatorList.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds.hpp"
#include "common/impaired_transport.hpp"
#include "neurolocoPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using neuroloco::dds::Impairment;
using neuroloco::dds::ImpairedTransportDescriptor;
using neuroloco::dds::ImpairmentCounts;
using neuroloco::dds::ImpairmentSchedule;
using neuroloco::dds::parse_impairment;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

constexpr int kDomain = 100;  // below the ephemeral port range, beside the runs' 1-99; the system tests use 215-232

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Waits until the writer matches a reader and the reader a writer, at most `timeout`; whether both did.
bool wait_both_matched(fdds::DataWriter* writer, fdds::DataReader* reader, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto both = [&] { return neuroloco::dds::matched_readers(writer) >= 1 && neuroloco::dds::matched_writers(reader) >= 1; };
  while (!both() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return both();
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ------------------------------------------------------------------------------------------------------------
// The spec

TEST(ImpairmentSpec, ParsesGoodSpecs) {
  const Impairment none = parse_impairment("");
  EXPECT_EQ(none.delay_ms, 0);
  EXPECT_EQ(none.jitter_ms, 0);
  EXPECT_EQ(none.loss, 0);
  EXPECT_EQ(none.seed, 1u);
  EXPECT_FALSE(none.delays());
  EXPECT_EQ(parse_impairment("   ").loss, 0);

  const Impairment a = parse_impairment("delay_ms=5,loss=0.05,seed=3");
  EXPECT_DOUBLE_EQ(a.delay_ms, 5);
  EXPECT_DOUBLE_EQ(a.jitter_ms, 0);
  EXPECT_DOUBLE_EQ(a.loss, 0.05);
  EXPECT_EQ(a.seed, 3u);
  EXPECT_TRUE(a.delays());

  const Impairment b = parse_impairment(" seed = 18446744073709551615 , jitter_ms=2.5 ,loss=1, delay_ms=0 ");
  EXPECT_EQ(b.seed, 18446744073709551615ULL);
  EXPECT_DOUBLE_EQ(b.jitter_ms, 2.5);
  EXPECT_DOUBLE_EQ(b.loss, 1);
  EXPECT_TRUE(b.delays());
  EXPECT_DOUBLE_EQ(parse_impairment("loss=0").loss, 0);
  EXPECT_DOUBLE_EQ(parse_impairment("delay_ms=1e1").delay_ms, 10);

  // What to_string writes, parse_impairment reads back.
  const Impairment c = parse_impairment(neuroloco::dds::to_string(a));
  EXPECT_DOUBLE_EQ(c.delay_ms, a.delay_ms);
  EXPECT_DOUBLE_EQ(c.loss, a.loss);
  EXPECT_EQ(c.seed, a.seed);
}

TEST(ImpairmentSpec, RefusesBadSpecsNamingTheItem) {
  struct Bad {
    const char* spec;
    const char* named;  // what the message must contain
  };
  const Bad bad[] = {
      {"latency=5", "latency"},          // unknown key
      {"delay_ms", "delay_ms"},          // no '='
      {"delay_ms=", "delay_ms"},         // no value
      {"delay_ms=abc", "delay_ms=abc"},  // not a number
      {"delay_ms=5ms", "delay_ms=5ms"},  // trailing garbage
      {"delay_ms=nan", "delay_ms=nan"},  // not finite
      {"jitter_ms=inf", "jitter_ms=inf"},
      {"delay_ms=-1", "delay_ms=-1"},    // negative delay
      {"jitter_ms=-0.5", "jitter_ms"},   // negative jitter
      {"loss=1.5", "loss=1.5"},          // not a probability
      {"loss=-0.1", "loss=-0.1"},
      {"seed=-3", "seed=-3"},            // not a non-negative integer
      {"seed=1.5", "seed=1.5"},
      {"seed=99999999999999999999", "seed"},  // out of 64 bits
      {"loss=0.1,,delay_ms=5", "empty item"},
      {"loss=0.1,", "empty item"},
      {"loss=0.1,loss=0.2", "twice"},
  };
  for (const Bad& b : bad) {
    try {
      parse_impairment(b.spec);
      ADD_FAILURE() << "accepted '" << b.spec << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.named), std::string::npos) << b.spec << " -> " << e.what();
    }
  }
}

// ------------------------------------------------------------------------------------------------------------
// The schedule

std::vector<bool> drops(const Impairment& imp, int n) {
  ImpairmentSchedule s(imp);
  std::vector<bool> d;
  for (int i = 0; i < n; ++i) d.push_back(s.next().drop);
  return d;
}

TEST(ImpairmentSchedule, SameSeedSameDropsOtherSeedOthers) {
  Impairment imp;
  imp.loss = 0.2;
  imp.seed = 3;
  const std::vector<bool> a = drops(imp, 10000), b = drops(imp, 10000);
  EXPECT_EQ(a, b);
  imp.seed = 4;
  EXPECT_NE(a, drops(imp, 10000));
  // The fraction dropped is the loss, within 5 binomial standard deviations.
  const double frac = static_cast<double>(std::count(a.begin(), a.end(), true)) / 10000.0;
  EXPECT_NEAR(frac, 0.2, 5 * std::sqrt(0.2 * 0.8 / 10000));

  imp.loss = 0;
  const std::vector<bool> never = drops(imp, 1000);
  EXPECT_EQ(std::count(never.begin(), never.end(), true), 0);
  imp.loss = 1;
  const std::vector<bool> always = drops(imp, 1000);
  EXPECT_EQ(std::count(always.begin(), always.end(), true), 1000);
}

TEST(ImpairmentSchedule, DelaysAreTheDelayPlusJitterWithinItsRange) {
  Impairment imp;
  imp.delay_ms = 5;
  imp.jitter_ms = 2;
  imp.seed = 7;
  ImpairmentSchedule s(imp), t(imp);
  double lo = 1e9, hi = 0;
  for (int i = 0; i < 5000; ++i) {
    const auto d = s.next();
    EXPECT_EQ(d.delay, t.next().delay);
    const double ms = std::chrono::duration<double, std::milli>(d.delay).count();
    lo = std::min(lo, ms);
    hi = std::max(hi, ms);
  }
  EXPECT_GE(lo, 5.0);
  EXPECT_LT(hi, 7.0 + 1e-6);
  EXPECT_LT(lo, 5.1);  // the jitter spreads over its range
  EXPECT_GT(hi, 6.9);
}

// ------------------------------------------------------------------------------------------------------------
// The transport alone, sending to a plain UDP socket on the loopback

struct UdpSink {
  int fd = -1;
  std::uint16_t port = 0;
  UdpSink() {
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("bind");
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    timeval tv{0, 300000};  // a receive gives up after 300 ms of silence
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~UdpSink() { close(fd); }
  Locator_t locator() const {
    Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(l, 127, 0, 0, 1);
    l.port = port;
    return l;
  }
};

struct Probe {
  std::uint32_t index;
  std::int64_t sent_ns;
};

TEST(ImpairedTransport, DeliversWhatTheScheduleKeepsInOrderAfterTheDelay) {
  Impairment imp;
  imp.delay_ms = 5;
  imp.loss = 0.3;
  imp.seed = 11;
  ImpairedTransportDescriptor desc(imp);
  std::unique_ptr<rtps::TransportInterface> transport(desc.create_transport());
  ASSERT_TRUE(transport->init());

  UdpSink sink;
  const std::vector<Locator_t> dest{sink.locator()};
  rtps::SendResourceList resources;
  ASSERT_TRUE(transport->OpenOutputChannel(resources, dest[0]));
  ASSERT_TRUE(transport->OpenOutputChannel(resources, dest[0]));
  ASSERT_EQ(resources.size(), 1u) << "a participant gets one resource of the impaired transport";

  std::vector<Probe> got;
  std::int64_t late_ns_min = INT64_MAX;
  std::thread receiver([&] {
    Probe p;
    while (recv(sink.fd, &p, sizeof p, 0) == static_cast<ssize_t>(sizeof p)) {
      late_ns_min = std::min(late_ns_min, now_ns() - p.sent_ns);
      got.push_back(p);
    }
  });
  const std::uint32_t n = 300;
  for (std::uint32_t i = 0; i < n; ++i) {
    const Probe p{i, now_ns()};
    rtps::Locators b(dest.cbegin()), e(dest.cend());
    EXPECT_TRUE(resources[0]->send(reinterpret_cast<const octet*>(&p), sizeof p, &b, &e,
                                   std::chrono::steady_clock::now() + 100ms));
    if (i % 20 == 0) std::this_thread::sleep_for(1ms);  // keep well inside the socket's receive buffer
  }
  receiver.join();

  std::vector<std::uint32_t> expected, received;
  ImpairmentSchedule schedule(imp);
  for (std::uint32_t i = 0; i < n; ++i)
    if (!schedule.next().drop) expected.push_back(i);
  for (const Probe& p : got) received.push_back(p.index);
  EXPECT_EQ(received, expected) << "exactly the datagrams the seeded schedule keeps, in the order sent";
  EXPECT_GE(late_ns_min, 5'000'000) << "none before its delay";

  const ImpairmentCounts c = desc.stats->counts();
  EXPECT_EQ(c.sent, n);
  EXPECT_EQ(c.dropped, n - expected.size());
  EXPECT_EQ(c.delayed, expected.size());
  EXPECT_EQ(c.delivered, expected.size());
  EXPECT_EQ(c.discarded, 0u);
  resources.clear();
  transport.reset();
}

TEST(ImpairedTransport, DestructionWithDatagramsQueuedDiscardsThemPromptly) {
  Impairment imp;
  imp.delay_ms = 10000;
  ImpairedTransportDescriptor desc(imp);
  std::unique_ptr<rtps::TransportInterface> transport(desc.create_transport());
  ASSERT_TRUE(transport->init());
  UdpSink sink;
  const std::vector<Locator_t> dest{sink.locator()};
  rtps::SendResourceList resources;
  ASSERT_TRUE(transport->OpenOutputChannel(resources, dest[0]));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t i = 0; i < 10; ++i) {
    const Probe p{i, now_ns()};
    rtps::Locators b(dest.cbegin()), e(dest.cend());
    resources[0]->send(reinterpret_cast<const octet*>(&p), sizeof p, &b, &e, std::chrono::steady_clock::now() + 100ms);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s) << "send() does not wait for the delay";
  resources.clear();
  transport.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s) << "the delivery thread is joined at once";
  const ImpairmentCounts c = desc.stats->counts();
  EXPECT_EQ(c.delayed, 10u);
  EXPECT_EQ(c.discarded, 10u);
  EXPECT_EQ(c.delivered, 0u);
}

// ------------------------------------------------------------------------------------------------------------
// Two DDS participants in this process: the writer's transport impaired, best-effort endpoints

void intraprocess_off() {
  // Participants of one process otherwise hand samples over in memory, past every transport.
  eprosima::fastrtps::LibrarySettingsAttributes att;
  att.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
}

class Collector : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    neuroloco::msg::LegSensor s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const double ms = static_cast<double>(now_ns() - s.stamp_ns()) / 1e6;
      std::lock_guard<std::mutex> lock(mutex);
      ticks.push_back(s.tick());
      latency_ms.push_back(ms);
    }
  }
  std::mutex mutex;
  std::vector<std::uint32_t> ticks;
  std::vector<double> latency_ms;
};

struct Measured {
  std::size_t written = 0, received = 0;
  bool in_order = true;
  std::uint32_t first_tick = 0;  // the first sample received
  std::uint32_t longest_gap = 0;  // the longest run of consecutive samples missing
  double median_ms = NAN, min_ms = NAN;
  ImpairmentCounts counts;
};

fdds::DomainParticipant* participant(const char* name, std::shared_ptr<rtps::TransportDescriptorInterface> t) {
  auto* f = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos q;
  f->get_default_participant_qos(q);
  q.name(name);
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.push_back(std::move(t));
  return f->create_participant(kDomain, q);
}

void remove(fdds::DomainParticipant* p) {
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

Measured run_pair(const Impairment& imp, std::size_t samples, std::chrono::microseconds period) {
  static int serial = 0;
  const std::string topic_name = "impair_test/" + std::to_string(getpid()) + "/" + std::to_string(serial++);
  intraprocess_off();
  Measured m;
  auto desc = std::make_shared<ImpairedTransportDescriptor>(imp);
  // The reader's socket holds every sample of a run (4 MB, this machine's rmem_max), so that a reader thread
  // descheduled on a loaded machine loses nothing the impairment did not drop.
  auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
  udp->receiveBufferSize = 4u << 20;
  fdds::DomainParticipant* rp = participant("impair_reader", udp);
  fdds::DomainParticipant* wp = participant("impair_writer", desc);
  if (!rp || !wp) throw std::runtime_error("cannot create the participants");
  Collector collector;
  {
    fdds::TypeSupport type(new neuroloco::msg::LegSensorPubSubType());
    type.register_type(rp);
    type.register_type(wp);
    fdds::Topic* rt = rp->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Topic* wt = wp->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    rq.data_sharing().off();
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 8;
    wq.data_sharing().off();
    fdds::DataReader* reader = rp->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(rt, rq, &collector);
    fdds::DataWriter* writer = wp->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(wt, wq);
    if (!reader || !writer) throw std::runtime_error("cannot create the endpoints");

    // Both sides matched (discovery itself goes through the impaired writer side; it is repaired, being reliable).
    if (!wait_both_matched(writer, reader, 8s)) {
      remove(wp);
      remove(rp);
      throw std::runtime_error("the participants did not match");
    }
    for (std::size_t i = 0; i < samples; ++i) {
      neuroloco::msg::LegSensor s;
      s.tick(static_cast<std::uint32_t>(i));
      s.stamp_ns(now_ns());
      writer->write(&s);
      std::this_thread::sleep_for(period);
    }
    m.written = samples;
    // Until nothing has come for a while (everything delayed is due by then).
    std::size_t last = SIZE_MAX;
    while (true) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100) +
                                  std::chrono::milliseconds(static_cast<int>(imp.delay_ms + imp.jitter_ms)));
      std::lock_guard<std::mutex> lock(collector.mutex);
      if (collector.ticks.size() == last) break;
      last = collector.ticks.size();
    }
  }
  m.counts = desc->stats->counts();
  remove(wp);
  remove(rp);
  std::lock_guard<std::mutex> lock(collector.mutex);
  m.received = collector.ticks.size();
  m.in_order = std::is_sorted(collector.ticks.begin(), collector.ticks.end()) &&
               std::adjacent_find(collector.ticks.begin(), collector.ticks.end()) == collector.ticks.end();
  if (!collector.ticks.empty()) m.first_tick = collector.ticks.front();
  for (std::size_t i = 1; i < collector.ticks.size(); ++i)
    m.longest_gap = std::max(m.longest_gap, collector.ticks[i] - collector.ticks[i - 1] - 1);
  m.median_ms = median(collector.latency_ms);
  if (!collector.latency_ms.empty())
    m.min_ms = *std::min_element(collector.latency_ms.begin(), collector.latency_ms.end());
  return m;
}

TEST(ImpairedTransportDds, MeasuredLossIsTheConfiguredLoss) {
  Impairment imp;
  imp.loss = 0.2;
  imp.seed = 5;
  const std::size_t n = 2000;
  const Measured m = run_pair(imp, n, 400us);
  const double loss = 1.0 - static_cast<double>(m.received) / static_cast<double>(n);
  const double sigma = std::sqrt(0.2 * 0.8 / static_cast<double>(n));
  std::cout << "loss=0.2 over " << n << " best-effort samples: received " << m.received << ", measured loss " << loss
            << " (binomial sigma " << sigma << "); transport: sent " << m.counts.sent << ", dropped "
            << m.counts.dropped << " ("
            << static_cast<double>(m.counts.dropped) / static_cast<double>(std::max<std::uint64_t>(m.counts.sent, 1))
            << "); first sample received " << m.first_tick << ", longest run missing " << m.longest_gap << std::endl;
  EXPECT_NEAR(loss, 0.2, 4.5 * sigma) << "a run of " << m.longest_gap
                                      << " samples missing is not the impairment's if it is much above 10";
  EXPECT_TRUE(m.in_order);
  EXPECT_GE(m.counts.sent, n);
  EXPECT_EQ(m.counts.delayed, 0u);
  EXPECT_EQ(m.counts.dropped + m.counts.delivered, m.counts.sent);
}

TEST(ImpairedTransportDds, DelayShowsInTheOneWayLatency) {
  Impairment none;
  const Measured base = run_pair(none, 200, 2ms);
  Impairment imp;
  imp.delay_ms = 20;
  const Measured delayed = run_pair(imp, 200, 2ms);
  std::cout << "one-way latency, median (min): no impairment " << base.median_ms << " ms (" << base.min_ms
            << "), delay_ms=20 " << delayed.median_ms << " ms (" << delayed.min_ms << "); received " << base.received
            << " and " << delayed.received << " of 200" << std::endl;
  EXPECT_EQ(base.received, 200u);
  EXPECT_EQ(delayed.received, 200u);
  EXPECT_TRUE(delayed.in_order);
  EXPECT_GE(delayed.min_ms, 20.0) << "no sample before its delay";
  EXPECT_GE(delayed.median_ms, 20.0);
  // Against the same exchange without impairment, measured just before on the same machine (so a loaded machine
  // shifts both): the delay is added once (20 ms, not 40), and without it the latency is well below the delay.
  EXPECT_LT(delayed.median_ms - base.median_ms, 30.0) << "the delay is applied once";
  EXPECT_LT(base.median_ms, delayed.median_ms - 10.0) << "without impairment the latency is below the delay";
  EXPECT_GE(delayed.counts.delayed, 200u);
}

// ------------------------------------------------------------------------------------------------------------
// Selection by the environment (common/dds.cpp)

struct EnvGuard {
  ~EnvGuard() {
    unsetenv("NEUROLOCO_TRANSPORT");
    unsetenv("NEUROLOCO_IMPAIR");
  }
};

std::string error_of(neuroloco::dds::Transport t) {
  try {
    neuroloco::dds::Node node("impair_env", kDomain, t);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ImpairedTransportEnv, SelectsTheTransportOrNamesWhatIsWrong) {
  EnvGuard guard;
  using neuroloco::dds::Transport;
  setenv("NEUROLOCO_TRANSPORT", "netem", 1);
  const std::string unknown = error_of(Transport::kDefault);
  EXPECT_NE(unknown.find("NEUROLOCO_TRANSPORT"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("builtin, shm, udp, impaired"), std::string::npos) << unknown;
  EXPECT_EQ(error_of(Transport::kUdp), "") << "an explicit transport ignores the environment";

  setenv("NEUROLOCO_TRANSPORT", "impaired", 1);
  setenv("NEUROLOCO_IMPAIR", "loss=2", 1);
  const std::string bad = error_of(Transport::kDefault);
  EXPECT_NE(bad.find("NEUROLOCO_IMPAIR"), std::string::npos) << bad;
  EXPECT_NE(bad.find("loss=2"), std::string::npos) << bad;

  setenv("NEUROLOCO_IMPAIR", "delay_ms=1,loss=0.5,seed=9", 1);
  const std::uint64_t before = neuroloco::dds::impairment_totals().counts().sent;
  {
    neuroloco::dds::Node node("impair_env", kDomain);
    // The participant announces itself at once, through the impaired transport.
    const auto deadline = std::chrono::steady_clock::now() + 3s;
    while (neuroloco::dds::impairment_totals().counts().sent == before && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(10ms);
  }
  EXPECT_GT(neuroloco::dds::impairment_totals().counts().sent, before);

  for (const char* ok : {"builtin", "shm", "udp"}) {
    setenv("NEUROLOCO_TRANSPORT", ok, 1);
    EXPECT_EQ(error_of(Transport::kDefault), "") << ok;
  }
}

}  // namespace

namespace {

// The ports of domains 102-214 lie within Linux's default ephemeral range, where any program's socket can take one
// at random; the runs' domains (1-99), this file's (100) and the system tests' (215-232) are clear of it.
TEST(DdsDomain, PortsWithinTheEphemeralRangeAreNamed) {
  using neuroloco::dds::ephemeral_port_warning;
  const int lo = 32768, hi = 60999;  // Linux's default /proc/sys/net/ipv4/ip_local_port_range
  for (int d = 0; d <= 100; ++d) EXPECT_EQ(ephemeral_port_warning(d, lo, hi), "") << d;
  for (int d = 215; d <= 232; ++d) EXPECT_EQ(ephemeral_port_warning(d, lo, hi), "") << d;
  for (int d = 102; d <= 214; ++d) EXPECT_NE(ephemeral_port_warning(d, lo, hi), "") << d;
  const std::string w = ephemeral_port_warning(150, lo, hi);
  EXPECT_NE(w.find("44900-45149"), std::string::npos) << w;
  EXPECT_NE(w.find("32768-60999"), std::string::npos) << w;
  EXPECT_EQ(ephemeral_port_warning(150, 1024, 4999), "") << "a machine whose range is elsewhere";
}

TEST(DdsDomain, TheEnvironmentsDomainIsReadOrRefusedByName) {
  using neuroloco::dds::default_domain;
  unsetenv("NEUROLOCO_DOMAIN");
  EXPECT_EQ(default_domain(), 0);
  setenv("NEUROLOCO_DOMAIN", "42", 1);
  EXPECT_EQ(default_domain(), 42);
  for (const char* bad : {"999", "-1", "abc", "4x"}) {
    setenv("NEUROLOCO_DOMAIN", bad, 1);
    try {
      default_domain();
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("NEUROLOCO_DOMAIN='") + bad + "' is not a DDS domain id (0-232)"),
                std::string::npos)
          << e.what();
    }
  }
  unsetenv("NEUROLOCO_DOMAIN");
}

}  // namespace

namespace {

using neuroloco::dds::Discovery;

TEST(DdsDiscovery, ValuesReadBackAndBadOnesAreNamed) {
  using neuroloco::dds::parse_discovery;
  EXPECT_EQ(parse_discovery("").kind, Discovery::Kind::kDefault);
  EXPECT_EQ(parse_discovery("loopback").kind, Discovery::Kind::kLoopback);
  const Discovery d = parse_discovery("peers:simulator,,leg_rf,10.0.0.7");
  EXPECT_EQ(d.kind, Discovery::Kind::kPeers);
  EXPECT_EQ(d.hosts, (std::vector<std::string>{"simulator", "leg_rf", "10.0.0.7"}));
  for (const char* v : {"", "loopback", "peers:simulator,leg_rf,10.0.0.7"})
    EXPECT_EQ(neuroloco::dds::to_string(parse_discovery(v)), v);
  for (const char* bad : {"multicast", "peers:", "peers:,", "Loopback", "peers"}) {
    try {
      parse_discovery(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("peers:HOST"), std::string::npos) << e.what();
    }
  }
  setenv(neuroloco::dds::kDiscoveryVariable, "multicast", 1);
  EXPECT_THROW(neuroloco::dds::discovery_from_env(), std::runtime_error);
  unsetenv(neuroloco::dds::kDiscoveryVariable);
  EXPECT_EQ(neuroloco::dds::discovery_from_env().kind, Discovery::Kind::kDefault);
}

// Two participants that discover by unicast alone, to the hosts named (a name that does not resolve is left out),
// find each other and match; neither has a multicast discovery locator.
TEST(DdsDiscovery, PeersByUnicastAloneFindEachOther) {
  using namespace std::chrono_literals;
  const Discovery a_peers = neuroloco::dds::parse_discovery("peers:no-such-host.invalid,127.0.0.1");
  const Discovery b_peers = neuroloco::dds::parse_discovery("peers:localhost");
  neuroloco::dds::Node a("discovery_a", kDomain, neuroloco::dds::Transport::kUdp, "", a_peers);
  neuroloco::dds::Node b("discovery_b", kDomain, neuroloco::dds::Transport::kUdp, "", b_peers);
  for (const auto* n : {&a, &b}) {
    const auto q = n->participant()->get_qos();
    EXPECT_TRUE(q.wire_protocol().builtin.metatrafficMulticastLocatorList.empty()) << n->name();
    EXPECT_FALSE(q.wire_protocol().builtin.initialPeersList.empty()) << n->name();
  }
  const std::string topic = "test/discovery_peers/" + std::to_string(getpid());
  auto* w = a.writer(a.topic<neuroloco::msg::LegSensorPubSubType>(topic), neuroloco::dds::Role::kTick);
  auto* r = b.reader(b.topic<neuroloco::msg::LegSensorPubSubType>(topic), neuroloco::dds::Role::kTick);
  // An upper bound only a real failure reaches: discovery is one announcement away.
  wait_both_matched(w, r, 20s);
  EXPECT_EQ(neuroloco::dds::matched_readers(w), 1);
  EXPECT_EQ(neuroloco::dds::matched_writers(r), 1);
}

}  // namespace
