// The in-process run: the same libraries as the distributed system (plant, four leg circuits, the reflex),
// linked into one process and stepped with the same delays (the reflex of tick n reaches the legs at n + 1).
// It is the reference the lockstep DDS run must equal, and the fast way to run a scenario.
#pragma once

#include <functional>
#include <string>

#include "scenario/scenario.hpp"
#include "scenario/telemetry.hpp"
#include "simulator/tick_loop.hpp"

namespace neuroloco {

struct RunSinks {
  std::function<void(const TelemetryRecord&)> row;                                 // every tick
  std::function<void(double t, const std::string& kind, const std::string& detail)> event;
  std::function<void(double t)> progress;                                          // now and then
};

struct RunTiming {
  double startup_s = 0;  // building the plant and controllers
  double wall_s = 0;     // the ticks themselves
  long ticks = 0;
  CommandCounts commands;  // what became of the legs' commands (refused, clamped)
};

RunTiming run_inprocess(const Scenario& s, const RunSinks& sinks);

}  // namespace neuroloco
