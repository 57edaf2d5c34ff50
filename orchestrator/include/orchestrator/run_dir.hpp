// A run directory (docs/architecture.md, "A run on disk"): scenario.yaml, telemetry.csv, events.csv and injections.csv written as the run
// goes, summary.json and figures/ at the end.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/gait_analysis.hpp"
#include "common/process.hpp"
#include "run/inprocess.hpp"
#include "scenario/scenario.hpp"
#include "scenario/telemetry.hpp"

namespace neuroloco {

// The run analysis's options: the defaults under the scenario's `analysis:` section. Throws ParamError naming
// a bad key or value (the orchestrator checks it before any process starts).
analysis::AnalysisOptions analysis_options(const Scenario& s);

struct RunOutcome {
  bool completed = false;
  std::string failure;       // why not, for the user
  RunTiming timing;          // start-up and the ticks' wall time
  long late_commands = 0;    // realtime: leg commands that missed their tick
  long overruns = 0;         // realtime: ticks that ran into the next one's period
  long resends = 0;          // lockstep: sensor samples sent again to a leg that had not answered
  long reflex_missed = 0;    // leg commands computed without the previous tick's reflex
  long readers_renewed = 0;  // DDS: liveliness readers the simulator made again before tick 0 (a writer kept not alive)
  std::vector<std::pair<std::string, std::string>> process_scheduling;  // DDS: each started process's policy
  // realtime: how late each tick started after its due time (us): median, 99th percentile, max (NaN: lockstep)
  double jitter_p50_us = std::nan(""), jitter_p99_us = std::nan(""), jitter_max_us = std::nan("");
};

class RunDirectory {
 public:
  // Creates the directory (refusing one that already holds a run) and writes scenario.yaml.
  RunDirectory(const std::string& dir, const Scenario& s, const std::string& mode);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;
  // A tick's row of telemetry.csv (and of latency.csv). Rows are written in whole-row batches: at flush_rows(),
  // once kPendingBytes are pending, at finish() and when the directory is closed; a write that fails throws
  // (CsvFile).
  void add_row(const TelemetryRecord& r);
  void flush_rows();
  static constexpr std::size_t kPendingBytes = 64 * 1024;
  void add_event(double t, const std::string& kind, const std::string& detail, std::int64_t wall_ns);
  // injections.csv: wall_ns,action,process: what was done to a process (kill, restart), and when. docker/fault.sh
  // appends to the same file when it injects the faults of a run in containers.
  void add_injection(std::int64_t wall_ns, const std::string& action, const std::string& process);
  // Writes summary.json.
  void finish(const RunOutcome& o);
  // Draws the figures with tools/report.py (a failure there is reported, not fatal).
  void draw_figures(const std::string& bin_dir) const;
  std::string headline() const;
  const std::string& dir() const { return dir_; }
  const std::string& analysis_error() const { return analysis_error_; }  // "" when the analysis succeeded
  long rows() const { return rows_; }

 private:
  std::string dir_, mode_;
  Scenario scenario_;
  CsvFile telemetry_;
  EventLog events_;
  CsvFile injections_;
  CsvFile latency_;  // DDS runs: latency.csv, one row per leg command of each tick
  std::array<std::vector<double>, 3> latency_us_;  // to_leg, compute, to_sim over every command
  std::string rows_pending_, latency_pending_;  // whole rows not written yet
  long rows_ = 0;
  std::vector<double> loop_us_;
  std::string summary_, analysis_error_;
  std::string realtime_line_;  // a realtime run's late commands and the host's CPU, for the headline
  double wall_s_ = 0, rtf_ = 0;
  CpuTimes cpu_start_;  // the host's CPU times when the run directory was made
};

// Progress on a terminal: simulated time and real-time factor, redrawn in place a few times a second.
class Progress {
 public:
  Progress(bool enabled, double duration_s);
  void show(double t_sim);
  void done();

 private:
  bool enabled_;
  double duration_;
  double start_ = 0, last_ = -1, t0_ = 0;
  bool started_ = false, shown_ = false;
};

}  // namespace neuroloco
