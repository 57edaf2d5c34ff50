// The paper's first experiment, shortened to the scenario's 20 s, from the in-phase start with the default
// parameters. What it asserts is what the paper's controller does on the present body (docs/experiments.md, "On
// the present body"), over six seeds of in-process lockstep runs (deterministic, and value for value the DDS run):
// the drop does not throw the robot over (no fall within 5 s of it), at least 5 of the 6 stand the 20 s (the
// rate measured), every leg of those steps (duty <= 0.85) with a median swing clearance over the seeds' legs of at
// least 30 mm, and the learner's gains settle in a band. It does not assert a regular gait: on this body the
// paper's feedback has not organised the legs into one (0 of 10 seeds). The main job itself, the same scenario
// over DDS, must then be the in-process run of its seed, unless a liveliness lapse on a loaded machine made it
// another run (said, not compared).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "analysis/json.hpp"
#include "system_helpers.hpp"

namespace neuroloco {
namespace {

using analysis::Json;
using namespace neuroloco_test;

TEST(SelfOrganisation, FlatExperimentOverSixSeedsDropsWithoutFallingEveryLegStepsAndTheGainsSettle) {
  constexpr double kDrop_s = 4.0;  // scenarios/flat.yaml's hold_until
  int stood = 0;
  std::vector<double> clearance;
  for (int seed = 1; seed <= 6; ++seed) {
    const std::string dir = fresh_dir("self_organisation_" + std::to_string(seed));
    std::string log;
    ASSERT_EQ(run(orchestrator_run("inprocess", dir, test_domain(),
                                   {"seed=" + std::to_string(seed), "plant.noise.seed=" + std::to_string(seed)}),
                  &log),
              0)
        << log;
    const Json s = Json::parse(slurp(dir + "/summary.json"));
    const Json& st = s.at("stability");
    const bool fell = st.at("fell").as_bool();
    std::cout << "seed " << seed << ": gait " << s.at("gait").at("name").as_string() << ", fell " << fell << "\n";
    if (fell) {
      EXPECT_GT(st.at("fall_time_s").as_number(), kDrop_s + 5.0) << "seed " << seed << ": thrown over by the drop";
      continue;
    }
    ++stood;
    const Json& g = s.at("gait");
    for (const char* leg : {"RF", "RH", "LF", "LH"}) {
      EXPECT_LE(g.at("duty_factor").at(leg).as_number(), 0.85) << "seed " << seed << " " << leg;
      clearance.push_back(g.at("swing_clearance_m").at(leg).as_number());
      // The learner is on and settles in a band around the paper's 0.15 (not at M = 0.08, not runaway).
      const double gm = s.at("learning").at("gamma_mean").at(leg).as_number();
      EXPECT_GT(gm, 0.09) << "seed " << seed << " " << leg;
      EXPECT_LT(gm, 0.3) << "seed " << seed << " " << leg;
    }
  }
  EXPECT_GE(stood, 5);
  ASSERT_FALSE(clearance.empty());
  std::nth_element(clearance.begin(), clearance.begin() + clearance.size() / 2, clearance.end());
  const double median = clearance[clearance.size() / 2];
  std::cout << "median swing clearance over the legs of the seeds that stood: " << 1000 * median << " mm\n";
  EXPECT_GE(median, 0.03);
}

// The paper's walk in a run's summary.json: a stable final window, left and right in anti-phase in both pairs, and
// each hind leg 0.15-0.5 cycle after its fore leg (gait.checks, docs/analysis.md).
bool walks_the_papers_walk(const Json& summary) {
  const Json& c = summary.at("gait").at("checks");
  return c.at("stable").as_bool() && c.at("lf_rf_alternate").as_bool() && c.at("lh_rh_alternate").as_bool() &&
         c.at("rh_follows_rf").as_bool() && c.at("lh_follows_lf").as_bool();
}

// Seeds 1-6 of `scenario` (in-process, with `sets` on top): `walked` counts those in the paper's walk; each run must
// complete and no seed may fall. (A void function, so that a failed run stops the test as ASSERT does.)
void seeds_in_the_papers_walk(const std::string& scenario, const std::string& tag, const std::vector<std::string>& sets,
                              int* walked) {
  *walked = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    const std::string dir = fresh_dir(tag + "_" + std::to_string(seed));
    std::vector<std::string> all = {"seed=" + std::to_string(seed), "plant.noise.seed=" + std::to_string(seed)};
    all.insert(all.end(), sets.begin(), sets.end());
    auto argv = orchestrator_run("inprocess", dir, test_domain(), all);
    argv.at(2) = kSrc + "/scenarios/" + scenario;
    std::string log;
    ASSERT_EQ(run(argv, &log), 0) << log;
    const Json s = Json::parse(slurp(dir + "/summary.json"));
    EXPECT_FALSE(s.at("stability").at("fell").as_bool()) << tag << ", seed " << seed;
    const bool walk = walks_the_papers_walk(s);
    const Json& p = s.at("gait").at("phase_differences");
    std::cout << tag << ", seed " << seed << ": " << (walk ? "the paper's walk" : "not the paper's walk")
              << ", RH after RF " << p.at("RH_after_RF").as_number() << ", LF-RF " << p.at("LF_RF").as_number() << "\n";
    *walked += walk;
  }
}

// Owaki's Tegotae rule in place of Eq. 1 (scenarios/flat_tegotae.yaml, docs/experiments.md): from the same in-phase
// start each leg's own load organises the legs into the paper's walk. Measured on seeds 1-10: 9 of 10 converged
// within the 20 s, each hind leg 0.41-0.45 cycle after its fore leg and left and right 0.46-0.52 apart, none fell;
// seeds 1-6 all converged. Asserted over six seeds with one to spare, so that a change which breaks the
// self-organisation fails here.
TEST(SelfOrganisation, OwakisRuleOrganisesThePapersWalkFromInPhaseOverSixSeeds) {
  int walked = 0;
  seeds_in_the_papers_walk("flat_tegotae.yaml", "tegotae", {}, &walked);
  if (HasFatalFailure()) return;
  EXPECT_GE(walked, 5);
}

// The steadier settings of Owaki's rule (scenarios/flat_tegotae_steady.yaml, docs/experiments.md "How firm the walk
// is"), searched to hold at both physics steps: measured on seeds 1-10, 10 of 10 converged at 1.39 ms and 9 of 10
// at 0.69 ms, each hind leg about 0.37 cycle after its fore leg; seeds 1-6 walk the paper's walk at both steps.
// Asserted at both steps over six seeds with one to spare: a change that makes the walk hang on the step fails here.
TEST(SelfOrganisation, TheSteadierSettingsOrganiseThePapersWalkAtBothPhysicsSteps) {
  for (const int substeps : {12, 24}) {
    int walked = 0;
    seeds_in_the_papers_walk("flat_tegotae_steady.yaml", "steady_" + std::to_string(substeps),
                             {"plant.substeps=" + std::to_string(substeps)}, &walked);
    if (HasFatalFailure()) return;
    EXPECT_GE(walked, 5) << "substeps " << substeps;
  }
}

TEST(SelfOrganisation, TheMainJobOverDdsIsTheInProcessRunOfItsSeed) {
  const std::string dds = fresh_dir("main_job_dds"), inp = fresh_dir("main_job_inproc");
  std::string log;
  ASSERT_EQ(run(orchestrator_run("dds", dds, test_domain(), {}), &log), 0) << log;
  ASSERT_EQ(run(orchestrator_run("inprocess", inp, test_domain(), {}), &log), 0) << log;
  expect_reference_unless_lapsed(dds, rows_without_loop_us(inp + "/telemetry.csv"));
}

}  // namespace
}  // namespace neuroloco
