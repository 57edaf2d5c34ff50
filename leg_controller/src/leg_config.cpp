#include "leg_controller/leg_config.hpp"

#include <cmath>
#include <random>

#include <yaml-cpp/yaml.h>

#include "common/gait_patterns.hpp"
#include "common/run_params.hpp"
#include "leg_controller/cpg.hpp"

namespace neuroloco {

namespace {

constexpr int kSettleSteps = 300;  // free steps from the default start to the limit cycle

// The CPG after `steps` free (unloaded) steps from the default start.
Cpg free_cpg(const ControllerParams& p, int steps) {
  Cpg cpg(p);
  for (int n = 0; n < steps; ++n) cpg.step(0, 0, 0);
  return cpg;
}

}  // namespace

std::pair<double, double> random_cpg_start(const ControllerParams& p, std::uint64_t seed, int leg) {
  // Free-running from the default start for 300 steps reaches the limit cycle; a further 0-199 steps (about
  // four periods at MI 0.075) drawn from the seed and the leg pick the phase.
  std::mt19937_64 rng(seed * 4 + static_cast<std::uint64_t>(leg));
  const int extra = std::uniform_int_distribution<int>(0, 199)(rng);
  const Cpg cpg = free_cpg(p, kSettleSteps + extra);
  return {cpg.o1(), cpg.o2()};
}

std::pair<double, double> patterned_cpg_start(const ControllerParams& p, double lag) {
  // Settle on the limit cycle (300 steps from the default start), measure the free period in whole steps
  // (o1's upward zero crossings), then run one period less `lag` of a period further.
  Cpg cpg = free_cpg(p, kSettleSteps);
  int first = -1, period = 0;
  for (int n = 1; n < 2000 && period == 0; ++n) {
    const double before = cpg.o1();
    cpg.step(0, 0, 0);
    if (before < 0 && cpg.o1() >= 0) {
      if (first < 0)
        first = n;
      else
        period = n - first;
    }
  }
  if (period == 0) throw ParamError("cpg_start: the free CPG does not oscillate (MI " + format_number(p.MI) + ")");
  const Cpg out = free_cpg(p, kSettleSteps + period - static_cast<int>(std::lround(lag * period)) % period);
  return {out.o1(), out.o2()};
}

std::array<double, kLegCount> start_pattern_lags(const std::string& pattern) {
  // The gait analysis's patterns (lags behind RF of RH, LF, LH from stance onsets), by their cpg_start names.
  static const std::array<std::pair<const char*, GaitName>, 5> kStarts{{{"trot", GaitName::Trot},
                                                                        {"pace", GaitName::Pace},
                                                                        {"bound", GaitName::Bound},
                                                                        {"ds_walk", GaitName::DiagonalSequenceWalk},
                                                                        {"ls_walk", GaitName::LateralSequenceWalk}}};
  for (const auto& [name, gait] : kStarts)
    if (pattern == name) {
      const auto& ph = gait_pattern(gait).phase;
      return {0, ph[0], ph[1], ph[2]};
    }
  throw ParamError("cpg_start: no start pattern '" + pattern + "'");
}

double imposed_start_phase(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}

LegConfig leg_config_from_yaml(const std::string& scenario_yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(scenario_yaml);
  } catch (const YAML::Exception& e) {
    throw ParamError(source + ": " + e.what());
  }
  LegConfig c;
  c.controller = controller_param_table().load(root["controller"], source);
  c.joint_map = joint_map_param_table().load(root["joint_map"], source);
  const RunParams run = load_run_params(root, source);
  c.lockstep = run.timing == "lockstep";
  c.ticks = run.ticks();
  c.control_period = 1.0 / run.control_rate;
  check_cpg_start(c.controller, run.cpg_start);
  const auto seed = static_cast<std::uint64_t>(run.seed);
  const double shift = c.controller.mode == "imposed" ? imposed_start_phase(seed) : 0.0;
  for (int leg = 0; leg < kLegCount; ++leg) {
    const auto i = static_cast<std::size_t>(leg);
    c.leg_joint_map[i] = joint_map_for_leg(c.joint_map, leg);
    // in_phase, the paper's start: every CPG in the same state.
    std::pair<double, double> start{c.controller.cpg_init_o1, c.controller.cpg_init_o2};
    if (run.cpg_start == "random")
      start = random_cpg_start(c.controller, seed, leg);
    else if (run.cpg_start != "in_phase")
      start = patterned_cpg_start(c.controller, start_pattern_lags(run.cpg_start)[i] + shift +
                                                    (is_hind(leg) ? run.cpg_start_hind_shift : 0.0));
    c.initial_o1[i] = start.first;
    c.initial_o2[i] = start.second;
  }
  return c;
}

}  // namespace neuroloco
