// A scenario: everything a run needs, resolved and validated before any process starts. Loaded from a YAML
// file over the defaults (and over the robot's own parameter file), then `--set KEY=VALUE` overrides;
// written back out in full as the run directory's scenario.yaml, and handed to every process on run/control.
#pragma once

#include <string>
#include <vector>

#include "body_reflex/attitude_reflex.hpp"
#include "common/params.hpp"
#include "common/run_params.hpp"
#include "leg_controller/controller_params.hpp"
#include "simulator/plant.hpp"

namespace neuroloco {


struct Scenario {
  RunParams run;
  sim::PlantParams plant;
  sim::TerrainParams terrain;
  ControllerParams controller;
  JointMap joint_map;
  ReflexParams reflex;

  // Loads `path` and applies the overrides ("controller.MI=0.08", "duration=5"). The robot's parameter file
  // (the URDF's name with .yaml, if present) is read first, for its joint_map and plant sections. Throws
  // ParamError naming the file, the key, the value and what is allowed; a missing URDF is an error too.
  static Scenario load(const std::string& path, const std::vector<std::string>& overrides = {});
  // Parses a resolved scenario (as written by to_yaml); `source` names it in errors.
  static Scenario from_yaml(const std::string& text, const std::string& source);
  std::string to_yaml() const;

  long ticks() const;               // control ticks in the run
  double control_period() const { return 1.0 / run.control_rate; }
};

}  // namespace neuroloco
