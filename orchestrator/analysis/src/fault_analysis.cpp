#include "analysis/fault_analysis.hpp"
#include "analysis/locomotion_analysis.hpp"
#include "analysis/obstacle_analysis.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/telemetry.hpp"

namespace neuroloco::analysis {

namespace fs = std::filesystem;

namespace {

// The comma-separated fields of each complete data line of `path` (after its header), with the line number.
std::vector<std::pair<int, std::vector<std::string>>> read_rows(const std::string& path, std::size_t min_fields) {
  std::vector<std::pair<int, std::vector<std::string>>> rows;
  std::ifstream f(path);
  if (!f) return rows;
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = text.find('\n');
  int line = 1;
  while (pos != std::string::npos && pos + 1 < text.size()) {
    const std::size_t end = text.find('\n', pos + 1);
    ++line;
    if (end == std::string::npos) break;  // a last line still being written
    std::vector<std::string> fields;
    std::stringstream ls(text.substr(pos + 1, end - pos - 1));
    for (std::string cell; std::getline(ls, cell, ',');) fields.push_back(cell);
    if (fields.size() < min_fields)
      throw TelemetryError(path + ":" + std::to_string(line) + ": expected at least " + std::to_string(min_fields) +
                           " fields");
    rows.emplace_back(line, std::move(fields));
    pos = end;
  }
  return rows;
}

template <class T>
T parse(const std::string& cell, const std::string& where) {
  std::istringstream is(cell);
  T v{};
  if (!(is >> v)) throw TelemetryError(where + ": '" + cell + "' is not a number");
  return v;
}

const char* loss_kind(const std::string& process) { return process == "body_reflex" ? "reflex_lost" : "leg_lost"; }
const char* rejoin_kind(const std::string& process) {
  return process == "body_reflex" ? "reflex_rejoined" : "leg_rejoined";
}
// The detail of a process's loss and rejoin events: the leg's name (RF), or body_reflex.
std::string event_detail(const std::string& process) {
  return process.rfind("leg_", 0) == 0 ? process.substr(4) : process;
}

}  // namespace

std::vector<RunEvent> read_events_csv(const std::string& path) {
  std::vector<RunEvent> out;
  for (const auto& [line, f] : read_rows(path, 3)) {
    const std::string where = path + ":" + std::to_string(line);
    RunEvent e;
    e.t = parse<double>(f[0], where);
    e.kind = f[1];
    e.detail = f[2];
    if (f.size() > 3) e.wall_ns = parse<std::int64_t>(f[3], where);
    out.push_back(e);
  }
  return out;
}

std::vector<Injection> read_injections_csv(const std::string& path) {
  std::vector<Injection> out;
  for (const auto& [line, f] : read_rows(path, 3))
    out.push_back({parse<std::int64_t>(f[0], path + ":" + std::to_string(line)), f[1], f[2]});
  return out;
}

std::vector<FaultResult> analyze_faults(const GaitSummary& gait, const std::vector<RunEvent>& events,
                                        const std::vector<Injection>& injections) {
  std::vector<FaultResult> out;
  std::vector<bool> used(injections.size(), false);
  // The first not yet used injection of this action on this process (they come in the order of the faults).
  auto injection = [&](const std::string& action, const std::string& process) -> const Injection* {
    for (std::size_t i = 0; i < injections.size(); ++i)
      if (!used[i] && injections[i].action == action && injections[i].process == process) {
        used[i] = true;
        return &injections[i];
      }
    return nullptr;
  };
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (events[k].kind != "fault_due") continue;
    FaultResult r;
    r.process = events[k].detail;
    r.kill_t = events[k].t;
    const Injection* kill = injection("kill", r.process);
    const std::string detail = event_detail(r.process);
    // Its loss, restart and rejoin come after the fault_due, in that order.
    std::size_t i = k + 1;
    for (; i < events.size(); ++i)
      if (events[i].kind == loss_kind(r.process) && events[i].detail == detail) {
        r.lost_t = events[i].t;
        if (kill && events[i].wall_ns > 0) r.detection_ms = static_cast<double>(events[i].wall_ns - kill->wall_ns) * 1e-6;
        break;
      }
    for (; i < events.size(); ++i)
      if (events[i].kind == "restart_due" && events[i].detail == r.process) {
        r.restart_t = events[i].t;
        injection("restart", r.process);
        break;
      }
    for (; i < events.size(); ++i)
      if (events[i].kind == rejoin_kind(r.process) && events[i].detail == detail) {
        r.rejoin_t = events[i].t;
        break;
      }
    r.segment_end_s = gait.end_s;
    for (std::size_t j = k + 1; j < events.size(); ++j)
      if (events[j].kind == "fault_due") {
        r.segment_end_s = events[j].t;
        break;
      }
    r.fell = gait.stability.fell && gait.stability.fall_time_s >= r.kill_t - 1e-9 &&
             gait.stability.fall_time_s <= r.segment_end_s + 1e-9;
    // Recovery: windows wholly after the rejoin, stable from some end t to the end of the segment.
    const double w = gait.options.window_s;
    if (std::isfinite(r.rejoin_t) && gait.dt_s > 0) {
      const double first = r.rejoin_t + w;
      double settled = kNaN;
      for (double t = r.segment_end_s; t >= first - 1e-9; t -= gait.dt_s) {
        if (!window_stable(gait, t - w, t)) break;
        settled = t;
      }
      if (std::isfinite(settled)) {
        r.recovered = true;
        r.recovery_s = settled - r.rejoin_t;
      }
    }
    out.push_back(r);
  }
  return out;
}

GaitSummary analyze_run_dir(const std::string& dir, const AnalysisOptions& opt) {
  const Telemetry tel = read_telemetry_csv((fs::path(dir) / "telemetry.csv").string());
  GaitSummary g = analyze(tel, opt);
  g.faults = analyze_faults(g, read_events_csv((fs::path(dir) / "events.csv").string()),
                            read_injections_csv((fs::path(dir) / "injections.csv").string()));
  const std::string scenario = (fs::path(dir) / "scenario.yaml").string();
  ObstacleBox box;
  if (read_obstacle_box(scenario, box)) g.obstacle = analyze_obstacle(tel, g, box);
  g.locomotion = analyze_locomotion(tel, g, opt.locomotion_window_s, read_run_body(scenario));
  return g;
}

}  // namespace neuroloco::analysis
