// The control tick loop of a run, written once: the simulator process drives it over DDS, the in-process run
// through direct calls. Each tick n it
//   1. announces the drop, and the scenario's faults due (events fault_due, restart_due), and in lockstep holds
//      the tick until the fault has taken effect (the process seen lost, or back);
//   2. follows the liveliness of the legs and the reflex (events leg_lost, leg_rejoined, reflex_lost,
//      reflex_rejoined; a lost leg goes limp under lost_leg_policy = limp, else keeps its last set point);
//   3. sends the plant's sensors of tick n to the legs and the body reflex, and collects the legs' commands of
//      tick n: lockstep waits for every live leg (sending a silent one its sensors again), realtime takes what
//      has come by the tick's deadline and counts the late legs;
//   4. records tick n (sensors, liveliness, the legs' reports) and steps the plant one control period.
// The reflex's one-tick delay is the transport's: the body reflex answers tick n, and the legs use that answer
// at tick n + 1.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "scenario/telemetry.hpp"
#include "simulator/plant.hpp"

namespace neuroloco {

// The record of tick n from the plant's sensors of tick n and the legs' reports for it.
TelemetryRecord make_record(long tick, const sim::PlantSensors& s, const std::array<bool, kLegCount>& alive,
                            const std::array<LegReport, kLegCount>& reports, double loop_us);

// How the loop reaches the four legs' controllers and the body reflex.
class TickTransport {
 public:
  virtual ~TickTransport() = default;
  // Tick n's sensors to every leg, and the body state to the reflex.
  virtual void send(std::uint32_t tick, const sim::PlantSensors& s) = 0;
  // Takes the commands that have come: those of `tick` set got[i] (once); the newest command of any tick up to
  // `tick` is leg i's set point and report.
  virtual void take(std::uint32_t tick, std::array<bool, kLegCount>& got, std::array<sim::LegSetPoint, kLegCount>& set,
                    std::array<LegReport, kLegCount>& reports) = 0;
  // Waits at most `timeout` for the commands of `tick` of every leg `awaited` (the live legs not answered yet).
  virtual void wait_for_commands(std::uint32_t tick, const std::array<bool, kLegCount>& awaited,
                                 std::chrono::milliseconds timeout) = 0;
  // Sends leg i this tick's sensors again (lockstep: a leg that has just joined, or a lost sample).
  virtual void resend(std::size_t leg) = 0;
  virtual bool leg_alive(std::size_t leg) = 0;
  virtual bool reflex_alive() = 0;
  // The body reflex has answered tick `tick` (its answer reaches the legs at tick + 1).
  virtual bool reflex_answered(long tick) = 0;
  // A scheduled fault is due: the process is to be killed, or started afresh. Over DDS the orchestrator (or
  // docker/fault.sh) acts on the event; in-process the transport does it.
  virtual void kill(const Fault&) {}
  virtual void restart(const Fault&) {}
  // Lets a process's liveliness change while the loop holds a tick (a short sleep over DDS).
  virtual void pause() {}
  // Where tick n's time went for leg i (over DDS; NaN otherwise).
  virtual LegLatency latency(std::size_t) const { return {}; }
};

struct TickPolicy {
  bool lockstep = true;
  // Lockstep: how long a live leg may leave a tick unanswered before it is sent that tick's sensors again.
  std::chrono::milliseconds resend_after{50};
  // Lockstep: how long a tick is held for a scheduled fault to take effect (the process seen lost, or back).
  std::chrono::milliseconds fault_wait{10000};
  // Lockstep: how long a tick is held when every leg was lost at once, for one to come back.
  std::chrono::milliseconds all_lost_wait{2000};
  bool measure_loop = true;  // record loop_us, the wall time from sending the sensors to the last command
};

struct TickSinks {
  std::function<void(const TelemetryRecord&)> row;  // every tick
  std::function<void(double t, const std::string& kind, const std::string& detail)> event;
  std::function<void(double t)> progress;  // every 60 ticks
  std::function<bool()> stop;              // true: end the run now (interrupted)
};

// What became of the legs' commands over a run (summary.json, timing.commands).
struct CommandCounts {
  long refused = 0;   // set points not applied at a tick, being non-finite: the leg's last good one was held
  long clamped = 0;   // set points outside a joint's range, clamped into it
  long stale = 0;     // DDS: commands older than one already used (a late sample), ignored
  long foreign = 0;   // DDS: commands from a second controller of a leg, refused (event duplicate_controller)
};

struct TickStats {
  long ticks = 0;       // ticks run
  bool interrupted = false;
  double wall_s = 0;
  long late = 0;        // realtime: commands that missed their tick (the newest one was used)
  long overruns = 0;    // realtime: ticks that ran into the next one's period
  long resends = 0;     // lockstep: sensors sent again to a silent leg
  std::vector<double> jitter_us;  // realtime: each tick's start after its due time
  CommandCounts commands;         // refused and clamped (the plant's); the transport adds stale and foreign
};

// Runs the scenario's ticks on `plant`.
TickStats run_ticks(const Scenario& s, sim::Plant& plant, TickTransport& transport, const TickPolicy& policy,
                    const TickSinks& sinks);

}  // namespace neuroloco
