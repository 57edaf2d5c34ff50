#include "run/inprocess.hpp"

#include <chrono>
#include <memory>
#include <vector>

#include "body_reflex/attitude_reflex.hpp"
#include "leg_controller/leg_circuit.hpp"
#include "leg_controller/leg_config.hpp"

namespace neuroloco {

RunTiming run_inprocess(const Scenario& scenario, const RunSinks& sinks) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  // Every part configures from the resolved scenario text, exactly as the DDS processes do.
  const std::string yaml = scenario.to_yaml();
  const Scenario s = Scenario::from_yaml(yaml, "scenario");
  sim::Plant plant(s.run.robot, s.plant, s.terrain, s.run.control_rate, s.run.hold_until);
  const LegConfig cfg = leg_config_from_yaml(yaml, "scenario");
  std::vector<std::unique_ptr<LegCircuit>> legs;
  for (std::size_t i = 0; i < kLegCount; ++i)
    legs.push_back(std::make_unique<LegCircuit>(cfg.controller, cfg.joint_map, cfg.initial_o1[i], cfg.initial_o2[i]));
  AttitudeReflex reflex(s.reflex, s.control_period());
  const auto t1 = clock::now();

  const std::array<bool, kLegCount> alive{true, true, true, true};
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
    for (std::size_t i = 0; i < kLegCount; ++i) {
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
    const auto reflex_now = reflex.step(ri);
    if (sinks.row) sinks.row(make_record(n, sensors, alive, reports, 0.0));
    if (sinks.progress && n % 60 == 0) sinks.progress(sensors.t);
    sensors = plant.step(set);
    reflex_prev = reflex_now;
  }
  const auto t2 = clock::now();
  return {std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(), ticks};
}

}  // namespace neuroloco
