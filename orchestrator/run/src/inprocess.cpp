#include "run/inprocess.hpp"

#include <chrono>
#include <memory>
#include <vector>

#include "body_reflex/attitude_reflex.hpp"
#include "leg_controller/leg_circuit.hpp"
#include "leg_controller/leg_config.hpp"
#include "simulator/tick_loop.hpp"

namespace neuroloco {

namespace {

// The tick loop's transport by direct calls: the four leg circuits and the reflex in this process. As over DDS,
// the reflex's answer to tick n reaches the legs at n + 1; a killed process answers no more (a lost leg's set
// point and report stay those of its last command); a restarted one starts afresh, and a restarted leg's first
// tick has no reflex (the one of the tick before was sent before it existed).
class DirectTransport : public TickTransport {
 public:
  DirectTransport(const Scenario& s, const std::string& yaml)
      : s_(s), cfg_(leg_config_from_yaml(yaml, "scenario")), reflex_(s.reflex, s.control_period()) {
    for (std::size_t i = 0; i < kLegCount; ++i) legs_[i] = new_leg(i);
  }

  void send(std::uint32_t, const sim::PlantSensors& sensors) override {
    for (std::size_t i = 0; i < kLegCount; ++i) {
      if (!legs_[i]) continue;
      if (no_reflex_once_[i]) {
        no_reflex_once_[i] = false;
        reflex_prev_[i] = ReflexCommand{};
      }
      LegInput in;
      for (std::size_t j = 0; j < 3; ++j) in.q[j] = sensors.legs[i].q[j];
      in.grf = sensors.legs[i].grf;
      in.force = sensors.legs[i].force;
      in.phase = sensors.held ? RunPhase::kHeld : RunPhase::kRunning;
      in.rfx_hip2 = reflex_prev_[i].hip2;
      in.rfx_knee = reflex_prev_[i].knee;
      const LegOutput out = legs_[i]->step(in);
      report_[i] = {out.gamma1, out.o1, out.o2, out.fe, out.q_cmd, in.rfx_hip2, in.rfx_knee};
    }
    ReflexInput ri;
    ri.roll = sensors.body.roll;
    ri.pitch = sensors.body.pitch;
    for (std::size_t i = 0; i < kLegCount; ++i) ri.grf[i] = sensors.legs[i].grf;
    // A dead reflex sends nothing: from the tick after its kill the legs go without (all zero).
    reflex_prev_ = reflex_alive_ ? reflex_.step(ri) : std::array<ReflexCommand, kLegCount>{};
  }

  void take(std::uint32_t, std::array<bool, kLegCount>& got, std::array<sim::LegSetPoint, kLegCount>& set,
            std::array<LegReport, kLegCount>& reports) override {
    for (std::size_t i = 0; i < kLegCount; ++i) {
      if (!legs_[i] || got[i]) continue;
      got[i] = true;
      for (std::size_t j = 0; j < 3; ++j) set[i].q[j] = report_[i].q_cmd[j];
      reports[i] = report_[i];
    }
  }

  void wait_for_commands(std::uint32_t, const std::array<bool, kLegCount>&, std::chrono::milliseconds) override {}
  void resend(std::size_t) override {}
  bool leg_alive(std::size_t leg) override { return legs_[leg] != nullptr; }
  bool reflex_alive() override { return reflex_alive_; }
  bool reflex_answered(long) override { return true; }

  void kill(const Fault& f) override {
    if (f.kill == "body_reflex")
      reflex_alive_ = false;
    else
      legs_[index(f)].reset();
  }
  void restart(const Fault& f) override {
    if (f.kill == "body_reflex") {
      reflex_alive_ = true;
      reflex_ = AttitudeReflex(s_.reflex, s_.control_period());
      return;
    }
    legs_[index(f)] = new_leg(index(f));
    no_reflex_once_[index(f)] = true;
  }

 private:
  static std::size_t index(const Fault& f) { return static_cast<std::size_t>(*leg_index(f.kill)); }
  // A leg's circuit in its initial state (at the start, and when a killed leg is restarted).
  std::unique_ptr<LegCircuit> new_leg(std::size_t i) const {
    return std::make_unique<LegCircuit>(cfg_.controller, cfg_.leg_joint_map[i], cfg_.initial_o1[i], cfg_.initial_o2[i],
                                        cfg_.control_period);
  }

  const Scenario& s_;
  const LegConfig cfg_;  // every part configures from the resolved scenario text, as the DDS processes do
  std::array<std::unique_ptr<LegCircuit>, kLegCount> legs_;  // null while killed
  std::array<LegReport, kLegCount> report_{};                // this tick's commands
  AttitudeReflex reflex_;
  bool reflex_alive_ = true;
  std::array<ReflexCommand, kLegCount> reflex_prev_{};  // the reflex of tick n - 1 (none before tick 0)
  std::array<bool, kLegCount> no_reflex_once_{};        // a restarted leg's first tick
};

}  // namespace

RunTiming run_inprocess(const Scenario& scenario, const RunSinks& sinks) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  // Every part configures from the resolved scenario text, exactly as the DDS processes do.
  const std::string yaml = scenario.to_yaml();
  const Scenario s = Scenario::from_yaml(yaml, "scenario");
  sim::Plant plant(s.run.robot, s.plant, s.terrain, s.run.control_rate, s.run.hold_until);
  DirectTransport transport(s, yaml);
  const auto t1 = clock::now();
  TickPolicy policy;
  policy.lockstep = true;                                 // the legs answer at once: each tick is complete
  policy.all_lost_wait = std::chrono::milliseconds(0);    // nothing can come back but by a scheduled restart
  policy.measure_loop = false;                            // loop_us is the DDS round trip's; 0 here
  const TickStats st = run_ticks(s, plant, transport, policy, {sinks.row, sinks.event, sinks.progress, {}});
  const auto t2 = clock::now();
  return {std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(), st.ticks,
          st.commands};
}

}  // namespace neuroloco
