// Small pieces of a process's lifecycle shared by every executable: a stop flag set by SIGINT/SIGTERM (the
// handler only sets the flag; the main thread tears down), and the monotonic clock used for latencies.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <sys/types.h>

namespace neuroloco {

// Installs SIGINT and SIGTERM handlers that set the stop flag (and ignores SIGPIPE).
void install_stop_handlers();
bool stop_requested();

// Nanoseconds of the steady clock; comparable between processes of one host.
inline std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Nanoseconds of the wall clock (CLOCK_REALTIME): what a host's processes, its containers and a shell's
// `date +%s%N` share, for delays between events stamped by different programs (a kill and its detection).
inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Real-time scheduling: SCHED_FIFO at `priority` (1-99) for this process, inherited by the processes it starts
// afterwards (fork and exec keep the policy). Throws std::runtime_error naming the cause when the kernel refuses
// (without CAP_SYS_NICE, or RLIMIT_RTPRIO below the priority). docs/performance.md has what it measured.
void set_fifo_priority(int priority);
// Back to the normal time-sharing policy (for a child that must not inherit real-time priority, such as a load
// generator). Only a system call: safe between fork and exec.
void reset_to_normal_scheduling();
// A process's policy (this one's by default), e.g. "SCHED_FIFO 20" or "SCHED_OTHER"; "unknown" if it cannot be read.
std::string scheduling_policy(pid_t pid = 0);

// The host's CPU time since boot, all cores, in clock ticks (/proc/stat's first line). Steal is time a virtual
// CPU wanted to run while the hypervisor ran something else: on a shared virtual machine it delays wake-ups, and
// a realtime run's late commands with it. ok is false where /proc/stat cannot be read.
struct CpuTimes {
  bool ok = false;
  unsigned long long busy = 0, idle = 0, steal = 0;  // user+nice+system+irq+softirq; idle+iowait; steal
  unsigned long long total() const { return busy + idle + steal; }
};
CpuTimes read_cpu_times();
// Parses /proc/stat's text (for tests); ok is false when its first line is not the "cpu" totals.
CpuTimes parse_cpu_times(const std::string& proc_stat);

}  // namespace neuroloco
