// The distributed run: the orchestrator starts the six processes (simulator, body_reflex, four
// leg_controllers) as child processes, waits until every one is discovered and ready, publishes the scenario
// on run/control, records run/telemetry and run/event into the run directory, and stops everything.
#pragma once

#include <string>

#include "orchestrator/run_dir.hpp"

namespace neuroloco {

struct DdsRunOptions {
  std::string bin_dir;              // where the process executables are
  int domain = 0;                   // DDS domain of the run
  double discovery_timeout_s = 20;  // wait for every process to be ready
};

RunOutcome run_dds(const Scenario& s, const DdsRunOptions& o, RunDirectory& rd, Progress& progress);

}  // namespace neuroloco
