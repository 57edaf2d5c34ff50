#include "common/params.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <charconv>
#include <cstdio>

namespace neuroloco {

std::vector<FlatEntry> flatten_yaml(const YAML::Node& node, const std::string& prefix) {
  std::vector<FlatEntry> out;
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      auto sub = flatten_yaml(kv.second, key);
      out.insert(out.end(), sub.begin(), sub.end());
    } else {
      out.push_back({key, kv.second});
    }
  }
  return out;
}

static std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

double parse_real(const std::string& where, const std::string& text) {
  const std::string t = lower(text);
  // YAML spells non-finite numbers .nan/.inf; refuse them (and C spellings) by name.
  if (t == ".nan" || t == "nan" || t == ".inf" || t == "+.inf" || t == "-.inf" || t == "inf" || t == "-inf")
    throw ParamError(where + " = " + text + " is not a finite number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    throw ParamError(where + " = '" + text + "' is not a number");
  if (!std::isfinite(v)) throw ParamError(where + " = " + text + " is not a finite number");
  return v;
}

int parse_integer(const std::string& where, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < -2147483647L || v > 2147483647L)
    throw ParamError(where + " = '" + text + "' is not an integer");
  return static_cast<int>(v);
}

bool parse_bool(const std::string& where, const std::string& text) {
  const std::string t = lower(text);
  if (t == "true" || t == "yes" || t == "on" || t == "1") return true;
  if (t == "false" || t == "no" || t == "off" || t == "0") return false;
  throw ParamError(where + " = '" + text + "' is not a boolean (true or false)");
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_key(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

std::string format_number(double v) {
  // The shortest text that reads back as exactly `v` (std::to_chars), with a mantissa dot before any exponent
  // ("2.0e+06", not "2e+06") so that YAML 1.1 readers take it for a number too.
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  const auto e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

}  // namespace neuroloco
