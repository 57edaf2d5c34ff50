// The telemetry reader: columns by header name, refusals that name what is missing, and a run killed mid-write.
#include <gtest/gtest.h>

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
      EXPECT_NEAR(t.legs[leg].fz[i], ref.legs[leg].fz[i], 1e-9);
      EXPECT_NEAR(t.legs[leg].grf[i], ref.legs[leg].grf[i], 1e-7);
    }
  }
  // Columns the analysis does not type are kept by name.
  ASSERT_TRUE(t.extra.count("loop_us"));
  ASSERT_TRUE(t.extra.count("LH_cpg2"));
  EXPECT_NEAR(t.extra.at("LH_cpg2")[100], ref.extra.at("LH_cpg2")[100], 1e-9);
}

TEST(TelemetryReader, ColumnOrderDoesNotMatterAndExtraColumnsAreKept) {
  // A hand-written file with the required columns shuffled and an unknown column.
  std::string head = "t,phase,tick,x,y,z,roll,pitch,yaw,vx,new_signal";
  std::string row = "0.5,running,30,0.1,0,0.38,0.01,0.02,0,0.1,7.5";
  for (const char* leg : {"LH", "RF", "LF", "RH"})
    for (const char* c : {"gamma", "fz", "grf", "contact"}) {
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
  EXPECT_DOUBLE_EQ(t.legs[RH].gamma[0], 0.25);
  EXPECT_DOUBLE_EQ(t.legs[RH].alive[0], 1);  // L_alive absent: assumed live
}

TEST(TelemetryReader, RefusesAMissingColumnNamingIt) {
  const std::string csv = to_csv(make_telemetry(short_run()), {"LF_fz"});
  try {
    parse_telemetry_csv(csv, "run/telemetry.csv");
    FAIL() << "a file without LF_fz was accepted";
  } catch (const TelemetryError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("LF_fz"), std::string::npos) << msg;
    EXPECT_NE(msg.find("run/telemetry.csv"), std::string::npos) << msg;
  }
}

TEST(TelemetryReader, NamesEveryMissingColumnAtOnce) {
  const std::string csv = to_csv(make_telemetry(short_run()), {"pitch", "RH_contact", "LH_gamma"});
  try {
    parse_telemetry_csv(csv);
    FAIL();
  } catch (const TelemetryError& e) {
    const std::string msg = e.what();
    for (const char* c : {"pitch", "RH_contact", "LH_gamma"}) EXPECT_NE(msg.find(c), std::string::npos) << msg;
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

}  // namespace
}  // namespace neuroloco::analysis
