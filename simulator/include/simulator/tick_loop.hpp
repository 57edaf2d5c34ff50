// What the simulator records of one control tick, for the simulator process and the in-process run.
#pragma once

#include <array>

#include "scenario/scenario.hpp"
#include "scenario/telemetry.hpp"
#include "simulator/plant.hpp"

namespace neuroloco {

// The record of tick n from the plant's sensors of tick n and the legs' reports for it.
TelemetryRecord make_record(long tick, const sim::PlantSensors& s, const std::array<bool, kLegCount>& alive,
                            const std::array<LegReport, kLegCount>& reports, double loop_us);

}  // namespace neuroloco
