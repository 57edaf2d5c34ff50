// Child processes the orchestrator starts and stops, by their ids.
#pragma once

#include <string>
#include <sys/types.h>
#include <vector>

namespace neuroloco {

struct Child {
  std::string name;  // "leg_RF", ...
  pid_t pid = -1;
  std::string log;   // its stdout and stderr
  bool exited = false;
  int status = 0;    // waitpid status once exited
};

// Starts `argv` with stdout and stderr to `log`, in this process's environment plus `env` ("KEY=VALUE", which
// replace variables of the same name); throws std::runtime_error. When this process runs SCHED_FIFO (the
// orchestrator's --rt-priority), the child runs `fifo_raise` real-time priorities above it (at most 99; what
// per-process priorities did is in docs/performance.md, "Priorities per process").
Child spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log,
            const std::vector<std::string>& env = {}, int fifo_raise = 0);
// Reaps children that have exited; returns the first one that exited since the last call, or nullptr.
Child* reap(std::vector<Child>& children);
// SIGKILL, now, and reaps it (a fault injected by the orchestrator).
void kill_now(Child& c);
// SIGTERM to the live ones, then SIGKILL to any still alive after `grace_s`; reaps them all.
void stop_all(std::vector<Child>& children, double grace_s);
std::string describe_exit(const Child& c);  // "exited with 1", "killed by signal 9"
std::string log_tail(const Child& c, int lines);

}  // namespace neuroloco
