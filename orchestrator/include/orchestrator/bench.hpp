// Benchmarks of the middleware's part: `orchestrator bench latency` measures, in one run on this machine, the
// floor (raw UDP loopback, Fast DDS ping-pong with the per-tick topics' QoS over shared memory and over UDP)
// and a fan-out to four echo processes and back (the shape of one tick) beside our lockstep tick, and prints
// their percentiles and ratios; then the full lockstep tick (wall_s / ticks of a DDS run) beside its floor, the
// fan-out to four over UDPv4 plus the plant's tick (wall_s / ticks of the same run in-process). `orchestrator bench rate` is in orchestrator/main.cpp.
#pragma once

#include <string>

namespace neuroloco {

struct BenchOptions {
  std::string self;          // this executable (the echo side runs as `self bench-echo`)
  int domain = 0;
  int samples = 2000;
  std::string loop_run_dir;  // a lockstep run whose loop_us to report beside the floor ("" = none)
  // The same scenario in-process: its wall_s / ticks is the plant's and the circuits' part of a tick, which with
  // the fan-out to four over UDPv4 makes the floor of a full lockstep tick, set beside loop_run_dir's wall_s / ticks.
  std::string inprocess_run_dir;
};

int bench_latency(const BenchOptions& o);
// The echo side of the DDS ping-pong.
int bench_echo(int domain, const std::string& transport);

}  // namespace neuroloco
