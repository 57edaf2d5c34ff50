// The distributed run: the orchestrator starts the six processes (simulator, body_reflex, four
// leg_controllers) as child processes, waits until every one is discovered and ready, publishes the scenario
// on run/control, records run/telemetry and run/event into the run directory, and stops everything. It
// injects the scenario's faults when the simulator announces them: SIGKILL, then a fresh process.
// Attached (docker-compose), it starts nothing: it waits for the six processes that others started, runs and
// records the scenario, and ends the run with STOP; faults are then injected from outside (docker/fault.sh).
#pragma once

#include <string>
#include <vector>

#include "orchestrator/run_dir.hpp"

namespace neuroloco {

struct DdsRunOptions {
  std::string bin_dir;              // where the process executables are
  int domain = 0;                   // DDS domain of the run
  double discovery_timeout_s = 20;  // wait for every process to be ready
  bool attach = false;              // start no process: wait for the six started by others
  // DDS Security (docs/security.md): the certificate folder of the run ("" = not secured). The orchestrator's
  // participant takes its identity "orchestrator" from it, and each process it starts its own, through
  // $NEUROLOCO_SECURITY_DIR. With make_certs, scripts/make_certs.sh makes (or checks) the folder first.
  std::string security_dir;
  bool make_certs = false;
};

// Runs scripts/make_certs.sh DIR, its output to `log`; throws std::runtime_error with the end of the log if it fails.
void make_certificates(const std::string& dir, const std::string& log);

// The status names of the six processes of a run.
const std::vector<std::string>& process_names();

RunOutcome run_dds(const Scenario& s, const DdsRunOptions& o, RunDirectory& rd, Progress& progress);

}  // namespace neuroloco
