// The body under an imposed rhythm (docs/locomotion.md), shortened: scenarios/trot_imposed.yaml and
// walk_imposed.yaml for 24 s (20 s after the drop) in-process, over three seeds (three landing phases), must trot
// at least 0.35 m/s and walk at least 0.25 m/s over the last 10 s, in their own footfall patterns (the mean
// relative phases near the gait's), every foot's median swing clearance at least 60 mm, few split stances (mean stance pieces
// per stride <= 1.1 for the trot and 1.2 for the walk; the target is one), a duty factor in 0.45-0.75, the heading
// within 0.15 rad over the last 10 s, no fall. A change to the body, the joint map or the circuits that
// breaks either gait fails here; research/locomotion.py measures the full 40 s, 10-seed table.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/json.hpp"
#include "common/gait_patterns.hpp"
#include "system_helpers.hpp"

namespace neuroloco {
namespace {

using analysis::Json;
using namespace neuroloco_test;

struct GaitLimits {
  double min_speed;        // m/s over the last 10 s
  GaitName footfalls;      // the gait whose footfall pattern the run shows
  double footfall_tol;     // cycles: the run's largest distance to that pattern (summary.json's gait.distance)
  double max_pieces;       // mean stance pieces per stride, per leg (the target is 1)
};

// One in-process run of scenarios/<scenario>.yaml with a seed (seed and plant.noise.seed) and more overrides; its
// run directory, or "" (and a failure) if it did not run.
std::string run_inprocess(const std::string& scenario, const std::string& tag, int seed,
                          const std::vector<std::string>& sets) {
  const std::string dir = fresh_dir(scenario + "_" + tag + std::to_string(seed));
  std::vector<std::string> argv = {kBin + "/orchestrator", "run", kSrc + "/scenarios/" + scenario + ".yaml",
                                   "--mode", "inprocess", "--out", dir, "--no-figures",
                                   "--set", "seed=" + std::to_string(seed),
                                   "--set", "plant.noise.seed=" + std::to_string(seed)};
  for (const auto& kv : sets) argv.insert(argv.end(), {"--set", kv});
  std::string log;
  const int rc = run(argv, &log);
  EXPECT_EQ(rc, 0) << log;
  return rc == 0 ? dir : "";
}

// One imposed gait over three landing phases, 20 s after the drop: no fall, its speed, every foot's median
// clearance at least 60 mm, its stance pieces, a duty factor in 0.45-0.75, the heading within 0.15 rad, and its
// footfall pattern.
void expect_imposed_gait(const std::string& scenario, const GaitLimits& lim) {
  for (int seed : {1, 2, 3}) {
    const std::string dir = run_inprocess(scenario, "", seed, {"duration=24"});
    ASSERT_FALSE(dir.empty());
    const Json s = Json::parse(slurp(dir + "/summary.json"));
    const Json& lo = s.at("locomotion");
    std::cout << scenario << " seed " << seed << ": " << lo.at("speed_mps").as_number() << " m/s, heading change "
              << lo.at("heading_change_rad").as_number() << " rad, footfalls nearest "
              << s.at("gait").at("nearest").at("name").as_string() << "\n";
    EXPECT_LE(s.at("gait").at("distance").at(to_string(lim.footfalls)).as_number(), lim.footfall_tol)
        << "seed " << seed;
    EXPECT_FALSE(s.at("stability").at("fell").as_bool()) << "seed " << seed;
    EXPECT_GE(lo.at("speed_mps").as_number(), lim.min_speed) << "seed " << seed;
    EXPECT_LE(std::abs(lo.at("heading_change_rad").as_number()), 0.15) << "seed " << seed;
    for (const char* leg : {"RF", "RH", "LF", "LH"}) {
      EXPECT_GE(lo.at("swing_clearance_m").at(leg).as_number(), 0.06) << leg << " seed " << seed;
      EXPECT_LE(lo.at("stance_pieces_per_stride").at(leg).as_number(), lim.max_pieces) << leg << " seed " << seed;
      const double duty = lo.at("duty_factor").at(leg).as_number();
      EXPECT_GE(duty, 0.45) << leg << " seed " << seed;
      EXPECT_LE(duty, 0.75) << leg << " seed " << seed;
    }
  }
}

// The two feet of each of the trot's diagonal pairs land 0.12-0.18 cycle apart (docs/locomotion.md), beyond the
// analysis's 0.1 for a named gait: its footfalls are held within 0.2 cycle of the trot's.
TEST(Locomotion, ImposedTrotIsFastHighSteppingAndStraightOverThreeLandingPhases) {
  expect_imposed_gait("trot_imposed", {0.35, GaitName::Trot, 0.2, 1.1});
}

// The walk's fore feet lose the ground for 50 ms late in a stance in 6-17 % of their strides (docs/locomotion.md):
// its stance pieces are held at 1.2, not at the target's 1.
TEST(Locomotion, ImposedWalkIsADiagonalSequenceWalkHighSteppingAndStraightOverThreeLandingPhases) {
  expect_imposed_gait("walk_imposed", {0.25, GaitName::DiagonalSequenceWalk, 0.1, 1.2});
}

// The stumble reflex (not in the paper; scenarios/obstacle_imposed_stumble.yaml): the imposed walk's hind feet meet
// the 92 mm box's face while they swing, and without it the walk does not get up (0 of 30 seeds in
// docs/locomotion.md); with it a foot that meets the face lifts itself (11 of 30 got up). Over seeds 1-10 (16 s
// after the drop: every climb there ends within 7 s of it) the walk without it climbs in at most 1, with it in at
// least 3 (4 measured). On flat ground the reflex never fires: the walk's run with it is the run without it.
TEST(Locomotion, TheStumbleReflexGetsTheWalkUpTheBoxWhoseFaceItsHindFeetMeetAndNeverFiresOnTheFlat) {
  auto climbed = [](const std::string& scenario, int seed) {
    const std::string dir = run_inprocess(scenario, "", seed, {"duration=20"});
    if (dir.empty()) return false;
    const Json s = Json::parse(slurp(dir + "/summary.json"));
    const Json& stages = s.at("obstacle").at("stages");
    for (std::size_t i = 0; i < stages.size(); ++i)
      if (stages.at(i).at("name").as_string() == "climb") return stages.at(i).at("reached").as_bool();
    return false;
  };
  int plain = 0, stumble = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    plain += climbed("obstacle_imposed", seed);
    stumble += climbed("obstacle_imposed_stumble", seed);
  }
  std::cout << "92 mm box, seeds 1-10: climbed " << plain << " without the stumble reflex, " << stumble << " with it\n";
  EXPECT_LE(plain, 1);
  EXPECT_GE(stumble, 3);

  std::string telemetry[2];
  for (int on = 0; on < 2; ++on) {
    const std::string dir = run_inprocess("walk_imposed", on ? "stumble" : "plain", 1,
                                          {"duration=24", std::string("controller.stumble_knee=") + (on ? "0.6" : "0")});
    ASSERT_FALSE(dir.empty());
    telemetry[on] = slurp(dir + "/telemetry.csv");
  }
  ASSERT_FALSE(telemetry[0].empty());
  EXPECT_TRUE(telemetry[0] == telemetry[1]) << "the stumble reflex fired on flat ground";
}

}  // namespace
}  // namespace neuroloco
