// A run's telemetry.csv (docs/architecture.md, "A run on disk"), read by header name into columns.
//
// The columns are declared once, in scenario/telemetry.hpp. The reader needs only the ones the analysis uses
// (every trunk column and, for every leg, kRequiredLegColumns); it refuses a file that lacks any of them and names every missing one. Other columns
// (the neural signals, joint angles, loop_us, anything added later) are kept by name in `extra`, so new
// columns never break it. Rows are written as a run goes and a run may be killed mid-write: a last line that
// is not terminated by a newline, or that is short of fields, is ignored and counted (`ignored_trailing_lines`).
// A malformed line anywhere else is an error naming the line.
#pragma once

#include <array>
#include <cstddef>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/legs.hpp"
#include "scenario/telemetry.hpp"

namespace neuroloco::analysis {

// Legs in the project's one order (common/legs.hpp): right front, right hind, left front, left hind.
using neuroloco::kLegNames;
using neuroloco::Leg;
using neuroloco::RF;
using neuroloco::RH;
using neuroloco::LF;
using neuroloco::LH;
inline constexpr int kLegs = kLegCount;

// Columns without a leg prefix that the reader requires: the trunk's.
inline constexpr const auto& kRequiredPoseColumns = kTrunkColumns;
// Per-leg columns the reader requires, as suffixes of "<LEG>_" (of kLegColumns).
inline constexpr std::array<const char*, 4> kRequiredLegColumns = {"contact", "grf", "foot_height", "gamma1"};

// Thrown for a file that cannot be read as telemetry; the message is meant for the user as it is.
class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LegTelemetry {
  std::vector<double> contact;  // L_contact: 0/1 as the simulator flagged it
  std::vector<double> grf;      // L_grf: vertical ground reaction force (N)
  std::vector<double> foot_height;  // L_foot_height: the foot's lowest point above the surface under it (m)
  std::vector<double> gamma1;       // L_gamma1: the feedback gain
  std::vector<double> alive;    // L_alive if present, else all 1
};

struct Telemetry {
  std::vector<double> tick, t;
  std::vector<bool> running;  // phase == "running" (after the drop); anything else ("held", ...) is false
  std::vector<double> x, y, z, roll, pitch, yaw, vx;
  std::array<LegTelemetry, kLegs> legs;
  // Every other column, by header name; a cell that is not a number reads as NaN.
  std::map<std::string, std::vector<double>> extra;
  std::size_t ignored_trailing_lines = 0;  // a truncated last line (run killed mid-write)

  std::size_t size() const { return t.size(); }
  // Reserves room for n rows in every typed column (for code that builds telemetry in memory).
  void reserve(std::size_t n);
};

// Parses telemetry CSV text. `source` names the file in error messages.
Telemetry parse_telemetry_csv(const std::string& text, const std::string& source = "telemetry.csv");
// Reads and parses a file; throws TelemetryError if it cannot be opened.
Telemetry read_telemetry_csv(const std::string& path);

// The leg-prefixed column name, e.g. leg_column(LF, "grf") == "LF_grf".
std::string leg_column(int leg, const std::string& suffix);

}  // namespace neuroloco::analysis
