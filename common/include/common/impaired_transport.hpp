// A seeded network impairment, built as a Fast DDS transport: UDPv4 wrapped by a chaining transport that drops
// outgoing datagrams with a given probability and delivers the others after a given delay (plus uniform jitter).
// The kernel here has no netem qdisc, so the impairment lives where it is portable: in the sending participant.
// Only OUTGOING datagrams are impaired; reception is passed through untouched.
//
// Selected for a process's participant by NEUROLOCO_TRANSPORT=impaired and NEUROLOCO_IMPAIR=<spec> (common/dds.cpp),
// or by putting an ImpairedTransportDescriptor in a participant's user transports (built-in transports off).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

namespace neuroloco::dds {

// What is done to each outgoing datagram: dropped with probability `loss`, otherwise delivered after
// `delay_ms` plus a uniform draw in [0, jitter_ms). `seed` starts the schedule: the same seed and the same
// sequence of sends give the same drops and delays.
struct Impairment {
  double delay_ms = 0;
  double jitter_ms = 0;
  double loss = 0;
  std::uint64_t seed = 1;

  bool delays() const { return delay_ms > 0 || jitter_ms > 0; }
};

// Parses "delay_ms=5,jitter_ms=1,loss=0.05,seed=3" (keys in any order, each at most once, spaces around items
// allowed; an empty string is no impairment). Throws std::invalid_argument naming the item on an unknown key, a
// missing '=', a value that is not a finite number (seed: not a non-negative integer), loss outside [0, 1] or a
// negative delay or jitter.
Impairment parse_impairment(const std::string& spec);

// The spec of an impairment, in the form parse_impairment reads (for logs).
std::string to_string(const Impairment& impairment);

// The seeded schedule: one decision per datagram, in the order of the sends. A splitmix64 stream, so the same
// seed gives the same decisions on every platform and standard library.
class ImpairmentSchedule {
 public:
  struct Decision {
    bool drop = false;
    std::chrono::nanoseconds delay{0};
  };
  explicit ImpairmentSchedule(const Impairment& impairment);
  Decision next();

 private:
  double uniform();  // in [0, 1)
  Impairment impairment_;
  std::uint64_t state_;
};

// Counts of an impaired transport (or of all of them in the process).
struct ImpairmentCounts {
  std::uint64_t sent = 0;        // datagrams given to the transport's send (one per RTPS message, all destinations)
  std::uint64_t dropped = 0;     // dropped by the schedule
  std::uint64_t delayed = 0;     // queued for the delivery thread
  std::uint64_t delivered = 0;   // handed to UDPv4 (at once, or by the delivery thread when due)
  std::uint64_t discarded = 0;   // still queued when the transport was destroyed, never delivered
  std::uint64_t overflowed = 0;  // dropped because the queue held kMaxQueued datagrams already
};

struct ImpairmentStats {
  std::atomic<std::uint64_t> sent{0}, dropped{0}, delayed{0}, delivered{0}, discarded{0}, overflowed{0};
  ImpairmentCounts counts() const;
};

// The sum over every impaired transport this process has made.
const ImpairmentStats& impairment_totals();

// The descriptor: an Impairment over a lower transport (UDPv4 unless given). Copies share `stats`, so a test can
// keep the descriptor it passed in the participant's QoS and read what the transport made from it counted.
struct ImpairedTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  explicit ImpairedTransportDescriptor(
      const Impairment& impairment,
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level = nullptr);
  ImpairedTransportDescriptor(const ImpairedTransportDescriptor&) = default;
  ~ImpairedTransportDescriptor() override = default;

  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  Impairment impairment;
  std::shared_ptr<ImpairmentStats> stats = std::make_shared<ImpairmentStats>();
};

// The transport. send() never blocks on the delay: it draws the decision, copies the datagram and its
// destinations into a time-ordered queue and returns; one delivery thread sends each through the lower
// transport when it is due (equal due times keep the order of the sends). Without delay or jitter the datagrams
// that are not dropped are sent at once, on the caller's thread.
//
// Why the transport opens its own lower channels: a chained transport's send() gets the lower transport's
// SenderResource of the participant, but that resource belongs to the participant's send list, which
// ~RTPSParticipantImpl clears before it destroys the transports; a delayed send through it could use a closed,
// freed socket. So OpenOutputChannel gives the participant one resource of ours (which only enqueues) and opens
// the lower transport's channels into a list this transport owns; the delivery thread is the only user of those,
// they are closed after it is joined, and the lower transport (a member of the ChainingTransport base) is
// destroyed after them.
class ImpairedTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  // At most this many datagrams wait in the queue; beyond it a datagram is dropped (counted `overflowed`).
  static constexpr std::size_t kMaxQueued = 1 << 16;

  explicit ImpairedTransport(const ImpairedTransportDescriptor& descriptor);
  ~ImpairedTransport() override;
  ImpairedTransport(const ImpairedTransport&) = delete;
  ImpairedTransport& operator=(const ImpairedTransport&) = delete;

  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override { return &configuration_; }

  bool OpenOutputChannel(eprosima::fastdds::rtps::SendResourceList& sender_resource_list,
                         const eprosima::fastrtps::rtps::Locator_t& locator) override;

  // `low_sender_resource` is not used (it is null from our own resource): see the class comment.
  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
            const eprosima::fastrtps::rtps::octet* send_buffer, uint32_t send_buffer_size,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override;

  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next_receiver,
               const eprosima::fastrtps::rtps::octet* receive_buffer, uint32_t receive_buffer_size,
               const eprosima::fastrtps::rtps::Locator_t& local_locator,
               const eprosima::fastrtps::rtps::Locator_t& remote_locator) override;

  const ImpairmentStats& stats() const { return *stats_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Datagram {
    std::vector<eprosima::fastrtps::rtps::octet> data;
    std::vector<eprosima::fastrtps::rtps::Locator_t> destinations;
    Clock::duration budget;  // the caller's blocking budget, applied again at delivery
  };

  void deliver(const eprosima::fastrtps::rtps::octet* data, uint32_t size,
               const std::vector<eprosima::fastrtps::rtps::Locator_t>& destinations, Clock::time_point timeout);
  void run();
  void count(std::atomic<std::uint64_t> ImpairmentStats::*counter, std::uint64_t n = 1);

  ImpairedTransportDescriptor configuration_;
  std::shared_ptr<ImpairmentStats> stats_;

  std::mutex queue_mutex_;  // guards schedule_, queue_, next_order_, stopping_
  std::condition_variable wake_;
  ImpairmentSchedule schedule_;
  std::map<std::pair<Clock::time_point, std::uint64_t>, Datagram> queue_;  // by due time, then send order
  std::uint64_t next_order_ = 0;
  bool stopping_ = false;

  std::mutex out_mutex_;  // guards out_
  eprosima::fastdds::rtps::SendResourceList out_;  // the lower transport's channels, ours alone
  std::thread thread_;
};

}  // namespace neuroloco::dds
