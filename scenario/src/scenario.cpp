#include "scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "common/legs.hpp"
#include "scenario/controller_params.hpp"

namespace neuroloco {

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kSections{"plant", "terrain", "controller", "joint_map", "reflex", "security", "analysis", "faults"};
// What a fault may kill: a leg's controller (by its leg's name) or the body reflex.
const std::vector<std::string> kFaultTargets = [] {
  std::vector<std::string> t(kLegNames.begin(), kLegNames.end());
  t.push_back("body_reflex");
  return t;
}();

double fault_number(const YAML::Node& n, const std::string& what) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw ParamError(what + " must be a finite number");
    return v;
  } catch (const YAML::Exception&) {
    throw ParamError(what + " = '" + YAML::Dump(n) + "': expected a number");
  }
}

// The `faults` list: each entry a map {at, kill, restart_after (optional)}. Relations with the run's duration
// are checked by check_faults once everything is in.
std::vector<Fault> load_faults(const YAML::Node& node, const std::string& source) {
  std::vector<Fault> out;
  if (!node || node.IsNull()) return out;
  if (!node.IsSequence())
    throw ParamError(source + ": faults must be a list, e.g. faults: [{at: 12.0, kill: RF, restart_after: 2.0}]");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node f = node[i];
    const std::string where = source + ": faults[" + std::to_string(i) + "]";
    if (!f.IsMap()) throw ParamError(where + ": expected a map {at, kill, restart_after}");
    Fault x;
    bool has_at = false, has_kill = false;
    for (const auto& kv : f) {
      const std::string key = kv.first.as<std::string>();
      if (key == "at") {
        x.at = fault_number(kv.second, where + ".at");
        has_at = true;
      } else if (key == "restart_after") {
        x.restart_after = fault_number(kv.second, where + ".restart_after");
        if (x.restart_after <= 0) throw ParamError(where + ".restart_after must be > 0 (leave it out for no restart)");
      } else if (key == "kill") {
        if (!kv.second.IsScalar())
          throw ParamError(where + ".kill must name one process (RF, RH, LF, LH or body_reflex), not a " +
                           (kv.second.IsSequence() ? "list" : kv.second.IsMap() ? "map" : "null"));
        x.kill = kv.second.as<std::string>();
        has_kill = true;
        if (std::find(kFaultTargets.begin(), kFaultTargets.end(), x.kill) == kFaultTargets.end())
          throw ParamError(where + ".kill = '" + x.kill + "': expected one of RF, RH, LF, LH, body_reflex");
      } else {
        std::string msg = where + ": unknown key '" + key + "'";
        const std::string near = closest_key(key, {"at", "kill", "restart_after"});
        if (!near.empty()) msg += " (did you mean '" + near + "'?)";
        throw ParamError(msg);
      }
    }
    if (!has_at || !has_kill) throw ParamError(where + ": needs both 'at' and 'kill'");
    out.push_back(x);
  }
  std::stable_sort(out.begin(), out.end(), [](const Fault& a, const Fault& b) { return a.at < b.at; });
  return out;
}

void check_faults(const Scenario& s) {
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    const Fault& f = s.faults[i];
    const std::string where = "faults (" + f.kill + " at " + format_number(f.at) + " s)";
    if (f.at < 0 || f.at >= s.run.duration)
      throw ParamError(where + ": 'at' must be within the run, 0 <= at < duration = " + format_number(s.run.duration));
    if (f.restarts() && f.restart_at() >= s.run.duration)
      throw ParamError(where + ": the restart at " + format_number(f.restart_at()) +
                       " s falls after the run's end (duration = " + format_number(s.run.duration) + ")");
    for (std::size_t j = 0; j < i; ++j) {
      const Fault& e = s.faults[j];
      if (e.kill == f.kill && (!e.restarts() || e.restart_at() > f.at))
        throw ParamError(where + ": " + f.kill + " is not running then (killed at " + format_number(e.at) +
                         " s" + (e.restarts() ? ", restarted at " + format_number(e.restart_at()) + " s" : "") + ")");
    }
  }
}

YAML::Node faults_to_yaml(const std::vector<Fault>& faults) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const Fault& f : faults) {
    YAML::Node n;
    n["at"] = format_number(f.at);
    n["kill"] = f.kill;
    if (f.restarts()) n["restart_after"] = format_number(f.restart_after);
    list.push_back(n);
  }
  return list;
}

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

// `over` laid on `under`: maps merge key by key, anything else (a number, a list such as faults) replaces.
YAML::Node merged(const YAML::Node& under, const YAML::Node& over) {
  if (!under || !under.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(under);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = merged(out[key], kv.second);
  }
  return out;
}

// A scenario file, over the scenario its `base:` key names (a path relative to the file), recursively.
YAML::Node load_scenario_file(const std::string& path, int depth = 0) {
  YAML::Node root = load_yaml_file(path);
  if (!root.IsMap() || !root["base"]) return root;
  if (depth > 8) throw ParamError(path + ": base: more than 8 levels (a cycle?)");
  const fs::path base = fs::path(path).parent_path() / root["base"].as<std::string>();
  if (!fs::is_regular_file(base))
    throw ParamError(path + ": base = '" + root["base"].as<std::string>() + "': no such scenario file (" +
                     base.string() + ")");
  root.remove("base");
  return merged(load_scenario_file(base.string(), depth + 1), root);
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
  s.security = security_param_table().defaults();
  return s;
}

void load_sections(Scenario& s, const YAML::Node& root, const std::string& source) {
  s.plant = sim::plant_param_table().load_unchecked(root["plant"], source, s.plant);
  s.terrain = sim::terrain_param_table().load_unchecked(root["terrain"], source, s.terrain);
  s.controller = controller_param_table().load_unchecked(root["controller"], source, s.controller);
  s.joint_map = joint_map_param_table().load_unchecked(root["joint_map"], source, s.joint_map);
  s.reflex = reflex_param_table().load_unchecked(root["reflex"], source, s.reflex);
  s.security = security_param_table().load_unchecked(root["security"], source, s.security);
  if (root["faults"]) s.faults = load_faults(root["faults"], source);
  if (const YAML::Node a = root["analysis"]; a && !a.IsNull()) {
    if (!a.IsMap()) throw ParamError(source + ": analysis must be a map of the analysis's options (docs/analysis.md)");
    s.analysis = YAML::Dump(merged(s.analysis.empty() ? YAML::Node() : YAML::Load(s.analysis), a));
  }
}

// Relations between parameters, once every layer is in.
void check_all(const Scenario& s) {
  run_param_table().check(s.run);
  sim::plant_param_table().check(s.plant);
  sim::terrain_param_table().check(s.terrain);
  controller_param_table().check(s.controller);
  joint_map_param_table().check(s.joint_map);
  reflex_param_table().check(s.reflex);
  security_param_table().check(s.security);
  check_cpg_start(s.controller, s.run.cpg_start);
  check_faults(s);
}

// A run key (duration=5, robot=...): applied before the robot's file is read. The sections and the faults list
// are applied after the files.
bool is_top_level(const std::string& kv) {
  const auto dot = kv.find('.'), eq = kv.find('=');
  return (dot == std::string::npos || dot > eq) && kv.compare(0, eq, "faults") != 0;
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
  if (head == "security") return security_param_table().set(s.security, rest, value, src);
  if (head == "analysis" && !rest.empty()) {  // checked by the orchestrator, with the rest of the section
    YAML::Node a = s.analysis.empty() ? YAML::Node(YAML::NodeType::Map) : YAML::Load(s.analysis);
    a[rest] = value;
    s.analysis = YAML::Dump(a);
    return;
  }
  if (key == "faults") {  // the whole list as YAML: --set 'faults=[{at: 5, kill: RF, restart_after: 1}]'
    YAML::Node list;
    try {
      list = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw ParamError(src + ": " + e.what());
    }
    s.faults = load_faults(list, src);
    return;
  }
  run_param_table().set(s.run, key, value, src);
}

}  // namespace

Scenario Scenario::load(const std::string& path, const std::vector<std::string>& overrides) {
  const YAML::Node root = load_scenario_file(path);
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
  root["security"] = security_param_table().to_yaml(security);
  if (!analysis.empty()) root["analysis"] = YAML::Load(analysis);
  root["faults"] = faults_to_yaml(faults);
  YAML::Emitter out;
  out << root;
  return std::string("# The scenario as resolved: every default filled in.\n") + out.c_str() + "\n";
}

std::string Fault::process() const { return kill == "body_reflex" ? kill : "leg_" + kill; }

long Scenario::ticks() const { return run.ticks(); }

}  // namespace neuroloco
