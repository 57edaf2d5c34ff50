// A scenario: everything a run needs, resolved and validated before any process starts. Loaded from a YAML
// file over the defaults (and over the robot's own parameter file), then `--set KEY=VALUE` overrides;
// written back out in full as the run directory's scenario.yaml, and handed to every process on run/control.
#pragma once

#include <string>
#include <vector>

#include "common/params.hpp"
#include "common/run_params.hpp"
#include "scenario/controller_params.hpp"
#include "scenario/plant_params.hpp"
#include "scenario/reflex_params.hpp"
#include "scenario/security_params.hpp"

namespace neuroloco {

// A fault injected during a run: at simulated time `at` the process is killed (SIGKILL by the orchestrator;
// `docker-compose kill` in containers, docker/fault.sh) and, when restart_after > 0, started afresh that much
// simulated time later. The simulator announces both moments (events fault_due and restart_due) and, in
// lockstep, holds the tick until the process is seen lost, and later back, so the run stays deterministic.
struct Fault {
  double at = 0;               // s of simulated time
  std::string kill;            // RF, RH, LF, LH or body_reflex
  double restart_after = -1;   // s of simulated time after `at`; < 0: not restarted
  std::string process() const;  // the name its status and events use: leg_RF, ..., body_reflex
  bool restarts() const { return restart_after > 0; }
  double restart_at() const { return at + restart_after; }
};

struct Scenario {
  RunParams run;
  sim::PlantParams plant;
  sim::TerrainParams terrain;
  ControllerParams controller;
  JointMap joint_map;
  ReflexParams reflex;
  SecurityParams security;
  // The `analysis:` section as YAML text ("" = none): the run analysis's options (docs/analysis.md). It is
  // written back to scenario.yaml; its keys are checked by the orchestrator, whose analysis owns them.
  std::string analysis;
  std::vector<Fault> faults;  // key `faults: [{at: 12.0, kill: RF, restart_after: 2.0}, ...]`, in time order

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
