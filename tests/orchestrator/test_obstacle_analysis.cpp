// The obstacle analysis on synthetic telemetry whose trunk path is prescribed: the stage boundaries, crossing,
// a stall at the box, a crossing too late or after a fall, and the box read from a run's scenario.yaml.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

#include "analysis/json.hpp"
#include "analysis/obstacle_analysis.hpp"
#include "analysis/summary_json.hpp"
#include "synthetic_telemetry.hpp"

namespace neuroloco::analysis {
namespace {

using namespace testing;
namespace fs = std::filesystem;

constexpr double kTick = 1.0 / 60;
const ObstacleBox kBox{1.0, 1.5, 0.092};  // near face, far face, height

// A trot whose trunk follows x(t - drop), with a pitch bump of `pitch_amp` while the hips are over the box's
// near face (the climb), and the given fall (pitch beyond 0.5 rad from fall_at on).
struct Path {
  double duration = 30, drop = 4;
  std::function<double(double)> x;
  double y = 0;  // the trunk's constant y
  double fall_at = kNaN;
};
ObstacleResult run(const Path& p, AnalysisOptions opt = default_analysis_options(), ObstacleBox box = kBox) {
  SyntheticRun r;
  r.duration_s = p.duration;
  r.drop_s = p.drop;
  const double fall_at = p.fall_at;
  r.pitch = [fall_at](double t) { return std::isfinite(fall_at) && t >= fall_at ? -0.8 : 0.0; };
  Telemetry tel = make_telemetry(r);
  for (std::size_t i = 0; i < tel.size(); ++i) {
    tel.x[i] = tel.running[i] ? p.x(tel.t[i] - p.drop) : 0.0;
    tel.y[i] = p.y;
    // Nose up by 0.2 rad while climbing (the fore hips past the face, the hind hips not yet).
    if (!(std::isfinite(fall_at) && tel.t[i] >= fall_at) && tel.x[i] >= 0.75 && tel.x[i] < 1.25) tel.pitch[i] = -0.2;
  }
  return analyze_obstacle(tel, analyze(tel, opt), box);
}

TEST(ObstacleAnalysis, ASteadyWalkCrossesWithStagesWhereTheHipsMeetTheBox) {
  Path p;
  p.x = [](double s) { return 0.1 * s; };  // 0.1 m/s from the drop
  const ObstacleResult r = run(p);
  ASSERT_TRUE(r.present);
  EXPECT_DOUBLE_EQ(r.target_x, 1.8);  // far face 1.5 + 0.3
  EXPECT_TRUE(r.crossed);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.cross_after_drop_s, 18.0, kTick + 1e-9);
  ASSERT_EQ(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].name, "approach");
  EXPECT_EQ(r.stages[1].name, "climb");
  EXPECT_EQ(r.stages[2].name, "cross");
  // approach: the fore hips (x + 0.25) reach the face at x = 0.75, 7.5 s after the drop; climb: the hind hips
  // (x - 0.25) pass it at x = 1.25, 12.5 s; cross: x = 1.8, 18 s. Each stage starts where the one before ended.
  EXPECT_NEAR(r.stages[0].start_s, 4.0, kTick);
  EXPECT_NEAR(r.stages[0].end_s, 4.0 + 7.5, kTick + 1e-9);
  EXPECT_NEAR(r.stages[1].end_s, 4.0 + 12.5, kTick + 1e-9);
  EXPECT_NEAR(r.stages[2].end_s, 4.0 + 18.0, kTick + 1e-9);
  EXPECT_DOUBLE_EQ(r.stages[1].start_s, r.stages[0].end_s);
  for (const auto& s : r.stages) EXPECT_TRUE(s.reached) << s.name;
  EXPECT_NEAR(r.stages[0].dx_m, 0.75, 0.01);
  EXPECT_NEAR(r.stages[1].dx_m, 0.5, 0.01);
  // The pitch bump is the climb's and nobody else's (the boundary tick belongs to both neighbours).
  EXPECT_NEAR(r.stages[1].pitch_max_abs, 0.2, 1e-12);
  EXPECT_NEAR(r.stages[1].pitch_mean, -0.2, 0.01);
  EXPECT_LT(r.stages[1].pitch_std, 0.05);
  EXPECT_NEAR(r.stages[0].pitch_mean, 0.0, 0.01);
  EXPECT_NEAR(r.stages[2].pitch_mean, 0.0, 0.01);
}

TEST(ObstacleAnalysis, AStallAtTheFaceLeavesTheClimbUnfinishedAndNoCrossStage) {
  Path p;
  p.x = [](double s) { return std::min(0.1 * s, 0.9); };  // the fore hips get 0.15 m past the face, then stop
  const ObstacleResult r = run(p);
  EXPECT_FALSE(r.crossed);
  EXPECT_TRUE(std::isnan(r.cross_t));
  EXPECT_NEAR(r.x_max, 0.9, 1e-12);
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_TRUE(r.stages[0].reached);
  EXPECT_FALSE(r.stages[1].reached);
  EXPECT_NEAR(r.stages[1].end_s, 30.0 - kTick, kTick + 1e-9);  // the run's last tick
}

TEST(ObstacleAnalysis, ACrossingLaterThanTheLimitOrAfterAFallDoesNotCount) {
  Path slow;
  slow.duration = 60;
  slow.x = [](double s) { return 0.04 * s; };  // x = 1.8 at 45 s after the drop
  const ObstacleResult late = run(slow);
  EXPECT_NEAR(late.cross_after_drop_s, 45.0, kTick + 1e-9);
  EXPECT_FALSE(late.crossed);
  AnalysisOptions longer = default_analysis_options();
  longer.obstacle_max_time_s = 50;
  EXPECT_TRUE(run(slow, longer).crossed);

  Path fallen;
  fallen.x = [](double s) { return 0.1 * s; };
  fallen.fall_at = 10;  // pitched over at x = 0.6, still "moving" (a body sliding on)
  const ObstacleResult f = run(fallen);
  EXPECT_TRUE(f.fell);
  EXPECT_FALSE(f.crossed);
  // The stages stop at the fall: the approach is cut short.
  ASSERT_EQ(f.stages.size(), 1u);
  EXPECT_FALSE(f.stages[0].reached);
  EXPECT_LE(f.stages[0].end_s, 10.0);
}

TEST(ObstacleAnalysis, WalkingPastTheBoxBesideItIsNotACrossing) {
  Path p;
  p.x = [](double s) { return 0.1 * s; };
  p.y = 1.2;  // beside a box 2 m wide
  ObstacleBox narrow = kBox;
  narrow.half_width = 1.0;
  const ObstacleResult beside = run(p, default_analysis_options(), narrow);
  EXPECT_TRUE(std::isfinite(beside.cross_t));
  EXPECT_TRUE(beside.went_around);
  EXPECT_FALSE(beside.crossed);
  p.y = 0.8;  // over it
  const ObstacleResult over = run(p, default_analysis_options(), narrow);
  EXPECT_FALSE(over.went_around);
  EXPECT_TRUE(over.crossed);
}

TEST(ObstacleAnalysis, TheBoxComesFromTheRunsScenarioAndTheSummaryHasItsSection) {
  const fs::path dir = fs::temp_directory_path() / ("obstacle_analysis_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto write = [&](const std::string& text) {
    std::ofstream(dir / "scenario.yaml") << text;
    return (dir / "scenario.yaml").string();
  };
  ObstacleBox b;
  EXPECT_FALSE(read_obstacle_box((dir / "none.yaml").string(), b));
  EXPECT_FALSE(read_obstacle_box(write("name: flat\n"), b));
  EXPECT_FALSE(read_obstacle_box(write("terrain:\n  obstacle:\n    enabled: false\n    distance: 1\n"), b));
  ASSERT_TRUE(read_obstacle_box(
      write("terrain:\n  obstacle:\n    enabled: true\n    height: 0.092\n    distance: 1.5\n    depth: 0.6\n"
            "    width: 2\n"), b));
  EXPECT_DOUBLE_EQ(b.half_width, 1.0);
  EXPECT_DOUBLE_EQ(b.near_x, 1.5);
  EXPECT_DOUBLE_EQ(b.far_x, 2.1);
  EXPECT_DOUBLE_EQ(b.height, 0.092);
  EXPECT_THROW(read_obstacle_box(write("terrain: [unclosed\n"), b), TelemetryError);
  EXPECT_THROW(read_obstacle_box(write("terrain:\n  obstacle:\n    enabled: true\n    depth: 0.6\n"), b), TelemetryError);
  fs::remove_all(dir);

  GaitSummary s = analyze(make_telemetry(SyntheticRun{}));
  EXPECT_TRUE(summary_to_json(s).at("obstacle").is_null());
  Path p;
  p.x = [](double t) { return 0.1 * t; };
  s.obstacle = run(p);
  const Json j = summary_to_json(s).at("obstacle");
  EXPECT_TRUE(j.at("crossed").as_bool());
  EXPECT_DOUBLE_EQ(j.at("box").at("far_x").as_number(), 1.5);
  EXPECT_EQ(j.at("stages").size(), 3u);
  EXPECT_EQ(j.at("stages").at(std::size_t{1}).at("name").as_string(), "climb");
}

}  // namespace
}  // namespace neuroloco::analysis
