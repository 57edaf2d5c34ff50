#include "orchestrator/run_dir.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "analysis/gait_analysis.hpp"
#include "analysis/json.hpp"
#include "analysis/fault_analysis.hpp"
#include "analysis/summary_json.hpp"
#include "analysis/telemetry.hpp"
#include "common/process.hpp"
#include "common/stats.hpp"

namespace neuroloco {

analysis::AnalysisOptions analysis_options(const Scenario& s) {
  const auto& table = analysis::analysis_param_table();
  if (s.analysis.empty()) return table.defaults();
  return table.load(YAML::Load(s.analysis), "analysis");
}

namespace fs = std::filesystem;

namespace {

// Writes a whole file or none: one left partial (the disk full) is removed and named on stderr.
void write_whole(const fs::path& path, const std::string& text) {
  {
    std::ofstream f(path, std::ios::binary);
    f << text;
    if (f.flush()) return;
  }
  std::error_code ec;
  fs::remove(path, ec);
  std::cerr << "orchestrator: cannot write " << path.string() << " (is the disk full?); it is left out\n";
}

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string prepare(const std::string& dir) {
  if (fs::exists(fs::path(dir) / "telemetry.csv"))
    throw std::runtime_error(dir + " already holds a run; choose another --out");
  fs::create_directories(fs::path(dir) / "figures");
  return dir;
}

}  // namespace

RunDirectory::RunDirectory(const std::string& dir, const Scenario& s, const std::string& mode)
    : dir_(prepare(dir)),
      mode_(mode),
      scenario_(s),
      telemetry_((fs::path(dir) / "telemetry.csv").string(), telemetry_header()),
      events_((fs::path(dir) / "events.csv").string()),
      injections_((fs::path(dir) / "injections.csv").string(), "wall_ns,action,process") {
  if (mode == "dds")
    latency_ = CsvFile((fs::path(dir) / "latency.csv").string(), "tick,leg,to_leg_us,compute_us,to_sim_us,loop_us");
  std::ofstream(fs::path(dir) / "scenario.yaml") << s.to_yaml();
  loop_us_.reserve(static_cast<std::size_t>(s.ticks()));
  rows_pending_.reserve(2 * kPendingBytes);
  cpu_start_ = read_cpu_times();
}

RunDirectory::~RunDirectory() {
  try {
    flush_rows();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());
  }
}

void RunDirectory::add_row(const TelemetryRecord& r) {
  append_csv_row(rows_pending_, r);
  ++rows_;
  if (mode_ == "dds") {
    loop_us_.push_back(r.loop_us);
    for (std::size_t i = 0; i < kLegCount; ++i) {
      const LegLatency& l = r.legs[i].latency;
      if (!std::isfinite(l.to_leg_us)) continue;  // the leg did not answer this tick
      char buf[160];
      const int n = std::snprintf(buf, sizeof buf, "%ld,%s,%.1f,%.1f,%.1f,%.1f\n", r.tick, leg_name(static_cast<int>(i)),
                                  l.to_leg_us, l.compute_us, l.to_sim_us, r.loop_us);
      latency_pending_.append(buf, static_cast<std::size_t>(n));
      latency_us_[0].push_back(l.to_leg_us);
      latency_us_[1].push_back(l.compute_us);
      latency_us_[2].push_back(l.to_sim_us);
    }
  }
  if (rows_pending_.size() >= kPendingBytes) flush_rows();
}

void RunDirectory::flush_rows() {
  if (!rows_pending_.empty()) telemetry_.write_raw(rows_pending_);
  rows_pending_.clear();
  if (!latency_pending_.empty()) latency_.write_raw(latency_pending_);
  latency_pending_.clear();
}

void RunDirectory::add_event(double t, const std::string& kind, const std::string& detail, std::int64_t wall_ns) {
  events_.add(t, kind, detail, wall_ns);
}

void RunDirectory::add_injection(std::int64_t wall_ns, const std::string& action, const std::string& process) {
  injections_.write_line(std::to_string(wall_ns) + "," + action + "," + process);
}

void RunDirectory::finish(const RunOutcome& o) {
  using analysis::Json;
  flush_rows();
  wall_s_ = o.timing.wall_s;
  const double sim_s = static_cast<double>(rows_) * scenario_.control_period();
  rtf_ = wall_s_ > 0 ? sim_s / wall_s_ : 0;
  Json timing = Json::object();
  timing.set("mode", mode_);
  timing.set("timing", scenario_.run.timing);
  timing.set("scheduling", scheduling_policy());  // the orchestrator's (the recorder's)
  if (!o.process_scheduling.empty()) {  // the processes it started, read at the run's end
    Json each = Json::object();
    for (const auto& [name, policy] : o.process_scheduling) each.set(name, policy);
    timing.set("process_scheduling", each);
  }
  timing.set("completed", o.completed);
  if (!o.completed) timing.set("failure", o.failure);
  timing.set("ticks", rows_);
  timing.set("simulated_s", sim_s);
  timing.set("startup_s", o.timing.startup_s);
  timing.set("wall_s", wall_s_);
  timing.set("rtf", rtf_);
  timing.set("loop_us_p50", percentile(loop_us_, 50));
  timing.set("loop_us_p90", percentile(loop_us_, 90));
  timing.set("loop_us_p99", percentile(loop_us_, 99));
  timing.set("loop_us_max", loop_us_.empty() ? std::nan("") : *std::max_element(loop_us_.begin(), loop_us_.end()));
  // Where a tick's time goes (latency.csv): percentiles over every leg command of the run.
  if (mode_ == "dds") {
    Json lat = Json::object();
    const char* names[] = {"to_leg_us", "compute_us", "to_sim_us"};
    for (std::size_t k = 0; k < 3; ++k) {
      Json p = Json::object();
      for (double q : {50.0, 90.0, 99.0}) p.set("p" + std::to_string(static_cast<int>(q)), percentile(latency_us_[k], q));
      p.set("max", latency_us_[k].empty() ? std::nan("")
                                           : *std::max_element(latency_us_[k].begin(), latency_us_[k].end()));
      lat.set(names[k], p);
    }
    timing.set("latency", lat);
  }
  timing.set("late_commands", o.late_commands);
  timing.set("overruns", o.overruns);
  timing.set("sensor_resends", o.resends);
  timing.set("reflex_missed", o.reflex_missed);
  timing.set("readers_renewed", o.readers_renewed);
  Json commands = Json::object();  // what became of the legs' commands (simulator/tick_loop.hpp, CommandCounts)
  commands.set("refused", o.timing.commands.refused);
  commands.set("clamped", o.timing.commands.clamped);
  commands.set("stale", o.timing.commands.stale);
  commands.set("foreign", o.timing.commands.foreign);
  timing.set("commands", commands);
  timing.set("tick_jitter_us_p50", o.jitter_p50_us);
  timing.set("tick_jitter_us_p99", o.jitter_p99_us);
  timing.set("tick_jitter_us_max", o.jitter_max_us);
  // The host's CPU over the run, start-up included (all cores): a realtime run's late commands on a virtual
  // machine often come with the hypervisor's steal rather than with our own load (docs/performance.md).
  const CpuTimes cpu_end = read_cpu_times();
  Json cpu = Json::object();
  const double total = cpu_start_.ok && cpu_end.ok ? static_cast<double>(cpu_end.total() - cpu_start_.total()) : 0.0;
  const double busy = total > 0 ? static_cast<double>(cpu_end.busy - cpu_start_.busy) / total : std::nan("");
  const double steal = total > 0 ? static_cast<double>(cpu_end.steal - cpu_start_.steal) / total : std::nan("");
  cpu.set("busy_share", busy);
  cpu.set("steal_share", steal);
  timing.set("host_cpu", cpu);
  if (scenario_.run.timing == "realtime") {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "realtime: %ld late commands, %ld overruns, tick start jitter p99 %.0f us; the host's CPU %.0f %% "
                  "busy, %.0f %% stolen by the hypervisor",
                  o.late_commands, o.overruns, o.jitter_p99_us, busy * 100, steal * 100);
    realtime_line_ = buf;
  }
  Json root = Json::object();
  Json run = Json::object();
  run.set("name", scenario_.run.name);
  run.set("seed", scenario_.run.seed);
  run.set("robot", scenario_.run.robot);
  root.set("run", run);
  root.set("timing", timing);
  std::string text = root.dump(2);
  try {
    if (rows_ > 0) {
      const analysis::GaitSummary g = analysis::analyze_run_dir(dir_, analysis_options(scenario_));
      text = analysis::merge_summary_json(text, g);
      summary_ = analysis::human_summary(g);
      std::ostringstream phases, stance;
      analysis::write_phase_series_csv(phases, g);
      analysis::write_stance_csv(stance, g);
      write_whole(fs::path(dir_) / "gait_phases.csv", phases.str());
      write_whole(fs::path(dir_) / "stance.csv", stance.str());
    }
  } catch (const std::exception& e) {
    analysis_error_ = e.what();
  }
  write_whole(fs::path(dir_) / "summary.json", text + "\n");
}

void RunDirectory::draw_figures(const std::string& bin_dir) const {
  const fs::path script = fs::path(NEUROLOCO_SOURCE_DIR) / "tools" / "report.py";
  if (!fs::exists(script)) return;
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' --analyzer '" + bin_dir + "/analyze_run' '" + dir_ +
                          "' > '" + dir_ + "/figures/report.log' 2>&1";
  if (std::system(cmd.c_str()) != 0)
    std::cerr << "orchestrator: drawing the figures failed; see " << dir_ << "/figures/report.log\n";
}

std::string RunDirectory::headline() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (%s, %s): %ld ticks, %.1f s simulated in %.2f s (%.1fx real time)",
                scenario_.run.name.c_str(), mode_.c_str(), scenario_.run.timing.c_str(), rows_,
                static_cast<double>(rows_) * scenario_.control_period(), wall_s_, rtf_);
  return std::string(buf) + (realtime_line_.empty() ? "" : "\n" + realtime_line_) +
         (summary_.empty() ? "" : "\n" + summary_);
}

Progress::Progress(bool enabled, double duration_s) : enabled_(enabled), duration_(duration_s) {}

void Progress::show(double t_sim) {
  if (!enabled_) return;
  const double now = monotonic_s();
  if (!started_) {  // the clock starts with the first tick, so start-up does not count
    started_ = true;
    start_ = now;
    t0_ = t_sim;
  }
  if (now - last_ < 0.25) return;
  last_ = now;
  const double el = now - start_;
  std::fprintf(stderr, "\r  t = %6.2f / %.1f s simulated   %6.1fx real time ", t_sim, duration_,
               el > 0 ? (t_sim - t0_) / el : 0.0);
  std::fflush(stderr);
  shown_ = true;
}

void Progress::done() {
  if (shown_) std::fprintf(stderr, "\n");
  shown_ = false;
}

}  // namespace neuroloco
