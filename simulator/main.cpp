// simulator: the plant as a DDS process. Each control tick it publishes every leg's sensors on
// leg/<L>/sensor and the body state on body/state, collects the legs' commands from leg/<L>/command, and
// integrates one control period. lockstep: it waits for the command of tick n from every live leg;
// realtime: it is paced by the wall clock and uses the newest command it has, counting late ones.
// Legs whose liveliness lapses are lost (the scenario's lost_leg_policy applies) and rejoin when they
// return. Each tick's telemetry row goes to the recorder on run/telemetry.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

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

// Processes whose RUNNING status the simulator waits for before tick 0.
const std::vector<std::string> kPeers{"leg_RF", "leg_RH", "leg_LF", "leg_LH", "body_reflex"};
// Lockstep: how long a live leg may leave a tick unanswered before it is sent that tick's sensors again.
constexpr auto kResendAfter = std::chrono::milliseconds(50);
// Lockstep: how long a tick is held for a scheduled fault to take effect (the process seen lost, or back).
// (Less than the orchestrator's 30 s stall watchdog, so that a fault that does not happen is reported as such.)
constexpr auto kFaultWait = std::chrono::seconds(10);
// Lockstep: how long a tick is held when every leg was lost at once, for one to come back.
constexpr auto kAllLostWait = std::chrono::seconds(2);

class SimulatorProcess {
 public:
  explicit SimulatorProcess(int domain)
      : node_("simulator", domain),
        control_(node_.reader(node_.topic<msg::RunControlPubSubType>(dds::kControlTopic), dds::Role::kControl)),
        status_in_(node_.reader(node_.topic<msg::ProcessStatusPubSubType>(dds::kStatusTopic), dds::Role::kControl)),
        body_(node_.writer(node_.topic<msg::BodyStatePubSubType>(dds::kBodyStateTopic), dds::Role::kTick)),
        telemetry_(node_.writer(node_.topic<msg::TelemetryRowPubSubType>(dds::kTelemetryTopic), dds::Role::kRecord)),
        event_(node_.writer(node_.topic<msg::RunEventPubSubType>(dds::kEventTopic), dds::Role::kRecord)),
        // The body reflex's liveliness, and which tick it has answered (it writes LH's reflex last).
        reflex_live_(node_.reader(node_.topic<msg::ReflexCommandPubSubType>(dds::reflex_topic(3)), dds::Role::kTickLive)),
        status_(node_, "simulator") {
    for (int i = 0; i < kLegCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      sensor_[k] = node_.writer(node_.topic<msg::LegSensorPubSubType>(dds::leg_sensor_topic(i)), dds::Role::kTick);
      command_[k] = node_.reader(node_.topic<msg::LegCommandPubSubType>(dds::leg_command_topic(i)), dds::Role::kTickLive);
      dds::attach_data_available(commands_ws_, command_[k]);
    }
    dds::attach_data_available(control_ws_, control_);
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
      if (dds::matched_readers(sensor_[i]) == 0 || dds::matched_writers(command_[i]) == 0) return false;
    return dds::matched_readers(body_) > 0 && dds::matched_readers(telemetry_) > 0 &&
           dds::matched_writers(reflex_live_) > 0;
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
  bool wait_for_peers(std::chrono::seconds timeout, std::string& missing) {
    std::map<std::string, bool> running;
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline && !stop_requested()) {
      msg::ProcessStatus s;
      while (dds::take_one(status_in_, s))
        if (s.run() == run_ && s.state() == msg::STATUS_RUNNING) running[s.name()] = true;
      missing.clear();
      for (const auto& p : kPeers) {
        const auto leg = p.rfind("leg_", 0) == 0 ? leg_index(p.substr(4)) : std::nullopt;
        const bool alive = leg ? dds::alive_writers(command_[static_cast<std::size_t>(*leg)]) > 0
                               : dds::alive_writers(reflex_live_) > 0;
        if (!running[p] || !alive) missing += (missing.empty() ? "" : ", ") + p;
      }
      if (missing.empty()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }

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
    if (!wait_for_peers(10s, missing)) {
      status_.publish(msg::STATUS_FAILED, run_, "these processes did not start the run: " + missing);
      return 1;
    }
    const bool lockstep = s.run.timing == "lockstep";
    const bool limp = s.run.lost_leg_policy == "limp";
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s.control_period()));

    std::array<bool, kLegCount> alive{};
    for (std::size_t i = 0; i < kLegCount; ++i) alive[i] = dds::alive_writers(command_[i]) > 0;
    reflex_alive_ = dds::alive_writers(reflex_live_) > 0;
    faults_ = s.faults;
    kills_done_ = 0;
    reflex_tick_ = -1;
    restarted_.assign(faults_.size(), false);
    std::array<sim::LegSetPoint, kLegCount> set{};
    std::array<LegReport, kLegCount> reports{};
    sim::PlantSensors sensors = plant->sensors();
    for (std::size_t i = 0; i < kLegCount; ++i)
      for (std::size_t j = 0; j < 3; ++j) set[i].q[j] = sensors.legs[i].q[j];  // hold the initial pose
    long late = 0, missed = 0, resends = 0;
    const auto some_leg_alive = [&] { return std::any_of(alive.begin(), alive.end(), [](bool a) { return a; }); };
    bool any_alive = true;  // some leg was alive at the previous tick
    std::vector<double> jitter_us;  // realtime: each tick's start after its due time
    bool dropped = false;
    const long ticks = s.ticks();
    const auto t_start = Clock::now();
    auto next_tick = t_start;

    for (long n = 0; n < ticks && !stop_requested(); ++n) {
      const auto tick = static_cast<std::uint32_t>(n);
      if (!sensors.held && !dropped) {
        dropped = true;
        event(sensors.t, "drop", "the trunk is released");
      }
      run_faults(sensors.t, n, lockstep, alive, *plant, limp);
      // Lockstep with every leg lost at once (the whole machine stalled past the lease): without a leg to wait
      // for, the ticks would race ahead of the legs, which could then never answer a current tick and rejoin.
      // Hold the tick until one is back (at most kAllLostWait, then go on and say so).
      if (lockstep && any_alive) {
        update_liveliness(sensors.t, alive, *plant, limp);
        const auto deadline = Clock::now() + kAllLostWait;
        while (!some_leg_alive() && Clock::now() < deadline && !stop_requested()) {
          std::this_thread::sleep_for(1ms);
          update_liveliness(sensors.t, alive, *plant, limp);
        }
        if (!some_leg_alive())
          event(sensors.t, "all_legs_lost", "no leg came back within 2 s; the ticks go on without the legs");
      }
      any_alive = some_leg_alive();
      const auto t_pub = Clock::now();  // the round trip includes the fan-out
      publish_sensors(sensors, tick);
      latency_.fill(LegLatency{});

      // Collect the commands of tick n. In lockstep a live leg that has not answered within kResendAfter is sent
      // its sensors again (a leg that has just joined, or a sample lost); it answers a repeat without stepping.
      std::array<bool, kLegCount> got{};
      std::array<Clock::time_point, kLegCount> sent;
      sent.fill(t_pub);
      auto t_all = t_pub;
      const auto deadline = lockstep ? Clock::time_point::max() : next_tick + period;
      while (true) {
        take_commands(tick, got, set, reports);
        update_liveliness(sensors.t, alive, *plant, limp);
        if (lockstep)
          for (std::size_t i = 0; i < kLegCount; ++i)
            if (alive[i] && !got[i] && Clock::now() - sent[i] > kResendAfter) {
              sensor_[i]->write(&last_sensor_[i]);
              // The body state too: a leg may be waiting for a reflex that a restarted body reflex never saw.
              body_->write(&last_body_);
              sent[i] = Clock::now();
              ++resends;
            }
        bool all = true;
        for (std::size_t i = 0; i < kLegCount; ++i) all = all && (got[i] || !alive[i]);
        if (all) {
          t_all = Clock::now();
          break;
        }
        if (Clock::now() >= deadline || stop_requested()) {
          t_all = Clock::now();
          break;
        }
        auto wait = std::chrono::milliseconds(20);
        if (!lockstep)
          wait = std::min(wait, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()) + 1ms);
        dds::wait_for_data(commands_ws_, wait);
      }
      for (std::size_t i = 0; i < kLegCount; ++i)
        if (alive[i] && !got[i]) ++late;  // realtime: the newest command it has is used instead

      const double loop_us = std::chrono::duration<double, std::micro>(t_all - t_pub).count();
      TelemetryRecord rec = make_record(n, sensors, alive, reports, loop_us);
      for (std::size_t i = 0; i < kLegCount; ++i) rec.legs[i].latency = latency_[i];
      msg::TelemetryRow row = to_msg(rec, run_);
      telemetry_->write(&row);
      sensors = plant->step(set);
      if (!lockstep) {
        next_tick += period;
        if (Clock::now() > next_tick) ++missed;  // this tick ran into the next one's period
        std::this_thread::sleep_until(next_tick);
        // Jitter: how far the next tick starts from its due time (the wake-up's lateness, or an overrun's).
        jitter_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - next_tick).count());
      }
    }
    if (stop_requested()) return 0;  // interrupted: the caller reports STOPPED, not FINISHED
    const double wall = std::chrono::duration<double>(Clock::now() - t_start).count();
    std::ostringstream detail;
    detail << "wall_s: " << wall << "\nlate_commands: " << late << "\noverruns: " << missed
           << "\nsensor_resends: " << resends << "\nreflex_missed: " << reflex_missed_ << "\n";
    if (!jitter_us.empty())
      detail << "tick_jitter_us_p50: " << percentile(jitter_us, 50)
             << "\ntick_jitter_us_p99: " << percentile(jitter_us, 99)
             << "\ntick_jitter_us_max: " << percentile(jitter_us, 100) << "\n";
    status_.publish(msg::STATUS_FINISHED, run_, detail.str());
    return 0;
  }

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

  // Takes every command waiting; the ones of this tick fill `got`, and the newest of any tick is the set point.
  void take_commands(std::uint32_t tick, std::array<bool, kLegCount>& got, std::array<sim::LegSetPoint, kLegCount>& set,
                     std::array<LegReport, kLegCount>& reports) {
    for (std::size_t i = 0; i < kLegCount; ++i) {
      msg::LegCommand c;
      while (dds::take_one(command_[i], c)) {
        if (c.run() != run_ || c.tick() > tick) continue;
        if (c.tick() == tick && !got[i]) {
          got[i] = true;
          const double us = 1e-3;
          latency_[i] = {static_cast<double>(c.recv_ns() - last_sensor_[i].stamp_ns()) * us,
                         static_cast<double>(c.send_ns() - c.recv_ns()) * us,
                         static_cast<double>(monotonic_ns() - c.send_ns()) * us};
          if (tick > 0 && c.reflex_tick() != static_cast<std::int32_t>(tick) - 1) ++reflex_missed_;
        }
        for (std::size_t j = 0; j < 3; ++j) set[i].q[j] = c.q_cmd()[j];
        reports[i] = {c.gamma1(), c.o1(), c.o2(), c.fe(), {c.q_cmd()[0], c.q_cmd()[1], c.q_cmd()[2]}, c.rfx_hip2(), c.rfx_knee()};
      }
    }
  }

  void update_liveliness(double t, std::array<bool, kLegCount>& alive, sim::Plant& plant, bool limp) {
    for (std::size_t i = 0; i < kLegCount; ++i) {
      const bool now = dds::alive_writers(command_[i]) > 0;
      if (now == alive[i]) continue;
      alive[i] = now;
      event(t, now ? "leg_rejoined" : "leg_lost", leg_name(static_cast<int>(i)));
      if (limp) plant.set_leg_enabled(static_cast<int>(i), now);
    }
    const bool reflex = dds::alive_writers(reflex_live_) > 0;
    if (reflex != reflex_alive_) {
      reflex_alive_ = reflex;
      event(t, reflex ? "reflex_rejoined" : "reflex_lost", "body_reflex");
    }
  }

  // The scenario's faults due at time t (the orchestrator, or docker/fault.sh, acts on the events). In lockstep
  // the tick is held until the fault has taken effect, so that the kill and the rejoin fall on the same ticks in
  // every run; in realtime the run goes on.
  void run_faults(double t, long tick, bool lockstep, std::array<bool, kLegCount>& alive, sim::Plant& plant,
                  bool limp) {
    // Each condition below also keeps the liveliness (and its events) up to date.
    auto is_alive = [&](const Fault& f) {
      update_liveliness(t, alive, plant, limp);
      if (f.kill == "body_reflex") return reflex_alive_;
      return alive[static_cast<std::size_t>(*leg_index(f.kill))];
    };
    // The body reflex has sent its answer to the previous tick (the legs use it at this one).
    auto reflex_answered = [&] {
      msg::ReflexCommand r;
      while (dds::take_one(reflex_live_, r))
        if (r.run() == run_) reflex_tick_ = std::max<long>(reflex_tick_, static_cast<long>(r.tick()));
      update_liveliness(t, alive, plant, limp);
      return reflex_tick_ >= tick - 1 || !reflex_alive_;
    };
    auto hold = [&](const Fault& f, const std::function<bool()>& done, const std::string& what) {
      if (!lockstep) return;
      const auto deadline = Clock::now() + kFaultWait;
      while (!done() && !stop_requested()) {
        if (Clock::now() > deadline) {
          event(t, "fault_timeout", f.process() + " was not " + what + " within " +
                                        std::to_string(kFaultWait.count()) + " s of wall time; the run goes on");
          return;
        }
        std::this_thread::sleep_for(1ms);
      }
    };
    // Restarts first (a process may be restarted and killed again at the same tick).
    for (std::size_t k = 0; k < kills_done_; ++k) {
      const Fault& f = faults_[k];
      if (!f.restarts() || f.restart_at() > t + 1e-9 || restarted_[k]) continue;
      restarted_[k] = true;
      event(t, "restart_due", f.process());
      hold(f, [&] { return is_alive(f); }, "back");
    }
    for (; kills_done_ < faults_.size() && faults_[kills_done_].at <= t + 1e-9; ++kills_done_) {
      const Fault& f = faults_[kills_done_];
      if (f.kill == "body_reflex") hold(f, reflex_answered, "done with tick " + std::to_string(tick - 1));
      event(t, "fault_due", f.process());
      hold(f, [&] { return !is_alive(f); }, "seen lost");
    }
  }


  dds::Node node_;
  dds::fdds::DataReader* control_;
  dds::fdds::DataReader* status_in_;
  dds::fdds::DataWriter* body_;
  dds::fdds::DataWriter* telemetry_;
  dds::fdds::DataWriter* event_;
  dds::fdds::DataReader* reflex_live_;
  dds::StatusPublisher status_;
  std::array<dds::fdds::DataWriter*, kLegCount> sensor_{};
  std::array<dds::fdds::DataReader*, kLegCount> command_{};
  dds::fdds::WaitSet control_ws_, commands_ws_;
  std::uint64_t run_ = 0;
  std::array<msg::LegSensor, kLegCount> last_sensor_{};  // this tick's samples, for a resend
  msg::BodyState last_body_;
  std::array<LegLatency, kLegCount> latency_{};  // of this tick's commands
  bool reflex_alive_ = false;
  long reflex_tick_ = -1;  // the newest tick the body reflex has answered (seen on reflex/LH)
  std::vector<Fault> faults_;  // the scenario's, in time order
  std::size_t kills_done_ = 0;
  std::vector<bool> restarted_;  // the restart of faults_[k] is done
  long reflex_missed_ = 0;  // commands computed without the reflex of the previous tick
};

}  // namespace
}  // namespace neuroloco

int main(int argc, char** argv) {
  CLI::App app{
      "The Simbody plant as a DDS process: publishes leg/<L>/sensor and body/state each control tick, collects\n"
      "leg/<L>/command, integrates, and records run/telemetry. The scenario comes from run/control."};
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id (default: $NEUROLOCO_DOMAIN or 0)")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);
  neuroloco::install_stop_handlers();
  try {
    neuroloco::SimulatorProcess p(domain >= 0 ? domain : neuroloco::dds::default_domain());
    return p.run();
  } catch (const std::exception& e) {
    std::cerr << "simulator: " << e.what() << "\n";
    return 1;
  }
}
