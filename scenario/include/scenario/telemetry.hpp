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

// The columns of telemetry.csv, declared once (docs/architecture.md has what each means): the trunk's, then
// for every leg in kLegNames order its columns prefixed "<L>_", then loop_us. telemetry_header() and
// append_csv_row() write them in this order; the analysis reads them by these names.
inline constexpr std::array<const char*, 10> kTrunkColumns{"tick", "t",    "phase", "x",   "y",
                                                           "z",    "roll", "pitch", "yaw", "vx"};
inline constexpr std::array<const char*, 23> kLegColumns{
    "alive",  "contact", "grf",    "foot_height", "gamma1",   "o1",       "o2",     "fe",
    "q1",     "q2",      "q3",     "q_cmd1",      "q_cmd2",   "q_cmd3",   "rfx_hip2", "rfx_knee",
    "energy", "foot_x",  "foot_y", "foot_z",      "limited1", "limited2", "limited3"};
inline constexpr const char* kLoopColumn = "loop_us";

// What a leg's controller reports with its command, named as in the circuit (LegOutput) and the paper.
struct LegReport {
  double gamma1 = 0;              // the feedback gain (Eq. 5)
  double o1 = 0, o2 = 0;          // the CPG's outputs (Eq. 1)
  double fe = 0;                  // the forward model's expected force F_e (Eq. 4)
  std::array<double, 3> q_cmd{};  // the joint set points hip1, hip2, knee (rad)
  double rfx_hip2 = 0, rfx_knee = 0;  // the reflex inputs used this tick (N4, N5 of tick n - 1)
};

// Where a DDS tick's time goes for one leg (latency.csv; not in telemetry.csv, which must equal the in-process
// run's). NaN when the leg did not answer the tick, and in an in-process run.
struct LegLatency {
  double to_leg_us = std::nan(""), compute_us = std::nan(""), to_sim_us = std::nan("");
};

struct LegRecord {
  bool alive = false, contact = false;
  double grf = 0;
  double foot_height = 0;  // m: the foot's lowest point above the surface under it
  double energy = 0;  // J since t = 0: the leg's servo work, sum of |tau omega| dt (cost of transport)
  LegReport report;
  std::array<double, 3> q{};
  std::array<double, 3> foot{};  // the foot's contact-sphere centre in the world (m): L_foot_x, L_foot_y, L_foot_z
  std::array<double, 3> limited{};  // s since t = 0 that each servo (hip1, hip2, knee) spent at its torque limit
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

// Appends rows to a file, each written at once, so a reader (or a crash) sees every full row written. A write
// that fails (the disk full, a quota) throws std::runtime_error naming the file and the cause, and leaves the file
// as it was before that write: whole rows only, every one parseable.
class CsvFile {
 public:
  CsvFile() = default;
  CsvFile(const std::string& path, const std::string& header);  // throws std::runtime_error
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  CsvFile& operator=(CsvFile&& o) noexcept {
    std::swap(path_, o.path_);
    std::swap(fd_, o.fd_);
    std::swap(size_, o.size_);
    std::swap(rows_, o.rows_);
    return *this;
  }
  void write_line(const std::string& line);  // line without its newline
  void write_raw(const std::string& text);   // already newline-terminated rows
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  long long size_ = 0;  // bytes of whole rows in the file
  long rows_ = 0;       // lines written, the header included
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
