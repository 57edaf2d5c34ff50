#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "leg_controller/cpg.hpp"
#include "leg_controller/pcpg.hpp"

namespace neuroloco {
namespace {

struct Trace {
  std::vector<double> out;
  std::vector<int> activity;
};

// A PCPG channel driven by a free CPG's o1 for `steps` steps.
Trace drive(double beta, int steps = 1500) {
  ControllerParams p = controller_param_table().defaults();
  p.beta = beta;
  Cpg cpg(p);
  PcpgChannel ch(beta, p.pcpg_initial_steps);
  Trace t;
  for (int i = 0; i < steps; ++i) {
    cpg.step(0, 0, 0);
    t.out.push_back(ch.step(cpg.o1()));
    t.activity.push_back(ch.activity());
  }
  return t;
}

// Eq. 2: within each phase the output is a straight line from -1 to +1 (rising, activity +1) or from +1 to
// -1 (falling), with slope 2/N fixed by the last phase of that kind.
TEST(Pcpg, RampsAreLinearFromMinusOneToOneAndBack) {
  const Trace t = drive(0.64);
  int rises = 0, falls = 0;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= t.out.size(); ++i) {
    if (i < t.out.size() && t.activity[i] == t.activity[start]) continue;
    // A complete phase [start, i) once past the transient.
    if (start > 200 && i < t.out.size()) {
      const int a = t.activity[start];
      const std::size_t len = i - start;
      EXPECT_EQ(t.out[start], a == 1 ? -1.0 : 1.0) << "phase starting at " << start;
      const double slope = t.out[start + 1] - t.out[start];
      EXPECT_GT(slope * a, 0);
      for (std::size_t k = start + 1; k < i; ++k) {
        const double d = t.out[k] - t.out[k - 1];
        // Linear until the end value is reached (a phase one step longer than the last holds it).
        if (std::abs(t.out[k]) < 1.0) {
          EXPECT_NEAR(d, slope, 1e-12) << "step " << k;
        }
      }
      // It spans the full range: the last step is within one slope of the far end.
      EXPECT_GE(t.out[i - 1] * a, 1.0 - std::abs(slope) - 1e-12) << "phase of length " << len;
      (a == 1 ? rises : falls)++;
    }
    start = i;
  }
  EXPECT_GT(rises, 10);
  EXPECT_GT(falls, 10);
}

// beta is the threshold of the rising (+1) phase: raising it shortens the rise and lengthens the fall, which
// is how the paper shapes the share of flexion and extension (and so the duty factor).
TEST(Pcpg, BetaMovesTheSharesOfRiseAndFall) {
  double last_share = 1.0;
  for (double beta : {0.0, 0.3, 0.64, 0.8}) {
    const Trace t = drive(beta, 3000);
    int up = 0;
    for (std::size_t i = 1000; i < t.activity.size(); ++i) up += t.activity[i] == 1;
    const double share = up / 2000.0;
    EXPECT_LT(share, last_share) << "beta " << beta;
    if (beta == 0.0) {
      EXPECT_NEAR(share, 0.5, 0.06);  // symmetric but for the CPG's bias B = 0.01
    }
    last_share = share;
  }
  EXPECT_LT(last_share, 0.3);  // beta 0.8: a quarter of the cycle rising
}

TEST(Pcpg, NoDivisionByZeroOnAOneStepPhase) {
  PcpgChannel ch(0.5, 1);
  for (double o : {0.9, 0.1, 0.9, 0.1, 0.9, 0.9, 0.1}) EXPECT_TRUE(std::isfinite(ch.step(o)));
  EXPECT_GE(ch.rise_steps(), 1);
  EXPECT_GE(ch.fall_steps(), 1);
}

}  // namespace
}  // namespace neuroloco
