#include "common/process.hpp"

#include <sched.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace neuroloco {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() { return g_stop.load(); }

void set_fifo_priority(int priority) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi)
    throw std::runtime_error("real-time priority " + std::to_string(priority) + " is outside SCHED_FIFO's " +
                             std::to_string(lo) + "-" + std::to_string(hi));
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    const int e = errno;
    throw std::runtime_error("cannot set SCHED_FIFO priority " + std::to_string(priority) + ": " + std::strerror(e) +
                             (e == EPERM ? " (needs root or CAP_SYS_NICE, or `ulimit -r` of at least the priority; a "
                                           "container needs --cap-add SYS_NICE)"
                                         : ""));
  }
}

void reset_to_normal_scheduling() {
  sched_param sp{};
  sp.sched_priority = 0;
  (void)sched_setscheduler(0, SCHED_OTHER, &sp);
}

std::string scheduling_policy(pid_t pid) {
  const int policy = sched_getscheduler(pid);
  sched_param sp{};
  if (policy < 0 || sched_getparam(pid, &sp) != 0) return "unknown";
  switch (policy) {
    case SCHED_FIFO: return "SCHED_FIFO " + std::to_string(sp.sched_priority);
    case SCHED_RR: return "SCHED_RR " + std::to_string(sp.sched_priority);
    case SCHED_OTHER: return "SCHED_OTHER";
    default: return "policy " + std::to_string(policy);
  }
}

CpuTimes parse_cpu_times(const std::string& proc_stat) {
  CpuTimes c;
  std::istringstream in(proc_stat);
  std::string label;
  unsigned long long v[8] = {};  // user nice system idle iowait irq softirq steal
  if (!(in >> label) || label != "cpu") return c;
  for (auto& x : v)
    if (!(in >> x)) return c;
  c.busy = v[0] + v[1] + v[2] + v[5] + v[6];
  c.idle = v[3] + v[4];
  c.steal = v[7];
  c.ok = true;
  return c;
}

CpuTimes read_cpu_times() {
  std::ifstream f("/proc/stat");
  std::string line;
  if (!std::getline(f, line)) return {};
  return parse_cpu_times(line);
}

}  // namespace neuroloco
