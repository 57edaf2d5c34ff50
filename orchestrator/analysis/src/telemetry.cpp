#include "analysis/telemetry.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

namespace neuroloco::analysis {

namespace {

// Splits one CSV line on commas (the telemetry has no quoted fields), dropping a trailing '\r'.
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string_view s(line);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.emplace_back(s.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (auto& f : out) {  // tolerate spaces around fields
    const auto b = f.find_first_not_of(" \t");
    const auto e = f.find_last_not_of(" \t");
    f = b == std::string::npos ? std::string() : f.substr(b, e - b + 1);
  }
  return out;
}

bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE;
}

}  // namespace

std::string leg_column(int leg, const std::string& suffix) {
  return std::string(kLegNames.at(static_cast<std::size_t>(leg))) + "_" + suffix;
}

void Telemetry::reserve(std::size_t n) {
  for (auto* v : {&tick, &t, &x, &y, &z, &roll, &pitch, &yaw, &vx}) v->reserve(n);
  running.reserve(n);
  for (auto& l : legs)
    for (auto* v : {&l.contact, &l.grf, &l.foot_height, &l.gamma1, &l.alive}) v->reserve(n);
}

Telemetry parse_telemetry_csv(const std::string& text, const std::string& source) {
  // Split into lines, remembering whether the last one was terminated.
  std::vector<std::string> lines;
  std::size_t start = 0;
  bool last_terminated = true;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      lines.push_back(text.substr(start));
      last_terminated = false;
      break;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  if (lines.empty()) throw TelemetryError(source + ": empty file (no header row)");

  const std::vector<std::string> header = split_fields(lines[0]);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty()) throw TelemetryError(source + ": header column " + std::to_string(i + 1) + " is empty");
    if (!index.emplace(header[i], i).second)
      throw TelemetryError(source + ": header names column '" + header[i] + "' twice");
  }

  // Every required column, and the missing ones named together.
  std::vector<std::string> required(kRequiredPoseColumns.begin(), kRequiredPoseColumns.end());
  for (int leg = 0; leg < kLegs; ++leg)
    for (const char* suffix : kRequiredLegColumns) required.push_back(leg_column(leg, suffix));
  std::string missing;
  for (const auto& name : required)
    if (!index.count(name)) missing += (missing.empty() ? "" : ", ") + name;
  if (!missing.empty()) throw TelemetryError(source + ": missing required column(s): " + missing);

  Telemetry tel;
  const std::size_t n_rows = lines.size() - 1;
  tel.reserve(n_rows);

  // Where each typed column comes from.
  const std::size_t c_phase = index.at("phase");
  std::vector<std::pair<std::size_t, std::vector<double>*>> numeric = {
      {index.at("tick"), &tel.tick}, {index.at("t"), &tel.t},         {index.at("x"), &tel.x},
      {index.at("y"), &tel.y},       {index.at("z"), &tel.z},         {index.at("roll"), &tel.roll},
      {index.at("pitch"), &tel.pitch}, {index.at("yaw"), &tel.yaw}, {index.at("vx"), &tel.vx}};
  std::vector<bool> typed(header.size(), false);
  typed[c_phase] = true;
  for (int leg = 0; leg < kLegs; ++leg) {
    auto& l = tel.legs[static_cast<std::size_t>(leg)];
    numeric.push_back({index.at(leg_column(leg, "contact")), &l.contact});
    numeric.push_back({index.at(leg_column(leg, "grf")), &l.grf});
    numeric.push_back({index.at(leg_column(leg, "foot_height")), &l.foot_height});
    numeric.push_back({index.at(leg_column(leg, "gamma1")), &l.gamma1});
    const auto alive = index.find(leg_column(leg, "alive"));
    if (alive != index.end()) numeric.push_back({alive->second, &l.alive});
  }
  for (const auto& entry : numeric) typed[entry.first] = true;
  std::vector<std::pair<std::size_t, std::vector<double>*>> others;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (typed[i]) continue;
    auto& v = tel.extra[header[i]];
    v.reserve(n_rows);
    others.push_back({i, &v});
  }

  // Data rows. A bad row is fatal unless it is the last one (a run killed mid-write).
  auto blank = [](const std::string& line) { return line.empty() || line == "\r"; };
  std::size_t last_nonempty = 0;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (!blank(lines[i])) last_nonempty = i;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (blank(line)) continue;  // blank lines carry nothing
    const bool is_last = i == last_nonempty;
    const std::string where = source + ": line " + std::to_string(i + 1);
    if (is_last && !last_terminated) {
      ++tel.ignored_trailing_lines;  // possibly cut in the middle of a number: never trust it
      break;
    }
    const std::vector<std::string> f = split_fields(line);
    std::string problem;
    if (f.size() != header.size()) {
      problem = "has " + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size());
    } else {
      for (const auto& [col, unused] : numeric) {
        (void)unused;
        double v = 0;
        if (!parse_number(f[col], v) || !std::isfinite(v)) {
          problem = "column '" + header[col] + "' holds '" + f[col] + "', not a finite number";
          break;
        }
      }
    }
    if (!problem.empty()) {
      if (is_last) {
        ++tel.ignored_trailing_lines;
        break;
      }
      throw TelemetryError(where + " " + problem);
    }
    for (const auto& [col, vec] : numeric) {
      double v = 0;
      parse_number(f[col], v);
      vec->push_back(v);
    }
    tel.running.push_back(f[c_phase] == "running");
    for (const auto& [col, vec] : others) {
      double v = 0;
      vec->push_back(parse_number(f[col], v) ? v : std::numeric_limits<double>::quiet_NaN());
    }
  }
  for (auto& l : tel.legs)
    if (l.alive.empty()) l.alive.assign(tel.size(), 1.0);
  for (std::size_t i = 1; i < tel.t.size(); ++i)
    if (!(tel.t[i] > tel.t[i - 1]))
      throw TelemetryError(source + ": time does not increase at data row " + std::to_string(i + 1) + " (t = " +
                           std::to_string(tel.t[i]) + " after " + std::to_string(tel.t[i - 1]) + ")");
  return tel;
}

Telemetry read_telemetry_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TelemetryError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_telemetry_csv(ss.str(), path);
}

}  // namespace neuroloco::analysis
