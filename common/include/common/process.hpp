// Small pieces of a process's lifecycle shared by every executable: a stop flag set by SIGINT/SIGTERM (the
// handler only sets the flag; the main thread tears down), and the monotonic clock used for latencies.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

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

}  // namespace neuroloco
