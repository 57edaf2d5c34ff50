// What a leg controller takes from a scenario: its circuit's parameters, the joint map, the timing mode and
// its CPG's start. Parsed from the scenario the orchestrator publishes (the orchestrator has already
// validated the whole file; this reads only the sections a leg needs and checks them again).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "common/legs.hpp"
#include "scenario/controller_params.hpp"

namespace neuroloco {

struct LegConfig {
  ControllerParams controller;
  JointMap joint_map;                              // the robot's joint_map section, as declared
  std::array<JointMap, kLegCount> leg_joint_map{};  // each leg's own map: joint_map_for_leg(joint_map, leg)
  bool lockstep = true;
  long ticks = 0;  // the run's control ticks: sensors and reflexes of a later tick are not of this run
  double control_period = 1.0 / 60;  // s, one tick
  std::array<double, kLegCount> initial_o1{}, initial_o2{};  // each leg's CPG start
};

// A point on the free CPG's cycle, its phase drawn from `seed` and the leg (the same every time).
std::pair<double, double> random_cpg_start(const ControllerParams& p, std::uint64_t seed, int leg);

// A point on the free CPG's cycle `lag` cycles (0..1) behind the point a leg with lag 0 gets: patterned
// starts put each leg's CPG where a named gait would have it (the leg needs only its own lag).
std::pair<double, double> patterned_cpg_start(const ControllerParams& p, double lag);

// Each leg's lag behind RF (cycles) in the named patterned starts of `cpg_start` (RF, RH, LF, LH).
std::array<double, kLegCount> start_pattern_lags(const std::string& pattern);

// Where in the cycle an imposed gait starts (cycles, in [0, 1)), drawn from `seed`: every leg adds it to its own
// lag, so the pattern is kept and seeds differ in the phase at which the robot lands.
double imposed_start_phase(std::uint64_t seed);

// Throws ParamError naming `source` on a bad section. Reads `controller`, `joint_map`, `timing`, `cpg_start`
// (in_phase | random | trot | pace | bound | ds_walk | ls_walk) and `seed`.
LegConfig leg_config_from_yaml(const std::string& scenario_yaml, const std::string& source);

}  // namespace neuroloco
