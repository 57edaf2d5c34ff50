// Issue 5, Experiment 1, shortened to the scenario's 20 s: the distributed lockstep run of scenarios/flat.yaml
// with its default parameters, from the in-phase start, must organise the legs into a regular gait whose left and
// right legs alternate. A change that breaks self-organisation (the CPGs, the learner, the feedback, the reflex,
// the joint map, the plant) fails here.
//
// What it asserts is what the defaults reach today (docs/tuning.md): a stable gait (every relative phase's
// circular std <= 0.05 cycle over the last 5 s), LF-RF and LH-RH within 0.15 of 0.5, real steps (duty <= 0.85,
// median clearance >= 30 mm per foot), learned gains in a band, no fall. It does not assert the paper's walk
// (each hind leg following its fore leg by 0.15-0.5 cycle) nor convergence within 10 s: the defaults reach a pace
// 13.2 s after the drop, and issue 5 stays open on those two.
#include <gtest/gtest.h>

#include <string>

#include "analysis/json.hpp"
#include "system_helpers.hpp"

namespace neuroloco {
namespace {

using analysis::Json;
using namespace neuroloco_test;

TEST(SelfOrganisation, FlatExperimentOverDdsReachesARegularGaitWithLeftAndRightAlternating) {
  const std::string dir = fresh_dir("self_organisation");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dir, test_domain(40), {}), &log), 0) << log;
  const Json s = Json::parse(slurp(dir + "/summary.json"));
  const Json& g = s.at("gait");
  std::cout << "gait " << g.at("name").as_string() << ", converged " << g.at("converged").as_bool() << " "
            << g.at("convergence_time_s").as_number() << " s after the drop\n";

  EXPECT_TRUE(g.at("converged").as_bool());
  for (const char* leg : {"RH", "LF", "LH"}) {
    const Json& p = g.at("relative_phase").at(leg);
    std::cout << leg << " - RF: " << p.at("mean").as_number() << " +- " << p.at("std").as_number() << "\n";
    EXPECT_LE(p.at("std").as_number(), 0.05) << leg;
    EXPECT_GE(p.at("n").as_number(), 3) << leg;
  }
  const Json& d = g.at("phase_differences");
  EXPECT_NEAR(d.at("LF_RF").as_number(), 0.5, 0.15);
  EXPECT_NEAR(d.at("LH_RH").as_number(), 0.5, 0.15);
  for (const char* leg : {"RF", "RH", "LF", "LH"}) {
    EXPECT_LE(g.at("duty_factor").at(leg).as_number(), 0.85) << leg;
    EXPECT_GE(g.at("swing_clearance_m").at(leg).as_number(), 0.03) << leg;
    EXPECT_LE(g.at("stance_pieces_per_stride").at(leg).as_number(), 1.5) << leg;
    // The learner is on and settles in a band around the paper's 0.15 (not at M = 0.08, not runaway).
    const double gm = s.at("learning").at("gamma_mean").at(leg).as_number();
    EXPECT_GT(gm, 0.09) << leg;
    EXPECT_LT(gm, 0.3) << leg;
  }
  EXPECT_FALSE(s.at("stability").at("fell").as_bool());
  EXPECT_GT(s.at("motion").at("distance_m").as_number(), 0.5);  // it goes forward, not on the spot
}

}  // namespace
}  // namespace neuroloco
