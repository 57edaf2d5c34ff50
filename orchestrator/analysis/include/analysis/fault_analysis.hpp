// The faults of a run: for each process the scenario killed, how fast its loss was seen, when it
// came back, how long the gait took to be stable again after the rejoin, and whether the robot fell.
// Read from the run directory's events.csv (t,kind,detail,wall_ns: fault_due, leg_lost / reflex_lost,
// restart_due, leg_rejoined / reflex_rejoined) and injections.csv (wall_ns,action,process: when the
// orchestrator or docker/fault.sh killed and restarted it), with the gait analysis of the telemetry.
//
//  - detection_ms: the wall time from the kill (injections.csv) to the simulator's loss event. Both are
//    CLOCK_REALTIME stamps of one host (its processes and containers share the clock).
//  - recovery_s: from the rejoin to the end of the first window of window_s that lies wholly after the rejoin
//    and from which every later window, up to the next kill or the run's end, is stable (the flat experiment's
//    criterion). NaN, recovered = false, when there is no such window.
//  - fell: the robot fell between the kill and the next kill (or the end).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/gait_analysis.hpp"

namespace neuroloco::analysis {

struct RunEvent {
  double t = kNaN;
  std::string kind, detail;
  std::int64_t wall_ns = 0;  // 0 when unknown (an events.csv of before the column)
};
struct Injection {
  std::int64_t wall_ns = 0;
  std::string action, process;  // kill | restart; leg_RF, ..., body_reflex
};
// The files as written by the orchestrator (a missing file reads as no rows; a malformed line throws
// TelemetryError naming it; a truncated last line is ignored).
std::vector<RunEvent> read_events_csv(const std::string& path);
std::vector<Injection> read_injections_csv(const std::string& path);

std::vector<FaultResult> analyze_faults(const GaitSummary& gait, const std::vector<RunEvent>& events,
                                        const std::vector<Injection>& injections);

// The gait analysis of a run directory: telemetry.csv, then the faults from events.csv and injections.csv, and
// the obstacle (obstacle_analysis.hpp) when scenario.yaml has one.
GaitSummary analyze_run_dir(const std::string& dir, const AnalysisOptions& opt = default_analysis_options());

}  // namespace neuroloco::analysis
