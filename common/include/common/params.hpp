// Parameters declared once: name, default, allowed range, units and one line of meaning, in one table per
// parameter struct. The table loads the struct from YAML, refuses unknown keys, wrong types, non-finite and
// out-of-range values with a message that names the key, the value and what is allowed, applies `--set
// key=value` overrides, and writes the resolved values back out (so every run records what it used).
//
// A struct S keeps plain members (double, int, bool or std::string); its table points at them:
//   ParamTable<S> t{"controller", {
//       {"MI", &S::MI, 0.075, 0.02, 0.2, "1", "modulatory input: sets the CPG frequency"},
//       Param<S>::choice("timing", &S::timing, {"lockstep", "realtime"}, "how the simulator is paced"),
//       Param<S>::text("robot", &S::robot, "robots/x.urdf", "the robot's URDF"), ...}};
// Keys may be dotted ("map.hip2_offset"): in YAML that is a nested map.
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace neuroloco {

// Thrown at setup for any bad parameter; the message is meant for the user as it is.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A YAML map flattened into dotted keys -> scalar text, in file order. Sequences and nulls are kept as
// non-scalar leaves so the loader can refuse them by name.
struct FlatEntry {
  std::string key;
  YAML::Node node;
};
std::vector<FlatEntry> flatten_yaml(const YAML::Node& node, const std::string& prefix = "");

// Parses a scalar the way a parameter of each kind wants it; throws ParamError naming `where`.
double parse_real(const std::string& where, const std::string& text);
int parse_integer(const std::string& where, const std::string& text);
bool parse_bool(const std::string& where, const std::string& text);

// The shortest decimal text that reads back as exactly `v`.
std::string format_number(double v);

// The closest known key to `key` by edit distance, or "" if nothing is close (for "did you mean").
std::string closest_key(const std::string& key, const std::vector<std::string>& known);

template <class S>
struct Param {
  using Field = std::variant<double S::*, int S::*, bool S::*, std::string S::*>;
  std::string key;      // dotted name within the table's section
  Field field;          // the member it sets
  double def = 0;       // default (bool: 0 or 1; unused for text)
  double lo = 0, hi = 0;  // allowed closed range (numbers only)
  std::string units;    // SI units, "1" for dimensionless, "bool" for switches, "text" or "choice"
  std::string meaning;  // one line
  std::vector<std::string> choices;  // text: the allowed values (empty: any text)
  std::string def_text;              // text: the default

  // A number or a switch: {key, &S::member, default, min, max, units, meaning}.
  Param(std::string k, Field f, double d, double min, double max, std::string u, std::string m)
      : key(std::move(k)), field(f), def(d), lo(min), hi(max), units(std::move(u)), meaning(std::move(m)) {}

  // A text parameter restricted to `allowed` (the first is the default).
  static Param choice(std::string key, std::string S::*field, std::vector<std::string> allowed, std::string meaning) {
    Param p(std::move(key), field, 0, 0, 0, "choice", std::move(meaning));
    p.def_text = allowed.at(0);
    p.choices = std::move(allowed);
    return p;
  }
  // A free text parameter (a path, a name).
  static Param text(std::string key, std::string S::*field, std::string def, std::string meaning) {
    Param p(std::move(key), field, 0, 0, 0, "text", std::move(meaning));
    p.def_text = std::move(def);
    return p;
  }
};

template <class S>
class ParamTable {
 public:
  // `section` names the table in scenario files and messages ("controller"). `cross_check` validates
  // relations between members (for example A_s > A_f) and throws ParamError.
  ParamTable(std::string section, std::vector<Param<S>> params,
             std::function<void(const S&)> cross_check = nullptr)
      : section_(std::move(section)), params_(std::move(params)), cross_check_(std::move(cross_check)) {
    for (const auto& p : params_) {
      if (p.field.index() < 2 && !(p.lo <= p.def && p.def <= p.hi))
        throw std::logic_error("parameter table " + section_ + ": default of " + p.key + " outside its range");
    }
  }

  const std::string& section() const { return section_; }
  const std::vector<Param<S>>& params() const { return params_; }

  // Every member at its declared default.
  S defaults() const {
    S s{};
    for (const auto& p : params_) {
      if (p.field.index() == 3)
        s.*std::get<3>(p.field) = p.def_text;
      else
        assign(s, p, p.def);
    }
    return s;
  }

  // Loads from the YAML node of this section (a map, or null for all defaults) on top of `base`.
  // `source` names the file in messages.
  S load(const YAML::Node& node, const std::string& source, S base) const {
    base = load_unchecked(node, source, base);
    check(base);
    return base;
  }
  S load(const YAML::Node& node, const std::string& source) const { return load(node, source, defaults()); }

  // As load(), with each value checked against its own range but the relations between parameters left for a
  // later check() (for layered files and overrides, where a later layer may mend what an earlier one broke).
  S load_unchecked(const YAML::Node& node, const std::string& source, S base) const {
    if (node && !node.IsNull() && !node.IsMap())
      throw ParamError(source + ": '" + section_ + "' must be a map of parameters");
    if (node && node.IsMap()) {
      for (const auto& e : flatten_yaml(node)) {
        const Param<S>& p = find(e.key, source);
        if (!e.node.IsScalar())
          throw ParamError(source + ": " + qualified(p.key) + " must be a single value, not a " +
                           (e.node.IsSequence() ? "list" : "null"));
        set_text(base, p, e.node.Scalar(), source);
      }
    }
    return base;
  }

  // Loads this section from a YAML file (the section is a top-level key; missing means all defaults).
  S load_file(const std::string& path) const {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw ParamError(path + ": cannot open file");
    } catch (const YAML::Exception& e) {
      throw ParamError(path + ": " + e.what());
    }
    return load(root[section_], path);
  }

  // Applies one override, key relative to this section ("MI", not "controller.MI"). The value is checked
  // against its own range; relations between parameters are checked by check(), once all overrides are in.
  void set(S& s, const std::string& key, const std::string& value, const std::string& source) const {
    set_text(s, find(key, source), value, source);
  }

  bool has(const std::string& key) const {
    for (const auto& p : params_)
      if (p.key == key) return true;
    return false;
  }

  // Range and relation checks; loaders call it, so do setters of structs built in code.
  void check(const S& s) const {
    for (const auto& p : params_) {
      if (p.field.index() == 3)
        check_text(p, s.*std::get<3>(p.field), "");
      else
        check_one(p, get(s, p), "");
    }
    if (cross_check_) cross_check_(s);
  }

  // The resolved values as YAML (nested by dotted key), for scenario.yaml in a run directory.
  YAML::Node to_yaml(const S& s) const {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& p : params_) {
      YAML::Node leaf = out;
      std::string rest = p.key;
      for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
        leaf.reset(leaf[rest.substr(0, dot)]);
      if (p.field.index() == 0) leaf[rest] = format_number(s.*std::get<0>(p.field));
      if (p.field.index() == 1) leaf[rest] = s.*std::get<1>(p.field);
      if (p.field.index() == 2) leaf[rest] = s.*std::get<2>(p.field);
      if (p.field.index() == 3) leaf[rest] = s.*std::get<3>(p.field);
    }
    return out;
  }

  // One line per parameter: key, default, range, units, meaning (for --help and docs).
  std::string describe() const {
    std::string out;
    for (const auto& p : params_) {
      out += "  " + qualified(p.key) + " = " + (p.field.index() == 3 ? p.def_text : format(p, p.def));
      if (p.field.index() < 2) out += "  [" + num(p.lo) + ", " + num(p.hi) + "]";
      if (!p.choices.empty()) out += "  {" + join(p.choices) + "}";
      out += "  (" + p.units + ")  " + p.meaning + "\n";
    }
    return out;
  }

 private:
  std::string qualified(const std::string& key) const { return section_.empty() ? key : section_ + "." + key; }

  const Param<S>& find(const std::string& key, const std::string& source) const {
    for (const auto& p : params_)
      if (p.key == key) return p;
    std::vector<std::string> known;
    for (const auto& p : params_) known.push_back(p.key);
    std::string msg = source + ": unknown key '" + qualified(key) + "'";
    const std::string near = closest_key(key, known);
    if (!near.empty()) msg += " (did you mean '" + qualified(near) + "'?)";
    throw ParamError(msg);
  }

  void set_text(S& s, const Param<S>& p, const std::string& text, const std::string& source) const {
    const std::string where = source + ": " + qualified(p.key);
    if (p.field.index() == 3) {
      check_text(p, text, source + ": ");
      s.*std::get<3>(p.field) = text;
      return;
    }
    double v = 0;
    if (p.field.index() == 0) v = parse_real(where, text);
    if (p.field.index() == 1) v = parse_integer(where, text);
    if (p.field.index() == 2) v = parse_bool(where, text) ? 1 : 0;
    check_one(p, v, source + ": ");
    assign(s, p, v);
  }

  void check_text(const Param<S>& p, const std::string& v, const std::string& prefix) const {
    if (p.choices.empty()) return;
    for (const auto& c : p.choices)
      if (c == v) return;
    throw ParamError(prefix + qualified(p.key) + " = '" + v + "' is not one of " + join(p.choices) + " (" +
                     p.meaning + ")");
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
    return out;
  }

  void check_one(const Param<S>& p, double v, const std::string& prefix) const {
    if (p.field.index() == 2) return;
    if (!(v >= p.lo && v <= p.hi))  // also catches NaN
      throw ParamError(prefix + qualified(p.key) + " = " + num(v) + " is out of range [" + num(p.lo) + ", " +
                       num(p.hi) + "] " + p.units + " (" + p.meaning + ")");
  }

  static void assign(S& s, const Param<S>& p, double v) {
    if (p.field.index() == 0) s.*std::get<0>(p.field) = v;
    if (p.field.index() == 1) s.*std::get<1>(p.field) = static_cast<int>(v);
    if (p.field.index() == 2) s.*std::get<2>(p.field) = v != 0;
  }
  static double get(const S& s, const Param<S>& p) {
    if (p.field.index() == 0) return s.*std::get<0>(p.field);
    if (p.field.index() == 1) return s.*std::get<1>(p.field);
    return s.*std::get<2>(p.field) ? 1 : 0;
  }
  static std::string num(double v);
  static std::string format(const Param<S>& p, double v) {
    if (p.field.index() == 2) return v != 0 ? "true" : "false";
    return num(v);
  }

  std::string section_;
  std::vector<Param<S>> params_;
  std::function<void(const S&)> cross_check_;
};

template <class S>
std::string ParamTable<S>::num(double v) {
  return format_number(v);
}

}  // namespace neuroloco
