#include "leg_controller/leg_config.hpp"

#include <random>

#include <yaml-cpp/yaml.h>

#include "common/run_params.hpp"
#include "leg_controller/cpg.hpp"

namespace neuroloco {

std::pair<double, double> random_cpg_start(const ControllerParams& p, std::uint64_t seed, int leg) {
  // Free-running from the default start for 300 steps reaches the limit cycle; a further 0-199 steps (about
  // four periods at MI 0.075) drawn from the seed and the leg pick the phase.
  std::mt19937_64 rng(seed * 4 + static_cast<std::uint64_t>(leg));
  const int extra = std::uniform_int_distribution<int>(0, 199)(rng);
  Cpg cpg(p);
  for (int n = 0; n < 300 + extra; ++n) cpg.step(0, 0, 0);
  return {cpg.o1(), cpg.o2()};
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
  const auto seed = static_cast<std::uint64_t>(run.seed);
  for (int leg = 0; leg < kLegCount; ++leg) {
    const auto i = static_cast<std::size_t>(leg);
    c.leg_joint_map[i] = joint_map_for_leg(c.joint_map, leg);
    if (run.cpg_start == "in_phase") {
      // The paper's start: every CPG in the same state.
      c.initial_o1[i] = c.controller.cpg_init_o1;
      c.initial_o2[i] = c.controller.cpg_init_o2;
    } else {
      const auto [o1, o2] = random_cpg_start(c.controller, seed, leg);
      c.initial_o1[i] = o1;
      c.initial_o2[i] = o2;
    }
  }
  return c;
}

}  // namespace neuroloco
