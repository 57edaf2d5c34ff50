// The paper's first experiment, shortened to the scenario's 20 s: the distributed lockstep run of
// scenarios/flat.yaml with its default parameters, from the in-phase start. What it asserts is what the paper's
// controller does on the present body (docs/locomotion.md): the drop does not throw the robot over, every leg
// steps (duty <= 0.85, median clearance >= 30 mm per foot) and the learner's gains settle in a band. It does not
// assert a regular gait: on this body (rigid feet, stiffer servos, the high-stepping joint map) the paper's
// feedback has not organised the legs into one yet; the self-organisation experiments are redone on it next.
#include <gtest/gtest.h>

#include <string>

#include "analysis/json.hpp"
#include "system_helpers.hpp"

namespace neuroloco {
namespace {

using analysis::Json;
using namespace neuroloco_test;

TEST(SelfOrganisation, FlatExperimentOverDdsDropsWithoutFallingEveryLegStepsAndTheGainsSettle) {
  const std::string dir = fresh_dir("self_organisation");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dir, test_domain(40), {}), &log), 0) << log;
  const Json s = Json::parse(slurp(dir + "/summary.json"));
  const Json& g = s.at("gait");
  std::cout << "gait " << g.at("name").as_string() << ", converged " << g.at("converged").as_bool() << "\n";
  EXPECT_FALSE(s.at("stability").at("fell").as_bool());
  for (const char* leg : {"RF", "RH", "LF", "LH"}) {
    EXPECT_LE(g.at("duty_factor").at(leg).as_number(), 0.85) << leg;
    EXPECT_GE(g.at("swing_clearance_m").at(leg).as_number(), 0.03) << leg;
    // The learner is on and settles in a band around the paper's 0.15 (not at M = 0.08, not runaway).
    const double gm = s.at("learning").at("gamma_mean").at(leg).as_number();
    EXPECT_GT(gm, 0.09) << leg;
    EXPECT_LT(gm, 0.3) << leg;
  }
}

}  // namespace
}  // namespace neuroloco
