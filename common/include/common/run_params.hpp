// The top-level keys of a scenario (duration, control rate, timing, seed, ...): declared once here, so that
// the orchestrator validates them and every process reads them with the same table and defaults.
#pragma once

#include <cmath>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/params.hpp"

namespace neuroloco {

struct RunParams {
  std::string name;
  double duration;         // s of simulated time
  double control_rate;     // Hz
  double hold_until;       // s: the trunk is held in the air until then, then dropped
  std::string robot;       // URDF path (resolved to an absolute path)
  int seed;
  std::string timing;           // lockstep | realtime
  std::string lost_leg_policy;  // hold | limp
  std::string cpg_start;        // in_phase (the paper's) | random (each leg's phase from the seed)
  double cpg_start_hind_shift;  // cycles added to each hind leg's lag in a named cpg_start (0: as named)
  std::string impair;           // NEUROLOCO_IMPAIR spec of the legs' and simulator's processes; "" for none

  // Control ticks in the run (0 .. ticks() - 1): a sample of a later tick is not of this run.
  long ticks() const { return std::lround(duration * control_rate); }
};
const ParamTable<RunParams>& run_param_table();  // section "": the top-level keys

// The run keys of a scenario's root map (its sections and anything else left out).
YAML::Node run_keys(const YAML::Node& root);

// The run keys of a resolved scenario, checked (throws ParamError naming `source`).
inline RunParams load_run_params(const YAML::Node& root, const std::string& source) {
  return run_param_table().load(run_keys(root), source);
}

}  // namespace neuroloco
