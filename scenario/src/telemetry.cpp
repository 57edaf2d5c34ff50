#include "scenario/telemetry.hpp"

#include <charconv>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace neuroloco {

std::string telemetry_header() {
  std::string h;
  for (const char* c : kTrunkColumns) h += std::string(h.empty() ? "" : ",") + c;
  for (const char* L : kLegNames)
    for (const char* c : kLegColumns) h += std::string(",") + L + "_" + c;
  return h + "," + kLoopColumn;
}

namespace {
// ",%.10g" of v: std::to_chars's general format with a precision is printf's %g, several times faster.
void num(std::string& out, double v) {
  char buf[32];
  buf[0] = ',';
  const auto r = std::to_chars(buf + 1, buf + sizeof buf, v, std::chars_format::general, 10);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}
}  // namespace

void append_csv_row(std::string& out, const TelemetryRecord& r) {
  out += std::to_string(r.tick);
  num(out, r.t);
  out += r.running ? ",running" : ",held";
  for (double v : {r.x, r.y, r.z, r.roll, r.pitch, r.yaw, r.vx}) num(out, v);
  for (const LegRecord& l : r.legs) {
    out += l.alive ? ",1" : ",0";
    out += l.contact ? ",1" : ",0";
    for (double v : {l.grf, l.foot_height, l.report.gamma1, l.report.o1, l.report.o2, l.report.fe, l.q[0], l.q[1],
                     l.q[2], l.report.q_cmd[0], l.report.q_cmd[1], l.report.q_cmd[2], l.report.rfx_hip2,
                     l.report.rfx_knee, l.energy, l.foot[0], l.foot[1], l.foot[2], l.limited[0], l.limited[1],
                     l.limited[2]})
      num(out, v);
  }
  num(out, r.loop_us);
  out += '\n';
}

CsvFile::CsvFile(const std::string& path, const std::string& header)
    : path_(path), fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)) {
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  write_line(header);
}

CsvFile::~CsvFile() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvFile::write_line(const std::string& line) { write_raw(line + "\n"); }

void CsvFile::write_raw(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      // Drop the part of this write that did go in: the file ends with the last whole row.
      const bool cut = ::ftruncate(fd_, static_cast<off_t>(size_)) == 0 && ::lseek(fd_, static_cast<off_t>(size_), SEEK_SET) >= 0;
      throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(err) + "; " +
                               (cut ? "it keeps its " + std::to_string(rows_) + " lines written before, whole"
                                    : "its last line may be cut short"));
    }
    done += static_cast<std::size_t>(n);
  }
  size_ += static_cast<long long>(text.size());
  rows_ += static_cast<long>(std::count(text.begin(), text.end(), '\n'));
}

void EventLog::add(double t, const std::string& kind, const std::string& detail, std::int64_t wall_ns) {
  std::string d = detail;
  for (char& c : d)
    if (c == ',' || c == '\n') c = ';';
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  file_.write_line(std::string(buf) + "," + kind + "," + d + "," + std::to_string(wall_ns));
}

}  // namespace neuroloco
