#include "run/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

namespace neuroloco {

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kSections{"plant", "terrain", "controller", "joint_map", "reflex"};

// Finds `robot` as given (relative to the working directory), then beside the scenario file, then in the
// project's robots folder.
std::string resolve_robot(const std::string& robot, const std::string& scenario_path) {
  std::vector<fs::path> tries{fs::path(robot)};
  if (!fs::path(robot).is_absolute()) {
    tries.push_back(fs::path(scenario_path).parent_path() / robot);
    tries.push_back(fs::path(scenario_path).parent_path().parent_path() / robot);
    tries.push_back(fs::path(NEUROLOCO_ROBOTS_DIR).parent_path() / robot);
  }
  for (const auto& p : tries)
    if (fs::is_regular_file(p)) return fs::canonical(p).string();
  throw ParamError(scenario_path + ": robot = '" + robot + "': no such URDF file (looked in the working directory, " +
                   "beside the scenario and in the project)");
}

void refuse_unknown_top_level(const YAML::Node& root, const std::string& source) {
  if (!root || root.IsNull()) return;
  if (!root.IsMap()) throw ParamError(source + ": a scenario must be a map of keys");
  std::vector<std::string> known(kSections.begin(), kSections.end());
  for (const auto& p : run_param_table().params()) known.push_back(p.key);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (kSections.count(key) || run_param_table().has(key)) continue;
    std::string msg = source + ": unknown key '" + key + "'";
    const std::string near = closest_key(key, known);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw ParamError(msg);
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  if (!fs::is_regular_file(path)) throw ParamError(path + ": no such scenario file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParamError(path + ": " + e.what());
  }
}

// The top-level keys of `root` over their defaults, every section at its defaults. Relations between
// parameters are checked once everything is in.
Scenario with_defaults(const YAML::Node& root, const std::string& source) {
  Scenario s;
  s.run = run_param_table().load_unchecked(run_keys(root), source, run_param_table().defaults());
  s.plant = sim::plant_param_table().defaults();
  s.terrain = sim::terrain_param_table().defaults();
  s.controller = controller_param_table().defaults();
  s.joint_map = joint_map_param_table().defaults();
  s.reflex = reflex_param_table().defaults();
  return s;
}

void load_sections(Scenario& s, const YAML::Node& root, const std::string& source) {
  s.plant = sim::plant_param_table().load_unchecked(root["plant"], source, s.plant);
  s.terrain = sim::terrain_param_table().load_unchecked(root["terrain"], source, s.terrain);
  s.controller = controller_param_table().load_unchecked(root["controller"], source, s.controller);
  s.joint_map = joint_map_param_table().load_unchecked(root["joint_map"], source, s.joint_map);
  s.reflex = reflex_param_table().load_unchecked(root["reflex"], source, s.reflex);
}

// Relations between parameters, once every layer is in.
void check_all(const Scenario& s) {
  run_param_table().check(s.run);
  sim::plant_param_table().check(s.plant);
  sim::terrain_param_table().check(s.terrain);
  controller_param_table().check(s.controller);
  joint_map_param_table().check(s.joint_map);
  reflex_param_table().check(s.reflex);
}

bool is_top_level(const std::string& kv) {
  const auto dot = kv.find('.'), eq = kv.find('=');
  return dot == std::string::npos || dot > eq;
}

void apply_override(Scenario& s, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) throw ParamError("--set " + kv + ": expected KEY=VALUE");
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  const auto dot = key.find('.');
  const std::string head = key.substr(0, dot), rest = dot == std::string::npos ? "" : key.substr(dot + 1);
  const std::string src = "--set " + kv;
  if (head == "plant") return sim::plant_param_table().set(s.plant, rest, value, src);
  if (head == "terrain") return sim::terrain_param_table().set(s.terrain, rest, value, src);
  if (head == "controller") return controller_param_table().set(s.controller, rest, value, src);
  if (head == "joint_map") return joint_map_param_table().set(s.joint_map, rest, value, src);
  if (head == "reflex") return reflex_param_table().set(s.reflex, rest, value, src);
  run_param_table().set(s.run, key, value, src);
}

}  // namespace

Scenario Scenario::load(const std::string& path, const std::vector<std::string>& overrides) {
  const YAML::Node root = load_yaml_file(path);
  refuse_unknown_top_level(root, path);
  Scenario s = with_defaults(root, path);
  // Overrides of top-level keys may change the robot, so apply them before reading the robot's file...
  for (const auto& kv : overrides)
    if (is_top_level(kv)) apply_override(s, kv);
  s.run.robot = resolve_robot(s.run.robot, path);
  // ...whose parameters sit under the scenario's, which sit under the --set overrides.
  const fs::path robot_params = fs::path(s.run.robot).replace_extension(".yaml");
  if (fs::is_regular_file(robot_params)) {
    const YAML::Node r = load_yaml_file(robot_params.string());
    for (const auto& kv : r)
      if (kv.first.as<std::string>() != "plant" && kv.first.as<std::string>() != "joint_map")
        throw ParamError(robot_params.string() + ": a robot's parameter file holds only plant and joint_map, not '" +
                         kv.first.as<std::string>() + "'");
    s.plant = sim::plant_param_table().load_unchecked(r["plant"], robot_params.string(), s.plant);
    s.joint_map = joint_map_param_table().load_unchecked(r["joint_map"], robot_params.string(), s.joint_map);
  }
  load_sections(s, root, path);
  for (const auto& kv : overrides)  // the section overrides (the top-level ones are in, the robot resolved)
    if (!is_top_level(kv)) apply_override(s, kv);
  check_all(s);
  return s;
}

Scenario Scenario::from_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(source + ": " + e.what());
  }
  refuse_unknown_top_level(root, source);
  Scenario s = with_defaults(root, source);
  load_sections(s, root, source);
  check_all(s);
  return s;
}

std::string Scenario::to_yaml() const {
  YAML::Node root = run_param_table().to_yaml(run);
  root["plant"] = sim::plant_param_table().to_yaml(plant);
  root["terrain"] = sim::terrain_param_table().to_yaml(terrain);
  root["controller"] = controller_param_table().to_yaml(controller);
  root["joint_map"] = joint_map_param_table().to_yaml(joint_map);
  root["reflex"] = reflex_param_table().to_yaml(reflex);
  YAML::Emitter out;
  out << root;
  return std::string("# The scenario as resolved: every default filled in.\n") + out.c_str() + "\n";
}

long Scenario::ticks() const { return std::lround(run.duration * run.control_rate); }

}  // namespace neuroloco
