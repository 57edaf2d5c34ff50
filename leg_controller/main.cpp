// leg_controller --leg RF|RH|LF|LH: one leg's neural circuit and learner as a DDS process.
// It reads only its own leg's topics (leg/<L>/sensor, reflex/<L>) and the run control, and writes only
// leg/<L>/command and its status. Nothing is shared with the other legs.
#include <CLI/CLI.hpp>

#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "common/cli.hpp"
#include "common/dds.hpp"
#include "common/legs.hpp"
#include "common/process.hpp"
#include "leg_controller/leg_circuit.hpp"
#include "leg_controller/leg_config.hpp"

namespace neuroloco {
namespace {

using namespace std::chrono_literals;

class LegProcess {
 public:
  LegProcess(int leg, int domain)
      : leg_(leg),
        name_(std::string("leg_") + leg_name(leg)),
        node_(name_, domain),
        control_(node_.reader(node_.topic<msg::RunControlPubSubType>(dds::kControlTopic), dds::Role::kControl)),
        sensor_(node_.reader(node_.topic<msg::LegSensorPubSubType>(dds::leg_sensor_topic(leg)), dds::Role::kTick)),
        reflex_(node_.reader(node_.topic<msg::ReflexCommandPubSubType>(dds::reflex_topic(leg)), dds::Role::kTick)),
        reflex_alive_(node_.reader(node_.topic<msg::AliveTokenPubSubType>(dds::kReflexAliveTopic), dds::Role::kAlive)),
        command_(node_.writer(node_.topic<msg::LegCommandPubSubType>(dds::leg_command_topic(leg)), dds::Role::kTick)),
        alive_(node_.writer(node_.topic<msg::AliveTokenPubSubType>(dds::leg_alive_topic(leg)), dds::Role::kAlive)),
        status_(node_, name_) {
    dds::attach_data_available(ws_, control_);
    // The tick's work is done on the thread that received the sample (docs/performance.md, "Answering in the
    // reader's thread"): no other thread is woken for it.
    on_sensor_.listen(sensor_);
    on_reflex_.listen(reflex_);
  }

  int run() {
    publish_status(msg::STATUS_STARTING, "");
    auto last_assert = std::chrono::steady_clock::now();
    while (!stop_requested() && !finished_) {
      dds::wait_for_data(ws_, dds::kLivelinessAssertPeriod / 2);
      const auto now = std::chrono::steady_clock::now();
      const bool reflex_alive = dds::alive_writers(reflex_alive_) > 0;
      // Ready once matched with the simulator and once the body reflex's writer is alive as this leg sees it (in
      // lockstep a leg waits for the reflex only while it is alive: a leg that had not seen it yet would go on
      // without it, and the run would not be deterministic). Before a run, nothing less will do: a secured
      // start-up in Fast DDS 2.9.1 sometimes leaves the reflex's pair matched on the body reflex's side only
      // (2 of 11 secured runs under load went without one leg's reflex, each tick), and the orchestrator's retry
      // of a start-up that is not ready mends that. A leg that joins a running run (a restart) waits 1 s after
      // matching for a reflex that may be dead. Until ready the leg is not alive for the simulator (no assertion,
      // no command): a restarted leg rejoins only once it can answer as the others do.
      const bool matched = dds::matched_writers(sensor_) > 0 && dds::matched_readers(command_) > 0;
      if (!matched) matched_since_.reset();
      if (matched && !matched_since_) matched_since_ = now;
      if (!ready_ && matched && (reflex_alive || (run_ != 0 && now - *matched_since_ > 1s))) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ready_ = true;
        }
        if (run_ == 0) publish_status(msg::STATUS_READY, "");
      }
      // This leg is alive for the simulator while this thread asserts it (a frozen or killed process is seen
      // lost within the lease).
      if (ready_ && now - last_assert >= dds::kLivelinessAssertPeriod) {
        alive_->assert_liveliness();
        last_assert = now;
      }
      take_control();
      // A sample left waiting for a reflex that will not come (the body reflex lost), or that came before this
      // leg was ready: answered here.
      answer_now([] { return false; }, reflex_alive);
    }
    on_sensor_.close();  // the readers' threads touch nothing more
    on_reflex_.close();
    if (!ready_)  // stopped before it was ready: what it was waiting for, for the run's log
      std::cerr << name_ << ": stopped before it was ready: at its end its sensor reader matched " << dds::matched_writers(sensor_)
                << " writer(s), its command writer " << dds::matched_readers(command_)
                << " reader(s), its reflex reader " << dds::matched_writers(reflex_)
                << " writer(s), the body reflex's liveliness writer matched " << dds::matched_writers(reflex_alive_) << " ("
                << dds::liveliness_detail(reflex_alive_) << ")\n";
    if (!failed_) publish_status(msg::STATUS_STOPPED, "");  // a FAILED status stays the last word
    // The orchestrator leaves first (common/dds.hpp).
    if (finished_ && !failed_) dds::linger_until_unmatched(control_, dds::kLingerAfterStop);
    return failed_ ? 1 : 0;
  }

 private:
  void publish_status(std::uint8_t state, const std::string& detail) { status_.publish(state, run_, detail); }

  void take_control() {
    msg::RunControl c;
    while (dds::take_one(control_, c)) {
      // A START is taken only while idle: a process that is running a run never joins another one.
      if (c.command() == msg::CONTROL_START && run_ == 0) {
        try {
          const LegConfig cfg = leg_config_from_yaml(c.scenario(), "run/control");
          auto circuit = std::make_unique<LegCircuit>(cfg.controller, cfg.leg_joint_map[static_cast<std::size_t>(leg_)],
                                                      cfg.initial_o1[leg_], cfg.initial_o2[leg_], cfg.control_period);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            circuit_ = std::move(circuit);
            lockstep_ = cfg.lockstep;
            ticks_ = cfg.ticks;
            run_ = c.run();
            pending_.reset();
            reflexes_.clear();
          }
          publish_status(msg::STATUS_RUNNING, "");
        } catch (const std::exception& e) {
          std::cerr << name_ << ": " << e.what() << "\n";
          publish_status(msg::STATUS_FAILED, e.what());
          failed_ = finished_ = true;
        }
      } else if (c.command() == msg::CONTROL_STOP && c.run() == run_ && run_ != 0) {
        finished_ = true;  // the run is over; this process's work is done
        // Stopped before a single tick: say what this leg saw of its peers, for the run's log (a run that
        // never started shows the simulator's side in its message; this is the leg's).
        if (!answered_)
          std::cerr << name_ << ": stopped before its first tick: its command writer matched " << dds::matched_readers(command_)
                    << " reader(s), its sensor reader " << dds::matched_writers(sensor_) << " writer(s), the reflex "
                    << dds::alive_writers(reflex_alive_) << " alive writer(s); ready " << (ready_ ? "yes" : "no") << "\n";
      }
    }
  }

  // The tick's work, on the thread that received a sensor or reflex sample. Fast DDS holds that reader's lock
  // while it calls here, and another receive thread may hold the other's: each callback takes from its own reader
  // only, and asks the body reflex's liveliness (of a reader no thread calls back from), before it takes our lock.
  // The main thread never holds our lock while it calls into Fast DDS.
  void on_sensor() {
    std::vector<msg::LegSensor> got;
    msg::LegSensor s;
    while (dds::take_one(sensor_, s)) got.push_back(s);
    answer_now([&] { return take_sensors(got); }, dds::alive_writers(reflex_alive_) > 0);
  }
  void on_reflex() {
    std::vector<msg::ReflexCommand> got;
    msg::ReflexCommand r;
    while (dds::take_one(reflex_, r)) got.push_back(r);
    answer_now(
        [&] {
          take_reflexes(got);
          return false;
        },
        dds::alive_writers(reflex_alive_) > 0);
  }
  // Under our lock: `take` (true if the last command is to be sent again), then the waiting sensor sample
  // answered if its reflex is in (or will not come: the body reflex not alive); the commands are written once the
  // lock is released.
  template <class Take>
  void answer_now(Take&& take, bool reflex_alive) {
    std::optional<msg::LegCommand> out, repeat;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (take()) repeat = last_command_;
      if (ready_ && pending_) {
        out = answer(*pending_, reflex_alive);
        if (out) pending_.reset();
      }
    }
    if (repeat) command_->write(&*repeat);
    if (out) command_->write(&*out);
  }

  void take_reflexes(const std::vector<msg::ReflexCommand>& got) {
    for (const auto& r : got) {
      if (r.run() != run_ || r.tick() >= ticks_) continue;  // another run's, or of a tick this run never reaches
      reflexes_[r.tick()] = r;
      while (reflexes_.size() > 16) reflexes_.erase(reflexes_.begin());
    }
  }

  // Only the newest sensor sample is answered: in lockstep the simulator waits for the current tick alone
  // (older ones were skipped while this leg was lost or not yet started), in realtime the newest one matters.
  // A sample of a tick already answered is the simulator asking again: the same command is sent again, the
  // circuit does not step twice. A sample of another run, or of a tick beyond the run's last, is not the
  // simulator's: answered, it would step the circuit and leave every later tick of the run unanswered.
  // Returns true if the last command is to be sent again.
  bool take_sensors(const std::vector<msg::LegSensor>& got) {
    bool repeat = false;
    for (const auto& s : got) {
      if (s.run() != run_ || !circuit_ || s.tick() >= ticks_) continue;
      if (answered_ && s.tick() <= last_command_.tick()) {
        repeat = repeat || s.tick() == last_command_.tick();
        continue;
      }
      if (!pending_ || s.tick() > pending_->sensor.tick()) pending_ = Pending{s, monotonic_ns()};
    }
    return repeat;
  }

  struct Pending {
    msg::LegSensor sensor;
    std::int64_t received_ns;
  };

  // Computes the command for one sensor sample. In lockstep it first waits for the reflex of the previous tick
  // (while the body reflex is alive), so a run is deterministic; in realtime the newest reflex is used. Returns
  // nothing to wait.
  std::optional<msg::LegCommand> answer(const Pending& p, bool reflex_alive) {
    const std::uint32_t tick = p.sensor.tick();
    const msg::ReflexCommand* reflex = nullptr;
    if (tick > 0) {
      auto it = reflexes_.find(tick - 1);
      const bool newer_held = !reflexes_.empty() && reflexes_.rbegin()->first >= tick;
      if (it != reflexes_.end()) {
        reflex = &it->second;
      } else if (lockstep_ && reflex_alive && !newer_held) {
        return std::nullopt;  // the reflex of tick - 1 is on its way
      } else if (!lockstep_ && !reflexes_.empty()) {
        reflex = &reflexes_.rbegin()->second;
      }
      // Otherwise it will not come (the reflex is lost, or this leg joined after it was sent): go on without.
    }
    LegInput in;
    for (std::size_t j = 0; j < 3; ++j) in.q[j] = p.sensor.q()[j];
    in.grf = p.sensor.grf();
    in.force = p.sensor.force();
    in.phase = p.sensor.phase() == msg::PHASE_RUNNING ? RunPhase::kRunning : RunPhase::kHeld;
    if (reflex) {
      in.rfx_hip2 = reflex->hip2();
      in.rfx_knee = reflex->knee();
    }
    const LegOutput out = circuit_->step(in);

    msg::LegCommand c;
    c.run(run_);
    c.tick(tick);
    c.t(p.sensor.t());
    for (std::size_t j = 0; j < 3; ++j) c.q_cmd()[j] = out.q_cmd[j];
    c.gamma1(out.gamma1);
    c.gamma2(out.gamma2);
    c.o1(out.o1);
    c.o2(out.o2);
    c.F(out.F);
    c.fe(out.fe);
    c.rfx_hip2(in.rfx_hip2);
    c.rfx_knee(in.rfx_knee);
    c.reflex_tick(reflex ? static_cast<int32_t>(reflex->tick()) : -1);
    c.rejected(out.rejected);
    c.recv_ns(p.received_ns);
    c.send_ns(monotonic_ns());
    last_command_ = c;
    answered_ = true;
    return c;
  }

  // What the readers' threads share with the main thread, under mutex_. The callbacks are declared before node_,
  // which they touch until closed.
  std::mutex mutex_;
  dds::DataCallback on_sensor_{[this](dds::fdds::DataReader*) { on_sensor(); }};
  dds::DataCallback on_reflex_{[this](dds::fdds::DataReader*) { on_reflex(); }};

  int leg_;
  std::string name_;
  dds::Node node_;
  dds::fdds::DataReader* control_;
  dds::fdds::DataReader* sensor_;
  dds::fdds::DataReader* reflex_;
  dds::fdds::DataReader* reflex_alive_;
  dds::fdds::DataWriter* command_;
  dds::fdds::DataWriter* alive_;
  dds::StatusPublisher status_;
  dds::fdds::WaitSet ws_;

  std::uint64_t run_ = 0;
  bool lockstep_ = true;
  long ticks_ = 0;  // the run's control ticks
  bool ready_ = false;
  std::optional<std::chrono::steady_clock::time_point> matched_since_;
  bool finished_ = false;
  bool failed_ = false;
  std::unique_ptr<LegCircuit> circuit_;
  std::optional<Pending> pending_;
  msg::LegCommand last_command_;
  bool answered_ = false;
  std::map<std::uint32_t, msg::ReflexCommand> reflexes_;
};

}  // namespace
}  // namespace neuroloco

int main(int argc, char** argv) {
  using namespace neuroloco;
  CLI::App app{
      "One leg's neural controller (CPG circuit and dual-rate learner) as a DDS process. It subscribes to its\n"
      "own leg's sensor and reflex topics and the run control, and publishes its leg's commands. Parameters come\n"
      "from the scenario the orchestrator publishes on run/control."};
  std::string leg;
  int domain = -1;
  app.add_option("--leg", leg, "the leg this process controls")->required()->check(CLI::IsMember(std::vector<std::string>(kLegNames.begin(), kLegNames.end())));
  app.add_option("--domain", domain, "DDS domain id (default: $NEUROLOCO_DOMAIN or 0)")->check(CLI::Range(0, 232));
  if (const auto rc = neuroloco::parse_command_line(app, argc, argv)) return *rc;
  install_stop_handlers();
  try {
    LegProcess p(*leg_index(leg), domain >= 0 ? domain : neuroloco::dds::default_domain());
    return p.run();
  } catch (const std::exception& e) {
    std::cerr << "leg_controller " << leg << ": " << e.what() << "\n";
    return 1;
  }
}
