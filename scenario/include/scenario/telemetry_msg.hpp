// The telemetry record on the wire (run/telemetry) and back, for the DDS simulator and the recorder.
#pragma once

#include "neuroloco.h"
#include "scenario/telemetry.hpp"

namespace neuroloco {

msg::TelemetryRow to_msg(const TelemetryRecord& r, std::uint64_t run);
TelemetryRecord from_msg(const msg::TelemetryRow& m);

}  // namespace neuroloco
