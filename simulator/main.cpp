// simulator: the plant as a DDS process. It drives the run's tick loop (simulator/tick_loop.hpp) over DDS:
// each control tick it publishes every leg's sensors on leg/<L>/sensor and the body state on body/state,
// collects the legs' commands from leg/<L>/command, and integrates one control period; lockstep waits for the
// command of tick n from every live leg, realtime is paced by the wall clock. A leg is alive while its command
// writer's liveliness holds. Each tick's telemetry row goes to the recorder on run/telemetry.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <vector>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "common/cli.hpp"
#include "common/dds.hpp"
#include "common/legs.hpp"
#include "common/process.hpp"
#include "common/stats.hpp"
#include "scenario/scenario.hpp"
#include "scenario/telemetry.hpp"
#include "scenario/telemetry_msg.hpp"
#include "simulator/tick_loop.hpp"

namespace neuroloco {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// How long a RUNNING peer's matched writer may stay not alive before tick 0 until its reader is made again.
constexpr std::chrono::milliseconds kSilentBeforeRenewal{1000};

// Processes whose RUNNING status the simulator waits for before tick 0.
const std::vector<std::string> kPeers = [] {
  std::vector<std::string> p;
  for (const char* L : kLegNames) p.push_back(std::string("leg_") + L);
  p.push_back("body_reflex");
  return p;
}();

// The process: the run's control and status, and the tick loop's transport over DDS.
class SimulatorProcess : public TickTransport {
 public:
  explicit SimulatorProcess(int domain)
      : node_("simulator", domain),
        control_(node_.reader(node_.topic<msg::RunControlPubSubType>(dds::kControlTopic), dds::Role::kControl)),
        status_in_(node_.reader(node_.topic<msg::ProcessStatusPubSubType>(dds::kStatusTopic), dds::Role::kControl)),
        body_(node_.writer(node_.topic<msg::BodyStatePubSubType>(dds::kBodyStateTopic), dds::Role::kTick)),
        telemetry_(node_.writer(node_.topic<msg::TelemetryRowPubSubType>(dds::kTelemetryTopic), dds::Role::kRecord)),
        event_(node_.writer(node_.topic<msg::RunEventPubSubType>(dds::kEventTopic), dds::Role::kRecord)),
        // The body reflex's liveliness, and which tick it has answered (it writes LH's reflex last).
        reflex_lh_(node_.reader(node_.topic<msg::ReflexCommandPubSubType>(dds::reflex_topic(3)), dds::Role::kTick)),
        reflex_alive_(node_.reader(node_.topic<msg::AliveTokenPubSubType>(dds::kReflexAliveTopic), dds::Role::kAlive)),
        status_(node_, "simulator") {
    for (int i = 0; i < kLegCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      sensor_[k] = node_.writer(node_.topic<msg::LegSensorPubSubType>(dds::leg_sensor_topic(i)), dds::Role::kTick);
      command_[k] = node_.reader(node_.topic<msg::LegCommandPubSubType>(dds::leg_command_topic(i)), dds::Role::kTick);
      alive_[k] = node_.reader(node_.topic<msg::AliveTokenPubSubType>(dds::leg_alive_topic(i)), dds::Role::kAlive);
      on_command_[k] = std::make_unique<dds::DataCallback>([this, k](dds::fdds::DataReader* r) { on_command(k, r); });
      on_command_[k]->listen(command_[k]);
    }
    dds::attach_data_available(control_ws_, control_);
  }
  ~SimulatorProcess() override {
    for (auto& c : on_command_) c->close();  // the readers' thread touches nothing more
  }

  int run() {
    status_.publish(msg::STATUS_STARTING, 0);
    bool ready = false;
    while (!stop_requested()) {
      if (!ready && peers_matched()) {
        ready = true;
        status_.publish(msg::STATUS_READY, 0);
      }
      dds::wait_for_data(control_ws_, 50ms);
      msg::RunControl c;
      while (dds::take_one(control_, c)) {
        if (c.command() == msg::CONTROL_START && run_ == 0) {
          run_ = c.run();
          const int rc = run_scenario(c.scenario());
          if (rc != 0 || stop_requested()) {
            status_.publish(msg::STATUS_STOPPED, run_, rc != 0 ? "failed" : "interrupted");
            return rc;
          }
        } else if (c.command() == msg::CONTROL_STOP && c.run() == run_ && run_ != 0) {
          status_.publish(msg::STATUS_STOPPED, run_);
          dds::linger_until_unmatched(control_, dds::kLingerAfterStop);  // the orchestrator leaves first
          return 0;
        }
      }
    }
    status_.publish(msg::STATUS_STOPPED, run_);
    return 0;
  }

 private:
  bool peers_matched() const {
    for (std::size_t i = 0; i < kLegCount; ++i)
      if (dds::matched_readers(sensor_[i]) == 0 || dds::matched_writers(command_[i]) == 0 ||
          dds::matched_writers(alive_[i]) == 0)
        return false;
    return dds::matched_readers(body_) > 0 && dds::matched_readers(telemetry_) > 0 &&
           dds::matched_writers(reflex_lh_) > 0 && dds::matched_writers(reflex_alive_) > 0;
  }

  void event(double t, const std::string& kind, const std::string& detail) {
    msg::RunEvent e;
    e.run(run_);
    e.t(t);
    e.kind(kind);
    e.detail(detail);
    e.wall_ns(wall_ns());
    event_->write(&e);
  }

  // Waits until every peer reports RUNNING for this run (they have configured from the scenario) and every
  // leg's and the reflex's writer is alive (so that tick 0 starts with every process counted in).
  //
  // A peer RUNNING whose writer is matched but not alive for kSilentBeforeRenewal is waited for with that
  // reader made again, once per run: a leg's controller asserts its writer every 50 ms, and once in 17 runs of
  // the suite under load Fast DDS 2.9.1 kept such a writer not alive here for the whole 10 s while it was
  // RUNNING and asserting (docs/distributed.md, "Before tick 0"). A new reader matches the writer afresh, with a
  // new liveliness record; a writer that is truly silent is still not alive in it.
  bool wait_for_peers(std::chrono::seconds timeout, std::string& missing) {
    std::map<std::string, bool> running;
    std::map<std::string, Clock::time_point> silent_since;
    std::map<std::string, bool> renewed;
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline && !stop_requested()) {
      msg::ProcessStatus s;
      while (dds::take_one(status_in_, s))
        if (s.run() == run_ && s.state() == msg::STATUS_RUNNING) running[s.name()] = true;
      missing.clear();
      for (const auto& p : kPeers) {
        int leg = -1;  // the body reflex
        if (p.rfind("leg_", 0) == 0) leg = leg_index(p.substr(4)).value_or(-1);
        auto*& reader = leg >= 0 ? alive_[static_cast<std::size_t>(leg)] : reflex_alive_;
        const bool alive = dds::alive_writers(reader) > 0;
        const bool matched = dds::matched_writers(reader) > 0;
        if (running[p] && matched && !alive) {
          const auto since = silent_since.emplace(p, Clock::now()).first->second;
          if (!renewed[p] && Clock::now() - since >= kSilentBeforeRenewal) {
            std::cerr << "simulator: " << p << " is RUNNING and its writer matched but not alive ("
                      << dds::liveliness_detail(reader) << ") for "
                      << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - since).count()
                      << " ms: its reader is made again\n";
            renew(reader);
            renewed[p] = true;
            ++readers_renewed_;
          }
        } else {
          silent_since.erase(p);
        }
        // Not alive: matched but its liveliness not asserted within the lease as this reader saw it, or not matched.
        const std::string writer = matched ? "its writer matched, not alive (" + dds::liveliness_detail(reader) + ")"
                                           : "its writer not matched";
        if (!running[p] || !alive)
          missing += (missing.empty() ? "" : ", ") + p +
                     (!running[p] ? (alive ? " (no RUNNING status)" : " (no RUNNING status, " + writer + ")")
                                  : " (RUNNING, " + writer + (renewed[p] ? ", its reader made again" : "") + ")");
      }
      if (missing.empty()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }

  // Makes a liveliness reader again in its place.
  void renew(dds::fdds::DataReader*& reader) { reader = node_.renew(reader, dds::Role::kAlive); }

  int run_scenario(const std::string& yaml) {
    std::unique_ptr<sim::Plant> plant;
    Scenario s;
    try {
      s = Scenario::from_yaml(yaml, "run/control");
      plant = std::make_unique<sim::Plant>(s.run.robot, s.plant, s.terrain, s.run.control_rate, s.run.hold_until);
    } catch (const std::exception& e) {
      std::cerr << "simulator: " << e.what() << "\n";
      status_.publish(msg::STATUS_FAILED, run_, e.what());
      return 1;
    }
    status_.publish(msg::STATUS_RUNNING, run_);
    std::string missing;
    readers_renewed_ = 0;
    if (!wait_for_peers(10s, missing)) {
      const std::string why = "these processes did not start the run: " + missing;
      std::cerr << "simulator: " << why << "\n";  // the log the orchestrator quotes when the simulator exits
      status_.publish(msg::STATUS_FAILED, run_, why);
      return 1;
    }
    const bool lockstep = s.run.timing == "lockstep";
    reflex_tick_ = -1;
    reflex_missed_ = 0;
    newest_command_.fill(-1);
    owner_.fill(dds::fdds::InstanceHandle_t{});
    owner_tick_.fill(-1);
    duplicate_told_.fill(false);
    stale_ = foreign_ = 0;
    TickPolicy policy;
    policy.lockstep = lockstep;
    TickSinks sinks;
    sinks.row = [&](const TelemetryRecord& rec) {
      msg::TelemetryRow row = to_msg(rec, run_);
      telemetry_->write(&row);
    };
    sinks.event = [&](double t, const std::string& kind, const std::string& detail) { event(t, kind, detail); };
    sinks.stop = [] { return stop_requested(); };
    const TickStats st = run_ticks(s, *plant, *this, policy, sinks);
    if (st.interrupted) return 0;  // the caller reports STOPPED, not FINISHED
    std::ostringstream detail;
    detail << "wall_s: " << st.wall_s << "\nlate_commands: " << st.late << "\noverruns: " << st.overruns
           << "\nsensor_resends: " << st.resends << "\nreflex_missed: " << reflex_missed_
           << "\nreaders_renewed: " << readers_renewed_
           << "\ncommands_refused: " << st.commands.refused << "\ncommands_clamped: " << st.commands.clamped
           << "\ncommands_stale: " << stale_ << "\ncommands_foreign: " << foreign_ << "\n";
    if (!st.jitter_us.empty())
      detail << "tick_jitter_us_p50: " << percentile(st.jitter_us, 50)
             << "\ntick_jitter_us_p99: " << percentile(st.jitter_us, 99)
             << "\ntick_jitter_us_max: " << percentile(st.jitter_us, 100) << "\n";
    status_.publish(msg::STATUS_FINISHED, run_, detail.str());
    return 0;
  }

  // TickTransport over DDS.
  void send(std::uint32_t tick, const sim::PlantSensors& s) override {
    plant_time_ = s.t;
    publish_sensors(s, tick);
    latency_.fill(LegLatency{});
  }
  void take(std::uint32_t tick, std::array<bool, kLegCount>& got, std::array<sim::LegSetPoint, kLegCount>& set,
            std::array<LegReport, kLegCount>& reports) override {
    take_commands(tick, got, set, reports);
  }
  void wait_for_commands(std::uint32_t tick, const std::array<bool, kLegCount>& awaited,
                         std::chrono::milliseconds timeout) override {
    std::unique_lock<std::mutex> lock(inbox_mutex_);
    awaited_tick_ = tick;
    awaited_ = awaited;
    inbox_cv_.wait_for(lock, timeout, [this] { return all_awaited_in(); });
    awaited_.fill(false);
  }
  void resend(std::size_t leg) override {
    sensor_[leg]->write(&last_sensor_[leg]);
    // The body state too: a leg may be waiting for a reflex that a restarted body reflex never saw.
    body_->write(&last_body_);
  }
  bool leg_alive(std::size_t leg) override { return dds::alive_writers(alive_[leg]) > 0; }
  bool reflex_alive() override { return dds::alive_writers(reflex_alive_) > 0; }
  bool reflex_answered(long tick) override {
    msg::ReflexCommand r;
    while (dds::take_one(reflex_lh_, r))
      if (r.run() == run_) reflex_tick_ = std::max<long>(reflex_tick_, static_cast<long>(r.tick()));
    return reflex_tick_ >= tick;
  }
  void pause() override { std::this_thread::sleep_for(1ms); }
  // A leg killed by a scheduled fault: its restarted controller is the leg's controller from its first command.
  void kill(const Fault& f) override {
    if (const auto leg = leg_index(f.kill)) owner_[static_cast<std::size_t>(*leg)] = dds::fdds::InstanceHandle_t{};
  }
  LegLatency latency(std::size_t leg) const override { return latency_[leg]; }

  // The legs' sensors first (they are on the tick's critical path), then the body state for the reflex, whose
  // answer is only needed at the next tick.
  void publish_sensors(const sim::PlantSensors& s, std::uint32_t tick) {
    const std::uint8_t phase = s.held ? msg::PHASE_HELD : msg::PHASE_RUNNING;
    const std::int64_t stamp = monotonic_ns();
    for (std::size_t i = 0; i < kLegCount; ++i) {
      msg::LegSensor m;
      m.run(run_);
      m.tick(tick);
      m.t(s.t);
      m.phase(phase);
      for (std::size_t j = 0; j < 3; ++j) {
        m.q()[j] = s.legs[i].q[j];
        m.qd()[j] = s.legs[i].qd[j];
      }
      m.grf(s.legs[i].grf);
      m.force(s.legs[i].force);
      m.contact(s.legs[i].contact);
      m.stamp_ns(stamp);
      sensor_[i]->write(&m);
      last_sensor_[i] = m;
    }
    msg::BodyState b;
    b.run(run_);
    b.tick(tick);
    b.t(s.t);
    b.phase(phase);
    b.x(s.body.x);
    b.y(s.body.y);
    b.z(s.body.z);
    b.roll(s.body.roll);
    b.pitch(s.body.pitch);
    b.yaw(s.body.yaw);
    b.vx(s.body.vx);
    for (std::size_t i = 0; i < kLegCount; ++i) b.grf()[i] = s.legs[i].grf;
    body_->write(&b);
    last_body_ = b;
  }

  // One controller per leg: the writer of the leg's commands used is the leg's owner. A command from another
  // writer is refused while the owner lives and answers (two controllers of one leg, started by hand or by a
  // compose mistake, are never mixed); it takes the leg over once the owner has gone (no other writer of the
  // leg's commands alive, and no answer from the owner for two ticks), or after a scheduled kill of the leg.
  bool from_owner(std::size_t i, const dds::fdds::InstanceHandle_t& writer, std::uint32_t tick) {
    // The liveliness is asked only of a command from another writer: the owner's own pass at once.
    const bool gone = owner_[i] == dds::fdds::InstanceHandle_t{} ||
                      (static_cast<long>(tick) - owner_tick_[i] >= 2 && dds::alive_writers(alive_[i]) <= 1);
    if (writer == owner_[i] || gone) {
      owner_[i] = writer;
      return true;
    }
    ++foreign_;
    if (!duplicate_told_[i]) {
      duplicate_told_[i] = true;
      const std::string what = std::string(leg_name(static_cast<int>(i))) +
                               ": a second controller of this leg answers; its commands are refused";
      std::cerr << "simulator: " << what << "\n";
      event(plant_time_, "duplicate_controller", what);
    }
    return false;
  }

  // A leg's commands, on the thread that received them (Fast DDS holds the reader's lock): taken from that reader
  // only, put in the leg's inbox under our lock, and the main thread woken once every leg it waits for has
  // answered its tick; one wake-up a tick, not one a command (docs/performance.md).
  void on_command(std::size_t leg, dds::fdds::DataReader* reader) {
    std::vector<Received> got;
    msg::LegCommand c;
    dds::fdds::InstanceHandle_t writer;
    while (dds::take_one(reader, c, &writer)) got.push_back({c, writer, monotonic_ns()});
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      auto& in = inbox_[leg];
      in.insert(in.end(), got.begin(), got.end());
      wake = awaited_[leg] && all_awaited_in();
    }
    if (wake) inbox_cv_.notify_one();
  }
  // Under inbox_mutex_: every awaited leg has a command of the awaited tick in its inbox.
  bool all_awaited_in() const {
    for (std::size_t i = 0; i < kLegCount; ++i)
      if (awaited_[i] && std::none_of(inbox_[i].begin(), inbox_[i].end(),
                                      [this](const Received& r) { return r.command.tick() == awaited_tick_; }))
        return false;
    return true;
  }

  // Takes every command come; the ones of this tick fill `got`, and the newest of any tick is the set point.
  // A command of another run, of a tick not sent yet, or of a tick no newer than one already used (a stale
  // sample, or a repeat) is ignored: it never takes the place of a newer answer.
  void take_commands(std::uint32_t tick, std::array<bool, kLegCount>& got, std::array<sim::LegSetPoint, kLegCount>& set,
                     std::array<LegReport, kLegCount>& reports) {
    std::array<std::vector<Received>, kLegCount> inbox;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      inbox.swap(inbox_);
    }
    for (std::size_t i = 0; i < kLegCount; ++i) {
      for (const Received& r : inbox[i]) {
        const msg::LegCommand& c = r.command;
        const dds::fdds::InstanceHandle_t& writer = r.writer;
        if (c.run() != run_ || c.tick() > tick) continue;
        if (!from_owner(i, writer, tick)) continue;
        if (static_cast<long>(c.tick()) <= newest_command_[i]) {
          stale_ += static_cast<long>(c.tick()) < newest_command_[i];  // counted unless a repeat (a resend's answer)
          continue;
        }
        newest_command_[i] = static_cast<long>(c.tick());
        owner_tick_[i] = static_cast<long>(tick);
        if (c.tick() == tick && !got[i]) {
          got[i] = true;
          const double us = 1e-3;
          latency_[i] = {static_cast<double>(c.recv_ns() - last_sensor_[i].stamp_ns()) * us,
                         static_cast<double>(c.send_ns() - c.recv_ns()) * us,
                         static_cast<double>(r.received_ns - c.send_ns()) * us};
          if (tick > 0 && c.reflex_tick() != static_cast<std::int32_t>(tick) - 1) ++reflex_missed_;
        }
        for (std::size_t j = 0; j < 3; ++j) set[i].q[j] = c.q_cmd()[j];
        reports[i] = {c.gamma1(), c.o1(), c.o2(), c.fe(), {c.q_cmd()[0], c.q_cmd()[1], c.q_cmd()[2]}, c.rfx_hip2(), c.rfx_knee()};
      }
    }
  }

  // The legs' commands as their readers' thread took them, under inbox_mutex_ (with what the main thread waits
  // for). Declared before node_: the callbacks touch them until closed.
  struct Received {
    msg::LegCommand command;
    dds::fdds::InstanceHandle_t writer;
    std::int64_t received_ns;
  };
  std::mutex inbox_mutex_;
  std::condition_variable inbox_cv_;
  std::array<std::vector<Received>, kLegCount> inbox_;
  std::uint32_t awaited_tick_ = 0;
  std::array<bool, kLegCount> awaited_{};  // the legs whose command of awaited_tick_ the main thread waits for
  std::array<std::unique_ptr<dds::DataCallback>, kLegCount> on_command_;

  dds::Node node_;
  dds::fdds::DataReader* control_;
  dds::fdds::DataReader* status_in_;
  dds::fdds::DataWriter* body_;
  dds::fdds::DataWriter* telemetry_;
  dds::fdds::DataWriter* event_;
  dds::fdds::DataReader* reflex_lh_;     // the body reflex's answers, seen on reflex/LH (reflex_answered)
  dds::fdds::DataReader* reflex_alive_;  // body_reflex/alive
  dds::StatusPublisher status_;
  std::array<dds::fdds::DataWriter*, kLegCount> sensor_{};
  std::array<dds::fdds::DataReader*, kLegCount> command_{};
  std::array<dds::fdds::DataReader*, kLegCount> alive_{};  // leg/<L>/alive
  dds::fdds::WaitSet control_ws_;
  std::uint64_t run_ = 0;
  std::array<msg::LegSensor, kLegCount> last_sensor_{};  // this tick's samples, for a resend
  msg::BodyState last_body_;
  std::array<LegLatency, kLegCount> latency_{};  // of this tick's commands
  std::array<long, kLegCount> newest_command_{};  // the tick of each leg's newest command used (-1: none yet)
  long reflex_tick_ = -1;  // the newest tick the body reflex has answered (seen on reflex/LH)
  long reflex_missed_ = 0;  // commands computed without the reflex of the previous tick
  long readers_renewed_ = 0;  // liveliness readers made again before tick 0 (wait_for_peers)
  std::array<dds::fdds::InstanceHandle_t, kLegCount> owner_{};  // the writer of each leg's commands used (nil: none yet)
  std::array<long, kLegCount> owner_tick_{};     // the tick at which the owner's newest command was used
  std::array<bool, kLegCount> duplicate_told_{};  // duplicate_controller recorded for the leg
  long stale_ = 0, foreign_ = 0;                   // commands ignored: older than one used; from a second controller
  double plant_time_ = 0;                          // the simulated time of the tick being sent
};

}  // namespace
}  // namespace neuroloco

int main(int argc, char** argv) {
  CLI::App app{
      "The Simbody plant as a DDS process: publishes leg/<L>/sensor and body/state each control tick, collects\n"
      "leg/<L>/command, integrates, and records run/telemetry. The scenario comes from run/control."};
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id (default: $NEUROLOCO_DOMAIN or 0)")->check(CLI::Range(0, 232));
  if (const auto rc = neuroloco::parse_command_line(app, argc, argv)) return *rc;
  neuroloco::install_stop_handlers();
  try {
    neuroloco::SimulatorProcess p(domain >= 0 ? domain : neuroloco::dds::default_domain());
    return p.run();
  } catch (const std::exception& e) {
    std::cerr << "simulator: " << e.what() << "\n";
    return 1;
  }
}
