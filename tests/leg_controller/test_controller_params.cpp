#include <gtest/gtest.h>

#include <fstream>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "scenario/controller_params.hpp"
#include "leg_controller/cpg.hpp"
#include "leg_controller/leg_config.hpp"
#include "signal_tools.hpp"

namespace neuroloco {
namespace {

// The defaults are the paper's values (Table 1, Eqs. 1-5).
TEST(ControllerParams, DefaultsAreThePapers) {
  const ControllerParams p = controller_param_table().defaults();
  EXPECT_EQ(p.MI, 0.075);
  EXPECT_EQ(p.w_self, 1.4);
  EXPECT_EQ(p.cpg_bias, 0.01);
  EXPECT_EQ(p.beta, 0.64);
  EXPECT_EQ(p.d, 1.0);
  EXPECT_EQ(p.v, 0.08);
  EXPECT_EQ(p.alpha, 0.55);
  EXPECT_EQ(p.rho, 0.99);
  EXPECT_EQ(p.A_s, 0.993);
  EXPECT_EQ(p.A_f, 0.57);
  EXPECT_EQ(p.B_s, 0.0002);
  EXPECT_EQ(p.B_f, 0.002);
  EXPECT_EQ(p.K, 10.0);
  EXPECT_EQ(p.M, 0.08);
  EXPECT_EQ(p.gamma2_offset, 0.005);
  EXPECT_TRUE(p.learning);
  EXPECT_NO_THROW(controller_param_table().check(p));
  EXPECT_NO_THROW(joint_map_param_table().check(joint_map_param_table().defaults()));
}

TEST(ControllerParams, LoadsFromAFileAndRefusesBadValuesByName) {
  const std::string path = ::testing::TempDir() + "/controller.yaml";
  {
    std::ofstream f(path);
    f << "controller:\n  MI: 0.05\n  beta: 0.5\n";
  }
  const ControllerParams p = controller_param_table().load_file(path);
  EXPECT_EQ(p.MI, 0.05);
  EXPECT_EQ(p.beta, 0.5);
  EXPECT_EQ(p.alpha, 0.55);

  {
    std::ofstream f(path);
    f << "controller:\n  Mi: 0.05\n";
  }
  try {
    controller_param_table().load_file(path);
    FAIL();
  } catch (const ParamError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'controller.MI'"), std::string::npos) << m;
  }
  {
    std::ofstream f(path);
    f << "controller:\n  MI: 0.5\n";
  }
  try {
    controller_param_table().load_file(path);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.MI = 0.5 is out of range [0.02, 0.2]"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(controller_param_table().load_file(path + ".missing"), ParamError);
}

}  // namespace
}  // namespace neuroloco

namespace neuroloco {
namespace {

// The paper's start puts every CPG in the same state; a random start puts each leg at its own phase on the
// free cycle, the same for the same seed.
TEST(LegConfig, CpgStartInPhaseOrRandomFromTheSeed) {
  const LegConfig in_phase = leg_config_from_yaml("seed: 3", "test");
  for (int i = 1; i < kLegCount; ++i) EXPECT_EQ(in_phase.initial_o1[i], in_phase.initial_o1[0]);
  const LegConfig a = leg_config_from_yaml("seed: 3\ncpg_start: random", "test");
  const LegConfig b = leg_config_from_yaml("seed: 3\ncpg_start: random", "test");
  const LegConfig c = leg_config_from_yaml("seed: 4\ncpg_start: random", "test");
  EXPECT_EQ(a.initial_o1, b.initial_o1);
  EXPECT_NE(a.initial_o1, c.initial_o1);
  std::set<double> distinct(a.initial_o1.begin(), a.initial_o1.end());
  EXPECT_EQ(distinct.size(), 4u);
  for (int i = 0; i < kLegCount; ++i)  // on the cycle: the outputs' radius is the CPG's amplitude
    EXPECT_GT(std::hypot(a.initial_o1[i], a.initial_o2[i]), 0.6);
  EXPECT_THROW(leg_config_from_yaml("cpg_start: sideways", "test"), ParamError);
}

// A patterned start puts each leg's CPG where the named gait has it: run free from its start, each leg's CPG
// crosses zero upwards its pattern's lag (cycles, within one step's rounding) after RF's; cpg_start_hind_shift
// adds to both hind legs' lags alone.
TEST(LegConfig, PatternedStartsLagEachLegBehindRfByItsGaitsLag) {
  for (const char* pattern : {"trot", "pace", "bound", "ds_walk", "ls_walk"})
    for (double hind_shift : {0.0, 0.1, -0.05}) {
      const LegConfig c = leg_config_from_yaml(std::string("cpg_start: ") + pattern +
                                                   "\ncpg_start_hind_shift: " + std::to_string(hind_shift),
                                               "test");
      std::array<double, kLegCount> lags = start_pattern_lags(pattern);
      lags[RH] += hind_shift, lags[LH] += hind_shift;
      std::array<double, kLegCount> first{};
      double period = 0;
      for (int i = 0; i < kLegCount; ++i) {
        Cpg cpg(c.controller, c.initial_o1[i], c.initial_o2[i]);
        std::vector<double> o1;
        for (int n = 0; n < 400; ++n) cpg.step(0, 0, 0), o1.push_back(cpg.o1());
        first[i] = test::upward_crossings(o1, 0.0).at(0);
        period = test::mean_period(o1, 0);
      }
      ASSERT_GT(period, 10.0);
      for (int i = 1; i < kLegCount; ++i) {
        const double lag = std::fmod((first[i] - first[0]) / period + 2.0, 1.0);
        const double asked = std::fmod(lags[i] + 2.0, 1.0);
        const double err = std::min(std::abs(lag - asked), 1.0 - std::abs(lag - asked));
        EXPECT_LT(err, 1.5 / period) << pattern << " leg " << i << " hind shift " << hind_shift << ": lag " << lag
                                     << ", asked " << asked;
      }
    }
  EXPECT_THROW(start_pattern_lags("gallop"), ParamError);
  EXPECT_THROW(leg_config_from_yaml("cpg_start: gallop", "test"), ParamError);
  EXPECT_THROW(leg_config_from_yaml("cpg_start: trot\ncpg_start_hind_shift: 0.7", "test"), ParamError);
}

// The imposed mode keeps the gait's lags and starts the whole pattern at a phase drawn from the seed: two seeds
// give different starts, one seed always the same; each leg's start is RF's rotated by its lag. It needs a
// named gait: in_phase and random are refused, naming what is allowed.
TEST(LegConfig, ImposedModeShiftsTheWholePatternByASeededPhase) {
  const std::string base = "controller: {mode: imposed}\ncpg_start: trot\n";
  const LegConfig a = leg_config_from_yaml(base + "seed: 1", "test");
  const LegConfig b = leg_config_from_yaml(base + "seed: 1", "test");
  const LegConfig c = leg_config_from_yaml(base + "seed: 2", "test");
  EXPECT_EQ(a.initial_o1, b.initial_o1);
  EXPECT_NE(a.initial_o1[0], c.initial_o1[0]);
  const double s1 = imposed_start_phase(1), s2 = imposed_start_phase(2);
  EXPECT_NE(s1, s2);
  for (double s : {s1, s2}) EXPECT_TRUE(s >= 0.0 && s < 1.0);
  for (const LegConfig* cfg : {&a, &c}) {
    const std::array<double, kLegCount> lags = start_pattern_lags("trot");
    for (int i = 0; i < kLegCount; ++i) {
      const auto [o1, o2] = patterned_cpg_start(cfg->controller, lags[i] + (cfg == &a ? s1 : s2));
      EXPECT_EQ(cfg->initial_o1[i], o1) << i;
      EXPECT_EQ(cfg->initial_o2[i], o2) << i;
    }
  }
  // The paper's mode keeps the pattern unshifted, whatever the seed.
  const LegConfig paper1 = leg_config_from_yaml("cpg_start: trot\nseed: 1", "test");
  const LegConfig paper2 = leg_config_from_yaml("cpg_start: trot\nseed: 2", "test");
  EXPECT_EQ(paper1.initial_o1, paper2.initial_o1);
  for (const char* start : {"in_phase", "random"}) {
    try {
      leg_config_from_yaml(std::string("controller: {mode: imposed}\ncpg_start: ") + start, "test");
      ADD_FAILURE() << start << " was accepted";
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find("ds_walk"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace neuroloco
