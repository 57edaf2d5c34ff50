// One row of telemetry.csv per control tick (docs/architecture.md has the columns), built the same way by the in-process
// run and by the DDS simulator, so that the two can be compared byte for byte; and the writers of
// telemetry.csv and events.csv, which write as they go (a killed run stays readable up to its last row).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "common/legs.hpp"

namespace neuroloco {

// What a leg's controller reports with its command.
struct LegReport {
  double gamma = 0, cpg1 = 0, cpg2 = 0, fe = 0;
  std::array<double, 3> cmd{};
  double rfx2 = 0, rfx3 = 0;  // reflex commands used this tick
};

// Where a DDS tick's time goes for one leg (latency.csv; not in telemetry.csv, which must equal the in-process
// run's). NaN when the leg did not answer the tick, and in an in-process run.
struct LegLatency {
  double to_leg_us = std::nan(""), compute_us = std::nan(""), to_sim_us = std::nan("");
};

struct LegRecord {
  bool alive = false, contact = false;
  double grf = 0, fz = 0;
  double energy = 0;  // J since t = 0: the leg's servo work, sum of |tau omega| dt (cost of transport)
  LegReport report;
  std::array<double, 3> q{};
  LegLatency latency;
};

struct TelemetryRecord {
  long tick = 0;
  double t = 0;
  bool running = false;
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0, vx = 0;
  std::array<LegRecord, kLegCount> legs{};
  double loop_us = 0;
};

std::string telemetry_header();  // the header row (no newline)
// Appends one CSV row (with its newline) to `out`.
void append_csv_row(std::string& out, const TelemetryRecord& r);

// Appends rows to a file, flushing each one, so a reader (or a crash) sees every full row written.
class CsvFile {
 public:
  CsvFile() = default;
  CsvFile(const std::string& path, const std::string& header);  // throws std::runtime_error
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  CsvFile& operator=(CsvFile&& o) noexcept {
    std::swap(path_, o.path_);
    std::swap(f_, o.f_);
    return *this;
  }
  void write_line(const std::string& line);  // line without its newline
  void write_raw(const std::string& text);   // already newline-terminated rows
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

// events.csv: t,kind,detail,wall_ns (simulated time; CLOCK_REALTIME ns when it happened, see wall_ns())
class EventLog {
 public:
  explicit EventLog(const std::string& path) : file_(path, "t,kind,detail,wall_ns") {}
  void add(double t, const std::string& kind, const std::string& detail, std::int64_t wall_ns);

 private:
  CsvFile file_;
};

}  // namespace neuroloco
