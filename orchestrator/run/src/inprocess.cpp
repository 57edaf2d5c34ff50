#include "run/inprocess.hpp"

#include <chrono>
#include <memory>
#include <vector>

#include "body_reflex/attitude_reflex.hpp"
#include "leg_controller/leg_circuit.hpp"
#include "leg_controller/leg_config.hpp"
#include "simulator/tick_loop.hpp"

namespace neuroloco {

RunTiming run_inprocess(const Scenario& scenario, const RunSinks& sinks) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  // Every part configures from the resolved scenario text, exactly as the DDS processes do.
  const std::string yaml = scenario.to_yaml();
  const Scenario s = Scenario::from_yaml(yaml, "scenario");
  sim::Plant plant(s.run.robot, s.plant, s.terrain, s.run.control_rate, s.run.hold_until);
  const LegConfig cfg = leg_config_from_yaml(yaml, "scenario");
  // A leg's circuit in its initial state (at the start, and when a killed leg is restarted).
  auto new_leg = [&](std::size_t i) {
    return std::make_unique<LegCircuit>(cfg.controller, cfg.leg_joint_map[i], cfg.initial_o1[i], cfg.initial_o2[i]);
  };
  std::vector<std::unique_ptr<LegCircuit>> legs;
  for (std::size_t i = 0; i < kLegCount; ++i) legs.push_back(new_leg(i));
  AttitudeReflex reflex(s.reflex, s.control_period());
  const auto t1 = clock::now();

  // Faults as the distributed run has them (simulator/main.cpp): a process killed at tick n has answered tick
  // n - 1 (the body reflex's answer to n - 1 still reaches the legs at n); a lost leg keeps its last set point
  // (hold) or goes limp; a restarted process starts afresh at the tick of its restart, and a restarted leg's
  // first tick has no reflex (the one of the tick before was sent before it existed).
  std::array<bool, kLegCount> alive{true, true, true, true};
  bool reflex_alive = true;
  std::array<bool, kLegCount> no_reflex_once{};  // a restarted leg's first tick
  const bool limp = s.run.lost_leg_policy == "limp";
  std::size_t kills_done = 0;
  std::vector<bool> restarted(s.faults.size(), false);
  auto set_alive = [&](const Fault& f, bool now, double t) {
    if (sinks.event) sinks.event(t, now ? "restart_due" : "fault_due", f.process());
    if (f.kill == "body_reflex") {
      reflex_alive = now;
      if (now) reflex = AttitudeReflex(s.reflex, s.control_period());
      if (sinks.event) sinks.event(t, now ? "reflex_rejoined" : "reflex_lost", "body_reflex");
      return;
    }
    const auto i = static_cast<std::size_t>(*leg_index(f.kill));
    alive[i] = now;
    if (now) {
      legs[i] = new_leg(i);
      no_reflex_once[i] = true;
    }
    if (limp) plant.set_leg_enabled(static_cast<int>(i), now);
    if (sinks.event) sinks.event(t, now ? "leg_rejoined" : "leg_lost", f.kill);
  };
  std::array<ReflexCommand, kLegCount> reflex_prev{};  // the reflex of tick n - 1 (none before tick 0)
  std::array<sim::LegSetPoint, kLegCount> set{};
  std::array<LegReport, kLegCount> reports{};
  sim::PlantSensors sensors = plant.sensors();
  bool dropped = false;
  const long ticks = s.ticks();
  for (long n = 0; n < ticks; ++n) {
    if (!sensors.held && !dropped) {
      dropped = true;
      if (sinks.event) sinks.event(sensors.t, "drop", "the trunk is released");
    }
    for (std::size_t k = 0; k < kills_done; ++k)  // restarts first, as the simulator does
      if (s.faults[k].restarts() && !restarted[k] && s.faults[k].restart_at() <= sensors.t + 1e-9) {
        restarted[k] = true;
        set_alive(s.faults[k], true, sensors.t);
      }
    for (; kills_done < s.faults.size() && s.faults[kills_done].at <= sensors.t + 1e-9; ++kills_done)
      set_alive(s.faults[kills_done], false, sensors.t);
    for (std::size_t i = 0; i < kLegCount; ++i) {
      if (!alive[i]) continue;  // its set point and report stay those of its last command
      if (no_reflex_once[i]) {
        no_reflex_once[i] = false;
        reflex_prev[i] = ReflexCommand{};
      }
      LegInput in;
      for (std::size_t j = 0; j < 3; ++j) in.q[j] = sensors.legs[i].q[j];
      in.grf = sensors.legs[i].grf;
      in.phase = sensors.held ? RunPhase::kHeld : RunPhase::kRunning;
      in.reflex_hip2 = reflex_prev[i].hip2;
      in.reflex_knee = reflex_prev[i].knee;
      const LegOutput out = legs[i]->step(in);
      for (std::size_t j = 0; j < 3; ++j) set[i].q[j] = out.q_cmd[j];
      reports[i] = {out.gamma1, out.o1, out.o2, out.Fe, out.q_cmd, in.reflex_hip2, in.reflex_knee};
    }
    ReflexInput ri;
    ri.roll = sensors.body.roll;
    ri.pitch = sensors.body.pitch;
    for (std::size_t i = 0; i < kLegCount; ++i) ri.grf[i] = sensors.legs[i].grf;
    // A dead reflex sends nothing: from the tick after its kill the legs go without (all zero).
    const auto reflex_now = reflex_alive ? reflex.step(ri) : std::array<ReflexCommand, kLegCount>{};
    if (sinks.row) sinks.row(make_record(n, sensors, alive, reports, 0.0));
    if (sinks.progress && n % 60 == 0) sinks.progress(sensors.t);
    sensors = plant.step(set);
    reflex_prev = reflex_now;
  }
  const auto t2 = clock::now();
  return {std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(), ticks};
}

}  // namespace neuroloco
