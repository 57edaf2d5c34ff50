// The body under an imposed rhythm (docs/locomotion.md), shortened: scenarios/trot_imposed.yaml for 24 s (20 s
// after the drop) in-process, over three seeds (three landing phases), must trot: at least 0.35 m/s over the
// last 10 s, every foot's median swing clearance at least 60 mm, at most one split stance in ten strides (mean
// stance pieces per stride <= 1.1; the target is one), a duty factor in 0.45-0.75, the heading within 0.15 rad
// over the last 10 s, no fall. A change to the body, the joint map or the
// circuits that breaks the trot fails here; research/locomotion.py measures the full 40 s, 10-seed table.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analysis/json.hpp"
#include "system_helpers.hpp"

namespace neuroloco {
namespace {

using analysis::Json;
using namespace neuroloco_test;

TEST(Locomotion, ImposedTrotIsFastHighSteppingAndStraightOverThreeLandingPhases) {
  for (int seed : {1, 2, 3}) {
    const std::string dir = fresh_dir("trot_imposed_" + std::to_string(seed));
    std::string log;
    ASSERT_EQ(run({kBin + "/orchestrator", "run", kSrc + "/scenarios/trot_imposed.yaml", "--mode", "inprocess", "--out",
                   dir, "--no-figures", "--set", "duration=24", "--set", "seed=" + std::to_string(seed), "--set",
                   "plant.noise.seed=" + std::to_string(seed)},
                  &log),
              0)
        << log;
    const Json s = Json::parse(slurp(dir + "/summary.json"));
    const Json& lo = s.at("locomotion");
    std::cout << "seed " << seed << ": " << lo.at("speed_mps").as_number() << " m/s, heading change "
              << lo.at("heading_change_rad").as_number() << " rad\n";
    EXPECT_FALSE(s.at("stability").at("fell").as_bool()) << "seed " << seed;
    EXPECT_GE(lo.at("speed_mps").as_number(), 0.35) << "seed " << seed;
    EXPECT_LE(std::abs(lo.at("heading_change_rad").as_number()), 0.15) << "seed " << seed;
    for (const char* leg : {"RF", "RH", "LF", "LH"}) {
      EXPECT_GE(lo.at("swing_clearance_m").at(leg).as_number(), 0.06) << leg << " seed " << seed;
      EXPECT_LE(lo.at("stance_pieces_per_stride").at(leg).as_number(), 1.1) << leg << " seed " << seed;
      const double duty = lo.at("duty_factor").at(leg).as_number();
      EXPECT_GE(duty, 0.45) << leg << " seed " << seed;
      EXPECT_LE(duty, 0.75) << leg << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace neuroloco
