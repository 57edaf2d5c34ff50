#include "common/dds.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <arpa/inet.h>
#include <netdb.h>
#include <unistd.h>

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/PortParameters.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "common/impaired_transport.hpp"
#include "common/legs.hpp"
#include "common/process.hpp"
#include "common/security.hpp"

namespace neuroloco::dds {

using eprosima::fastrtps::types::ReturnCode_t;

std::string leg_sensor_topic(int leg) { return std::string("leg/") + leg_name(leg) + "/sensor"; }
std::string leg_command_topic(int leg) { return std::string("leg/") + leg_name(leg) + "/command"; }
std::string reflex_topic(int leg) { return std::string("reflex/") + leg_name(leg); }
std::string leg_alive_topic(int leg) { return std::string("leg/") + leg_name(leg) + "/alive"; }

namespace {

eprosima::fastrtps::Duration_t duration(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms.count() / 1000),
                                        static_cast<uint32_t>((ms.count() % 1000) * 1000000));
}

template <class Qos>
void apply(Qos& q, Role role) {
  // No data-sharing: Fast DDS turns it on by itself for bounded unkeyed types between processes of one host,
  // but a SIGKILLed process leaves its pools in /dev/shm (fastdds shm clean does not remove them), and it was
  // measured slower than plain shared memory for messages this small.
  q.data_sharing().off();
  switch (role) {
    case Role::kTick:
      // Reliable: in lockstep a lost sensor or command would stall the tick, so none may be lost. Keep the last
      // 8: at most one tick is ever outstanding in lockstep (a reflex may lag one tick behind the body state it
      // answers), and in realtime the newest sample is the one used, older ones are dropped, not queued. No
      // liveliness lease: with one, Fast DDS restarts a lease timer (and wakes its event thread) on each sample
      // written and each received: 6 % of a lockstep tick's wall time (docs/performance.md, "What was tried").
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 8;
      break;
    case Role::kAlive:
      // MANUAL_BY_TOPIC, asserted by its process every kLivelinessAssertPeriod, and a short lease that reports a
      // killed process within it. (In Fast DDS 2.9.1 AUTOMATIC and MANUAL_BY_PARTICIPANT liveliness report a
      // SIGKILLed writer only when its participant's lease expires if another participant is alive: upstream issue
      // 4373.) Reliable, volatile, keep last 1: no sample is written.
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      q.liveliness().lease_duration = duration(kLivelinessLease);
      q.liveliness().announcement_period = duration(kLivelinessAssertPeriod);
      break;
    case Role::kControl:
      // The latest run control and status, delivered reliably and kept for processes that join late (a
      // restarted leg learns the running scenario from it).
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case Role::kRecord:
      // Every telemetry row and event must reach the recorder: reliable and keep all (the writer blocks rather
      // than drop when the recorder falls behind). Volatile: the recorder is matched before a run starts, and a
      // writer keeps a sample only until every reader has acknowledged it.
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      break;
  }
}

}  // namespace


fdds::DataWriterQos writer_qos(Role role) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply(q, role);
  if (role == Role::kRecord) q.reliability().max_blocking_time = duration(std::chrono::milliseconds(5000));
  return q;
}

fdds::DataReaderQos reader_qos(Role role) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply(q, role);
  return q;
}

namespace {

// Discovery events worth a line in a process's log: a peer dropped because its lease expired here (a killed peer,
// or one that could not announce itself within the 2 s lease), and a peer that failed to authenticate. A peer
// that leaves (deletes its participant) is not written: every run ends so.
class DiscoveryLog : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryLog(std::string name) : name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}

  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) return;
    std::fprintf(stderr, "%s: +%.3f s: DDS participant '%s' (%s) dropped: its lease expired here\n", name_.c_str(),
                 seconds(), info.info.m_participantName.c_str(), prefix(info.info.m_guid).c_str());
  }

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
    std::fprintf(stderr, "%s: +%.3f s: DDS participant %s failed to authenticate\n", name_.c_str(), seconds(),
                 prefix(info.guid).c_str());
  }

 private:
  static std::string prefix(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::ostringstream s;
    s << guid.guidPrefix;
    return s.str();
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

// Unicast-only discovery (Discovery::kLoopback, kPeers): no multicast metatraffic, the unicast discovery socket
// on `local` (its port the participant id's own, from the port mapping), and the initial peers given.
void unicast_discovery(fdds::DomainParticipantQos& pq, const eprosima::fastrtps::rtps::Locator_t& local,
                       const std::vector<eprosima::fastrtps::rtps::Locator_t>& peers) {
  auto& b = pq.wire_protocol().builtin;
  b.metatrafficMulticastLocatorList.clear();
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficUnicastLocatorList.push_back(local);  // port 0: filled in from the mapping
  b.initialPeersList.clear();
  for (const auto& p : peers) b.initialPeersList.push_back(p);
}

eprosima::fastrtps::rtps::Locator_t udpv4_locator(const std::string& address, std::uint32_t port) {
  eprosima::fastrtps::rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, address);
  l.port = port;
  return l;
}

// The IPv4 addresses of a host name (or an address), none if it cannot be resolved now.
std::vector<std::string> ipv4_addresses(const std::string& host) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  std::vector<std::string> out;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0) return out;
  for (addrinfo* a = res; a; a = a->ai_next) {
    char buf[INET_ADDRSTRLEN];
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ai_addr);
    if (inet_ntop(AF_INET, &in->sin_addr, buf, sizeof buf) &&
        std::find(out.begin(), out.end(), buf) == out.end())
      out.emplace_back(buf);
  }
  freeaddrinfo(res);
  return out;
}

void apply_discovery(fdds::DomainParticipantQos& pq, int domain, const Discovery& d, const std::string& name) {
  if (d.kind == Discovery::Kind::kLoopback) {
    const auto& port = pq.wire_protocol().port;
    std::vector<eprosima::fastrtps::rtps::Locator_t> peers;
    for (int id = 0; id < kLoopbackDiscoveryPeers; ++id)
      peers.push_back(udpv4_locator("127.0.0.1", port.getUnicastPort(static_cast<std::uint32_t>(domain),
                                                                     static_cast<std::uint32_t>(id))));
    unicast_discovery(pq, udpv4_locator("127.0.0.1", 0), peers);
  } else if (d.kind == Discovery::Kind::kPeers) {
    // Port 0: Fast DDS announces to the discovery ports of participant ids 0-3 of each address (its UDPv4
    // transport's maxInitialPeersRange); the unicast socket listens on every interface.
    std::vector<eprosima::fastrtps::rtps::Locator_t> peers;
    std::string found, missing;
    for (const auto& host : d.hosts) {
      const auto addresses = ipv4_addresses(host);
      for (const auto& a : addresses) peers.push_back(udpv4_locator(a, 0));
      std::string& list = addresses.empty() ? missing : found;
      list += (list.empty() ? "" : " ") + host;
    }
    unicast_discovery(pq, udpv4_locator("0.0.0.0", 0), peers);
    std::fprintf(stderr, "%s: discovery by unicast to %s%s%s\n", name.c_str(), found.empty() ? "nobody yet" : found.c_str(),
                 missing.empty() ? "" : "; not yet resolvable (they will find this participant): ", missing.c_str());
  }
}

}  // namespace

Discovery parse_discovery(const std::string& value) {
  Discovery d;
  if (value.empty()) return d;
  if (value == "loopback") {
    d.kind = Discovery::Kind::kLoopback;
    return d;
  }
  const std::string peers = "peers:";
  if (value.compare(0, peers.size(), peers) == 0) {
    d.kind = Discovery::Kind::kPeers;
    std::stringstream list(value.substr(peers.size()));
    for (std::string host; std::getline(list, host, ',');)
      if (!host.empty()) d.hosts.push_back(host);
    if (!d.hosts.empty()) return d;
  }
  throw std::invalid_argument("'" + value + "' is not a discovery: empty (Fast DDS's default), loopback, or "
                              "peers:HOST,HOST,... (host names or IPv4 addresses)");
}

std::string to_string(const Discovery& d) {
  switch (d.kind) {
    case Discovery::Kind::kLoopback: return "loopback";
    case Discovery::Kind::kPeers: {
      std::string s = "peers:";
      for (std::size_t i = 0; i < d.hosts.size(); ++i) s += (i ? "," : "") + d.hosts[i];
      return s;
    }
    case Discovery::Kind::kDefault: break;
  }
  return "";
}

Discovery discovery_from_env() {
  const char* env = std::getenv(kDiscoveryVariable);
  try {
    return parse_discovery(env ? env : "");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string(kDiscoveryVariable) + ": " + e.what());
  }
}

// The UDP sockets' receive buffer (SO_RCVBUF; the kernel caps it at net.core.rmem_max). At the system's default
// (208 KiB here) a secured start-up lost 20-297 datagrams on the discovery sockets while seven participants
// authenticated one another (the kernel's RcvbufErrors), and its handshakes waited for resends; with 4 MiB none
// (docs/performance.md, "What was tried").
constexpr std::uint32_t kUdpReceiveBuffer = 4u << 20;

Node::Node(const std::string& name, int domain, Transport transport, std::optional<std::string> security_dir,
           std::optional<Discovery> discovery)
    : name_(name), listener_(std::make_unique<DiscoveryLog>(name)) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // so that an XML default profile (FASTRTPS_DEFAULT_PROFILES_FILE) applies
  fdds::DomainParticipantQos pq;
  factory->get_default_participant_qos(pq);
  pq.name(name);
  // A short participant lease, so that a killed process's endpoints are unmatched within seconds, not 20 s.
  pq.wire_protocol().builtin.discovery_config.leaseDuration = duration(std::chrono::milliseconds(2000));
  pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      duration(std::chrono::milliseconds(500));
  // An explicit transport wins; with kDefault, NEUROLOCO_TRANSPORT may choose (builtin, shm, udp or impaired), and
  // unset it is UDPv4 alone. Not Fast DDS's shared memory by default: a peer frozen while it held its shared-memory
  // port's lock (SIGSTOP, or a hung process) blocks the sender's Fast DDS event thread, which also runs the
  // liveliness timers, so the frozen leg was never seen lost (docs/distributed.md, "Why UDP"); and shared memory
  // does not survive SIGKILLed peers (a run restarting a leg 20 times stalled at the 5th restart; upstream issues
  // 5053 and 5469). UDPv4 costs a lockstep run about 4 % of its speed.
  std::string choice = transport == Transport::kShm ? "shm" : "udp";
  if (transport == Transport::kDefault) {
    const char* env = std::getenv("NEUROLOCO_TRANSPORT");
    if (env && *env) choice = env;
  }
  if (choice == "shm" || choice == "udp" || choice == "impaired") {
    pq.transport().use_builtin_transports = false;
    pq.transport().user_transports.clear();  // a transport of an XML profile (docker/fastdds_profile.xml) too
    if (choice == "shm") {
      pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    } else if (choice == "udp") {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->receiveBufferSize = kUdpReceiveBuffer;
      pq.transport().user_transports.push_back(udp);
    } else {
      // UDPv4 whose outgoing datagrams are delayed and dropped by a seeded schedule (impaired_transport.hpp).
      const char* spec = std::getenv("NEUROLOCO_IMPAIR");
      Impairment imp;
      try {
        imp = parse_impairment(spec ? spec : "");
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string("NEUROLOCO_IMPAIR='") + (spec ? spec : "") + "': " + e.what());
      }
      pq.transport().user_transports.push_back(std::make_shared<ImpairedTransportDescriptor>(imp));
      std::fprintf(stderr, "%s: impaired UDPv4 transport (%s)\n", name.c_str(), to_string(imp).c_str());
    }
  } else if (choice != "builtin") {
    throw std::runtime_error("NEUROLOCO_TRANSPORT='" + choice + "' is not one of: builtin, shm, udp, impaired");
  }
  // DDS Security: this process's identity, governance and permissions (docs/security.md).
  const std::string sec_dir = security_dir ? *security_dir : security_dir_from_env();
  if (!sec_dir.empty()) {
    apply_security(pq, sec_dir, name);
    secured_ = true;
    std::fprintf(stderr, "%s: DDS Security on (identity %s of %s)\n", name.c_str(), name.c_str(), sec_dir.c_str());
  }
  apply_discovery(pq, domain, discovery ? *discovery : discovery_from_env(), name);
  // The listener takes no entity's status (the mask is empty): discovery callbacks reach it regardless.
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), pq, listener_.get(),
                                             fdds::StatusMask::none());
  if (!participant_ && secured_)
    throw std::runtime_error(name + ": cannot create a secured DDS participant on domain " + std::to_string(domain) +
                             " (identity " + name + " of " + sec_dir + ": see Fast DDS's security error above)");
  if (!participant_) throw std::runtime_error(name + ": cannot create a DDS participant on domain " + std::to_string(domain));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error(name + ": cannot create a DDS publisher or subscriber");
  }
}

Node::~Node() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  // What an impaired transport did, for the run's logs (tests read the loss from them).
  const ImpairmentCounts c = impairment_totals().counts();
  if (c.sent > 0)
    std::fprintf(stderr, "%s: impaired transport: sent %llu, dropped %llu, delayed %llu\n", name_.c_str(),
                 static_cast<unsigned long long>(c.sent), static_cast<unsigned long long>(c.dropped),
                 static_cast<unsigned long long>(c.delayed));
}

fdds::Topic* Node::make_topic(const std::string& name, fdds::TypeSupport& type) {
  type.register_type(participant_);  // refused when already registered, which is fine
  if (participant_->find_type(type.get_type_name()).empty())
    throw std::runtime_error(name_ + ": cannot register type " + type.get_type_name());
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error(name_ + ": cannot create topic " + name);
  topics_[name] = t;
  return t;
}

fdds::DataWriter* Node::writer(fdds::Topic* topic, Role role) {
  fdds::DataWriter* w = publisher_->create_datawriter(topic, writer_qos(role));
  if (!w) throw std::runtime_error(name_ + ": cannot create a writer on " + topic->get_name());
  return w;
}

fdds::DataReader* Node::reader(fdds::Topic* topic, Role role) {
  fdds::DataReader* r = subscriber_->create_datareader(topic, reader_qos(role));
  if (!r) throw std::runtime_error(name_ + ": cannot create a reader on " + topic->get_name());
  return r;
}

fdds::DataReader* Node::renew(fdds::DataReader* old, Role role) {
  const auto it = topics_.find(old->get_topicdescription()->get_name());
  if (it == topics_.end() || subscriber_->delete_datareader(old) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(name_ + ": cannot delete a reader to make it again");
  return reader(it->second, role);
}

bool wait_for_data(fdds::WaitSet& ws, std::chrono::milliseconds timeout) {
  fdds::ConditionSeq active;
  // A negative timeout (a deadline already past) would wrap to seconds in Duration_t: wait not at all.
  return ws.wait(active, duration(std::max(timeout, std::chrono::milliseconds(0)))) == ReturnCode_t::RETCODE_OK &&
         !active.empty();
}

void attach_data_available(fdds::WaitSet& ws, fdds::DataReader* reader) {
  fdds::StatusCondition& c = reader->get_statuscondition();
  c.set_enabled_statuses(fdds::StatusMask::data_available());
  ws.attach_condition(c);
}

void DataCallback::on_data_available(fdds::DataReader* reader) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    ++running_;
  }
  on_data_(reader);
  std::lock_guard<std::mutex> lock(mutex_);
  if (--running_ == 0) idle_.notify_all();
}

void DataCallback::close() {
  std::unique_lock<std::mutex> lock(mutex_);
  closed_ = true;
  idle_.wait(lock, [this] { return running_ == 0; });
}

void DataCallback::listen(fdds::DataReader* reader) {
  if (reader->set_listener(this, fdds::StatusMask::data_available()) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot set the listener of the reader on " + reader->get_topicdescription()->get_name());
}

int matched_writers(fdds::DataReader* reader) {
  fdds::SubscriptionMatchedStatus s;
  reader->get_subscription_matched_status(s);
  return s.current_count;
}

void linger_until_unmatched(fdds::DataReader* control, std::chrono::milliseconds max) {
  const auto until = std::chrono::steady_clock::now() + max;
  while (matched_writers(control) > 0 && std::chrono::steady_clock::now() < until && !stop_requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

int matched_readers(fdds::DataWriter* writer) {
  fdds::PublicationMatchedStatus s;
  writer->get_publication_matched_status(s);
  return s.current_count;
}

int alive_writers(fdds::DataReader* reader) {
  fdds::LivelinessChangedStatus s;
  reader->get_liveliness_changed_status(s);
  return s.alive_count;
}

std::string liveliness_detail(fdds::DataReader* reader) {
  fdds::LivelinessChangedStatus s;
  reader->get_liveliness_changed_status(s);
  return "alive " + std::to_string(s.alive_count) + ", not alive " + std::to_string(s.not_alive_count) + " (of " +
         std::to_string(matched_writers(reader)) + " matched)";
}

StatusPublisher::StatusPublisher(Node& node, std::string name)
    : name_(std::move(name)),
      writer_(node.writer(node.topic<msg::ProcessStatusPubSubType>(kStatusTopic), Role::kControl)) {}

void StatusPublisher::publish(std::uint8_t state, std::uint64_t run, const std::string& detail) {
  msg::ProcessStatus s;
  s.name(name_);
  s.pid(static_cast<int32_t>(getpid()));
  s.state(state);
  s.run(run);
  s.detail(detail);
  writer_->write(&s);
}

int default_domain() {
  const char* env = std::getenv("NEUROLOCO_DOMAIN");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long d = std::strtol(env, &end, 10);
  if (*end != '\0' || d < 0 || d > 232) throw std::runtime_error(std::string("NEUROLOCO_DOMAIN='") + env + "' is not a DDS domain id (0-232)");
  return static_cast<int>(d);
}

std::string ephemeral_port_warning(int domain, int lo, int hi) {
  // RTPS's default mapping, 7400 + 250 d (not getMulticastPort(), which exits the process past domain 232).
  const eprosima::fastrtps::rtps::PortParameters mapping;
  const int first = static_cast<int>(mapping.portBase + mapping.domainIDGain * static_cast<std::uint32_t>(domain) +
                                     mapping.offsetd0);
  const int last = first + static_cast<int>(mapping.domainIDGain) - 1;
  if (last < lo || first > hi) return "";
  return "DDS domain " + std::to_string(domain) + " uses ports " + std::to_string(first) + "-" + std::to_string(last) +
         ", within this machine's ephemeral port range " + std::to_string(lo) + "-" + std::to_string(hi) +
         " (/proc/sys/net/ipv4/ip_local_port_range): another socket may take one, and the run would then discover "
         "nothing; domains 1-99 are clear of the default range";
}

std::string ephemeral_port_warning(int domain) {
  std::ifstream in("/proc/sys/net/ipv4/ip_local_port_range");
  int lo = 0, hi = 0;
  if (!(in >> lo >> hi)) return "";
  return ephemeral_port_warning(domain, lo, hi);
}

}  // namespace neuroloco::dds
