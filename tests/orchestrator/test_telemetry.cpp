// The telemetry reader: columns by header name, refusals that name what is missing, and a run killed mid-write.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/telemetry.hpp"
#include "synthetic_telemetry.hpp"

namespace neuroloco::analysis {
namespace {

using testing::make_telemetry;
using testing::SyntheticRun;
using testing::to_csv;

SyntheticRun short_run() {
  SyntheticRun r;
  r.duration_s = 6;
  r.drop_s = 2;
  return r;
}

TEST(TelemetryReader, ReadsEveryContractColumnByName) {
  const Telemetry ref = make_telemetry(short_run());
  const Telemetry t = parse_telemetry_csv(to_csv(ref));
  ASSERT_EQ(t.size(), ref.size());
  EXPECT_EQ(t.ignored_trailing_lines, 0u);
  for (std::size_t i = 0; i < t.size(); i += 37) {
    EXPECT_NEAR(t.t[i], ref.t[i], 1e-9);
    EXPECT_EQ(t.running[i], ref.running[i]);
    EXPECT_NEAR(t.x[i], ref.x[i], 1e-9);
    for (std::size_t leg = 0; leg < 4; ++leg) {
      EXPECT_EQ(t.legs[leg].contact[i], ref.legs[leg].contact[i]);
      EXPECT_NEAR(t.legs[leg].foot_height[i], ref.legs[leg].foot_height[i], 1e-9);
      EXPECT_NEAR(t.legs[leg].grf[i], ref.legs[leg].grf[i], 1e-7);
    }
  }
  // Columns the analysis does not type are kept by name.
  ASSERT_TRUE(t.extra.count("loop_us"));
  ASSERT_TRUE(t.extra.count("LH_o2"));
  EXPECT_NEAR(t.extra.at("LH_o2")[100], ref.extra.at("LH_o2")[100], 1e-9);
}

TEST(TelemetryReader, ColumnOrderDoesNotMatterAndExtraColumnsAreKept) {
  // A hand-written file with the required columns shuffled and an unknown column.
  std::string head = "t,phase,tick,x,y,z,roll,pitch,yaw,vx,new_signal";
  std::string row = "0.5,running,30,0.1,0,0.38,0.01,0.02,0,0.1,7.5";
  for (const char* leg : {"LH", "RF", "LF", "RH"})
    for (const char* c : {"gamma1", "foot_height", "grf", "contact"}) {
      head += std::string(",") + leg + "_" + c;
      row += std::string(",") + (std::string(c) == "contact" ? "1" : "0.25");
    }
  const Telemetry t = parse_telemetry_csv(head + "\n" + row + "\n");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t.t[0], 0.5);
  EXPECT_DOUBLE_EQ(t.tick[0], 30);
  EXPECT_TRUE(t.running[0]);
  EXPECT_DOUBLE_EQ(t.extra.at("new_signal")[0], 7.5);
  EXPECT_DOUBLE_EQ(t.legs[LF].contact[0], 1);
  EXPECT_DOUBLE_EQ(t.legs[RH].gamma1[0], 0.25);
  EXPECT_DOUBLE_EQ(t.legs[RH].alive[0], 1);  // L_alive absent: assumed live
}

TEST(TelemetryReader, RefusesAMissingColumnNamingIt) {
  const std::string csv = to_csv(make_telemetry(short_run()), {"LF_foot_height"});
  try {
    parse_telemetry_csv(csv, "run/telemetry.csv");
    FAIL() << "a file without LF_foot_height was accepted";
  } catch (const TelemetryError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("LF_foot_height"), std::string::npos) << msg;
    EXPECT_NE(msg.find("run/telemetry.csv"), std::string::npos) << msg;
  }
}

TEST(TelemetryReader, NamesEveryMissingColumnAtOnce) {
  const std::string csv = to_csv(make_telemetry(short_run()), {"pitch", "RH_contact", "LH_gamma1"});
  try {
    parse_telemetry_csv(csv);
    FAIL();
  } catch (const TelemetryError& e) {
    const std::string msg = e.what();
    for (const char* c : {"pitch", "RH_contact", "LH_gamma1"}) EXPECT_NE(msg.find(c), std::string::npos) << msg;
  }
}

TEST(TelemetryReader, IgnoresALastLineCutMidWrite) {
  const Telemetry ref = make_telemetry(short_run());
  std::string csv = to_csv(ref);
  ASSERT_EQ(csv.back(), '\n');
  // Cut inside the last row: no newline, some fields missing.
  const std::size_t last_start = csv.rfind('\n', csv.size() - 2) + 1;
  for (std::size_t cut : {last_start + 3, last_start + (csv.size() - last_start) / 2, csv.size() - 2}) {
    const Telemetry t = parse_telemetry_csv(csv.substr(0, cut));
    EXPECT_EQ(t.size(), ref.size() - 1) << "cut at " << cut;
    EXPECT_EQ(t.ignored_trailing_lines, 1u);
  }
  // The same with CRLF line ends.
  std::string crlf;
  for (char c : csv) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Telemetry t = parse_telemetry_csv(crlf.substr(0, crlf.size() - 5));
  EXPECT_EQ(t.size(), ref.size() - 1);
  // A complete file is read whole.
  EXPECT_EQ(parse_telemetry_csv(crlf).size(), ref.size());
}

TEST(TelemetryReader, IgnoresAShortTerminatedLastLineButRefusesABadLineInside) {
  const std::string csv = to_csv(make_telemetry(short_run()));
  const std::size_t last_start = csv.rfind('\n', csv.size() - 2) + 1;
  const std::string short_last = csv.substr(0, last_start) + "360,6.0,running\n";
  EXPECT_EQ(parse_telemetry_csv(short_last).ignored_trailing_lines, 1u);

  // The same broken row in the middle of the file is an error naming its line.
  const std::size_t second_row = csv.find('\n', csv.find('\n') + 1) + 1;
  const std::string broken = csv.substr(0, second_row) + "1,0.0167,held\n" + csv.substr(second_row);
  try {
    parse_telemetry_csv(broken, "t.csv");
    FAIL();
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(TelemetryReader, HeaderOnlyGivesNoRowsAndEmptyFileIsRefused) {
  const std::string csv = to_csv(make_telemetry(short_run()));
  EXPECT_EQ(parse_telemetry_csv(csv.substr(0, csv.find('\n') + 1)).size(), 0u);
  EXPECT_THROW(parse_telemetry_csv(""), TelemetryError);
  EXPECT_THROW(read_telemetry_csv("/nonexistent/telemetry.csv"), TelemetryError);
}

// The writer's header and rows and the reader agree: every column declared once (scenario/telemetry.hpp) is
// written in its place and read back by its name.
TEST(TelemetryColumns, WrittenRowsReadBackByTheirDeclaredNames) {
  neuroloco::TelemetryRecord r;
  r.tick = 7;
  r.t = 0.125;
  r.running = true;
  r.pitch = -0.03;
  for (std::size_t i = 0; i < neuroloco::kLegCount; ++i) {
    auto& l = r.legs[i];
    const double k = static_cast<double>(i + 1);
    l.alive = l.contact = true;
    l.grf = 10 * k;
    l.foot_height = 0.001 * k;
    l.energy = 2 * k;
    l.q = {0.1 * k, 0.2 * k, 0.3 * k};
    l.report = {0.05 * k, 0.5, -0.5, 0.7 * k, {1.0, 2.0, 3.0 * k}, 0.01 * k, -0.02 * k};
  }
  std::string csv = neuroloco::telemetry_header() + "\n";
  neuroloco::append_csv_row(csv, r);
  const std::string header = csv.substr(0, csv.find('\n'));
  const std::string row = csv.substr(header.size() + 1);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1,
            neuroloco::kTrunkColumns.size() + neuroloco::kLegCount * neuroloco::kLegColumns.size() + 1);
  const Telemetry t = parse_telemetry_csv(csv);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t.pitch[0], -0.03);
  EXPECT_DOUBLE_EQ(t.legs[LF].foot_height[0], 0.003);
  EXPECT_DOUBLE_EQ(t.legs[LH].gamma1[0], 0.2);
  EXPECT_DOUBLE_EQ(t.legs[RH].grf[0], 20);
  EXPECT_DOUBLE_EQ(t.extra.at("LH_fe")[0], 2.8);
  EXPECT_DOUBLE_EQ(t.extra.at("LF_q_cmd3")[0], 9.0);
  EXPECT_DOUBLE_EQ(t.extra.at("RH_rfx_knee")[0], -0.04);
  EXPECT_DOUBLE_EQ(t.extra.at("RF_q2")[0], 0.2);
  EXPECT_DOUBLE_EQ(t.extra.at("RF_o2")[0], -0.5);
}

}  // namespace
}  // namespace neuroloco::analysis
