#include "leg_controller/leg_config.hpp"

#include <yaml-cpp/yaml.h>

namespace neuroloco {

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
  const std::string timing = root["timing"] ? root["timing"].as<std::string>() : "lockstep";
  if (timing != "lockstep" && timing != "realtime")
    throw ParamError(source + ": timing = '" + timing + "' is not one of lockstep, realtime");
  c.lockstep = timing == "lockstep";
  // The paper's start: every CPG in the same state (in phase).
  c.initial_o1.fill(c.controller.cpg_init_o1);
  c.initial_o2.fill(c.controller.cpg_init_o2);
  return c;
}

}  // namespace neuroloco
