// The DDS plumbing shared by every process: one participant per process, topics by name, QoS by the role a
// topic plays, and helpers to take samples. Only the process shells (main.cpp files and their small loops)
// include this; the logic libraries know nothing of DDS.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "neurolocoPubSubTypes.h"

namespace neuroloco::dds {

namespace fdds = eprosima::fastdds::dds;

// Topic names (docs/architecture.md). One topic per leg for sensors, reflexes and commands, so that each leg's
// controller subscribes to its own leg's topics and nothing else.
std::string leg_sensor_topic(int leg);   // leg/RF/sensor
std::string leg_command_topic(int leg);  // leg/RF/command
std::string reflex_topic(int leg);       // reflex/RF
std::string leg_alive_topic(int leg);    // leg/RF/alive
inline const char* kReflexAliveTopic = "body_reflex/alive";
inline const char* kBodyStateTopic = "body/state";
inline const char* kControlTopic = "run/control";
inline const char* kStatusTopic = "run/status";
inline const char* kTelemetryTopic = "run/telemetry";
inline const char* kEventTopic = "run/event";

// The roles a topic plays, each with its QoS (dds.cpp says why).
enum class Role {
  kTick,     // per-tick data on the control path (sensors, body state, leg commands, reflexes)
  kAlive,    // no data: the writer's liveliness says its process is alive (leg/<L>/alive, body_reflex/alive)
  kControl,  // run control and process status: the latest state, also for late joiners
  kRecord,   // telemetry rows and events: every sample, none lost
};

// Liveliness lease of kAlive writers: a SIGKILLed leg is seen lost within this (plus one announcement).
constexpr std::chrono::milliseconds kLivelinessLease{200};
// How often a process asserts its kAlive writer: 10 times a lease. An assertion is one datagram, never repaired, so a
// lossy link lapses a live process only after about 8 lost in a row (at 50 ms, 2 or 3 lost in a row did it under 5 %
// loss: docs/performance.md, "Liveliness on its own topics"). The main loops wake at half this period.
constexpr std::chrono::milliseconds kLivelinessAssertPeriod{20};

fdds::DataWriterQos writer_qos(Role role);
fdds::DataReaderQos reader_qos(Role role);

// Which transports a participant uses: UDPv4 alone, or shared memory alone. With kDefault the environment may
// choose: NEUROLOCO_TRANSPORT=builtin|shm|udp|impaired (unset: udp), where builtin is Fast DDS's own default
// (shared memory and UDPv4, dds.cpp says why it is not ours) and impaired is UDPv4
// alone whose outgoing datagrams are delayed and dropped as NEUROLOCO_IMPAIR says ("delay_ms=5,loss=0.05,seed=3",
// common/impaired_transport.hpp). A bad value of either is a std::runtime_error naming the variable.
enum class Transport { kDefault, kShm, kUdp };

// How a participant finds its peers (docs/distributed.md, "QoS, by role"):
//   kDefault   Fast DDS's own: SIMPLE discovery by multicast and unicast (or the Discovery Server that
//              ROS_DISCOVERY_SERVER names, as in docker/stack.yaml);
//   kLoopback  one host: the loopback's unicast alone, announced to the discovery ports of participant ids 0-31
//              of 127.0.0.1;
//   kPeers     several hosts: unicast alone, announced to the hosts named (by name or address, resolved when the
//              participant is made; a name not yet resolvable is left out, since that peer, made later, finds
//              this one), at the discovery ports of their participant ids 0-3.
// Both unicast-only kinds have no multicast metatraffic socket, so a participant is discovered on one receive
// thread: with DDS Security, Fast DDS 2.9.1 then matches every handshake (docs/security.md, "Limits").
struct Discovery {
  enum class Kind { kDefault, kLoopback, kPeers };
  Kind kind = Kind::kDefault;
  std::vector<std::string> hosts;  // kPeers
};
// The environment variable that chooses a participant's discovery: unset or empty (kDefault), "loopback", or
// "peers:HOST,HOST,..." (docker/compose.yaml names the services).
inline const char* kDiscoveryVariable = "NEUROLOCO_DISCOVERY";
// Reads a value of $NEUROLOCO_DISCOVERY; anything else is a std::invalid_argument saying what is allowed.
Discovery parse_discovery(const std::string& value);
// The value that parse_discovery reads back as `d`.
std::string to_string(const Discovery& d);
// $NEUROLOCO_DISCOVERY read by parse_discovery; a bad value is a std::runtime_error naming the variable.
Discovery discovery_from_env();
// Participant ids whose loopback discovery ports a kLoopback participant announces itself to (7 processes, their
// restarts and a test's own participants stay well below it).
constexpr int kLoopbackDiscoveryPeers = 32;

// One DDS participant with one publisher and one subscriber; deletes every entity it made when destroyed.
// Secured (common/security.hpp) with the identity `name` of the certificate folder `security_dir`: by default the
// folder $NEUROLOCO_SECURITY_DIR names (unset or empty: not secured); "" is never secured. A missing or unreadable
// file of the identity is a std::runtime_error naming it. Discovery is `discovery`, by default what
// $NEUROLOCO_DISCOVERY says.
class Node {
 public:
  Node(const std::string& name, int domain, Transport transport = Transport::kDefault,
       std::optional<std::string> security_dir = std::nullopt, std::optional<Discovery> discovery = std::nullopt);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // The topic of that name and type, created on first use (throws std::runtime_error on failure).
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport type(new PubSubType());
    return make_topic(name, type);
  }

  fdds::DataWriter* writer(fdds::Topic* topic, Role role);
  fdds::DataReader* reader(fdds::Topic* topic, Role role);
  // Deletes `old` and makes a reader of the same topic and role in its place (the new one matches its writers
  // afresh, with a new liveliness record of each); throws std::runtime_error on failure.
  fdds::DataReader* renew(fdds::DataReader* old, Role role);
  fdds::DomainParticipant* participant() const { return participant_; }
  const std::string& name() const { return name_; }
  bool secured() const { return secured_; }

 private:
  fdds::Topic* make_topic(const std::string& name, fdds::TypeSupport& type);
  std::string name_;
  // Writes to this process's log (stderr) each participant whose lease expired here, and each that failed to
  // authenticate: what a process stopped or lost unexpectedly saw of its peers.
  std::unique_ptr<fdds::DomainParticipantListener> listener_;
  bool secured_ = false;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
};

// Takes the oldest unread valid sample; false if there is none.
template <class T>
bool take_one(fdds::DataReader* reader, T& out, fdds::InstanceHandle_t* writer = nullptr) {
  fdds::SampleInfo info;
  while (reader->take_next_sample(&out, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    if (info.valid_data) {
      if (writer) *writer = info.publication_handle;  // which writer sent it
      return true;
    }
  return false;
}

// Waits up to `timeout` for any of the readers attached to `ws` to have data; false on timeout.
bool wait_for_data(fdds::WaitSet& ws, std::chrono::milliseconds timeout);

// Attaches a reader's DATA_AVAILABLE status condition to a wait set.
void attach_data_available(fdds::WaitSet& ws, fdds::DataReader* reader);

// Calls `on_data` with the reader on the thread that received a sample of it (Fast DDS's receive thread), for each
// sample that comes, in place of waking another thread: one wake-up less per sample. Fast DDS holds the reader's
// lock while it calls it: it takes from its own reader only, and calls nothing that waits on a lock that another
// thread may hold while it calls into Fast DDS (docs/performance.md, "Answering in the reader's thread").
// close() ends the calls: once it returns no call is running and none starts, so a process may delete the entities
// `on_data` touches (its writers, other readers). It must not be called by a thread that a running `on_data` waits
// for (one holding a lock `on_data` takes).
class DataCallback : public fdds::DataReaderListener {
 public:
  explicit DataCallback(std::function<void(fdds::DataReader*)> on_data) : on_data_(std::move(on_data)) {}
  void on_data_available(fdds::DataReader* reader) override;
  // Makes this the listener of `reader`'s DATA_AVAILABLE status.
  void listen(fdds::DataReader* reader);
  void close();

 private:
  std::function<void(fdds::DataReader*)> on_data_;
  std::mutex mutex_;
  std::condition_variable idle_;
  bool closed_ = false;
  int running_ = 0;  // calls of on_data_ under way
};

// Number of writers matched with a reader, and of readers matched with a writer.
int matched_writers(fdds::DataReader* reader);
int matched_readers(fdds::DataWriter* writer);
// Number of matched writers whose liveliness is currently asserted (kAlive topics).
int alive_writers(fdds::DataReader* reader);
// A reader's liveliness status as a process's log gives it: "alive 0, not alive 1 (of 1 matched)".
std::string liveliness_detail(fdds::DataReader* reader);

// At the end of a run the orchestrator leaves first: a process that has said STOPPED keeps its participant until
// no writer matches its run/control reader any more (the orchestrator deleted its participant), at most `max`, or
// until it is asked to stop. So the orchestrator, which watches every process, never sees the others' participants
// go: Fast DDS 2.9 aborted in it once (an assertion in PDP::check_remote_participant_liveliness, a lease timer
// racing the removal of a participant that had just left; docs/distributed.md).
void linger_until_unmatched(fdds::DataReader* control, std::chrono::milliseconds max);
constexpr std::chrono::milliseconds kLingerAfterStop{2000};

// Publishes this process's state on run/status (what the orchestrator waits on).
class StatusPublisher {
 public:
  StatusPublisher(Node& node, std::string name);
  void publish(std::uint8_t state, std::uint64_t run, const std::string& detail = "");

 private:
  std::string name_;
  fdds::DataWriter* writer_;
};

// The DDS domain: --domain if given, else $NEUROLOCO_DOMAIN, else 0.
int default_domain();

// A domain's ports are 7400 + 250 d and the few above it (RTPS's default port mapping, Fast DDS's PortParameters:
// multicast discovery first, then two unicast ports per participant). Those of a domain within the kernel's
// ephemeral port range can be taken at random by another program's socket, and the run then discovers nothing
// (docs/distributed.md). Empty if the domain's ports [7400 + 250 d, 7400 + 250 d + 250) are clear of [lo, hi];
// else a warning that says so.
std::string ephemeral_port_warning(int domain, int lo, int hi);
// The same against this machine's range (/proc/sys/net/ipv4/ip_local_port_range); empty if it cannot be read.
std::string ephemeral_port_warning(int domain);

}  // namespace neuroloco::dds
