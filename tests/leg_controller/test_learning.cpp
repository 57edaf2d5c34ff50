#include <gtest/gtest.h>

#include <cmath>

#include "leg_controller/dual_rate_learner.hpp"
#include "leg_controller/forward_model.hpp"

namespace neuroloco {
namespace {

const ControllerParams kP = controller_param_table().defaults();

// Eq. 4 under a constant G: F_e -> alpha rho G / (1 - alpha (1 - rho)). A knee held or extending gives G = 1.
TEST(ForwardModel, ConvergesToFixedPointUnderConstantStance) {
  ForwardModel fm(kP);
  for (int n = 0; n < 100; ++n) fm.step(0.5 - 0.001 * n);  // extending: theta2(n) <= theta2(n-1)
  EXPECT_EQ(fm.stance_expected(), 1);
  const double fp = ForwardModel::fixed_point(kP.alpha, kP.rho, 1);
  EXPECT_NEAR(fp, 0.55 * 0.99 / (1 - 0.55 * 0.01), 1e-15);
  EXPECT_NEAR(fm.expected(), fp, 1e-9);
}

TEST(ForwardModel, DecaysToZeroUnderConstantSwing) {
  ForwardModel fm(kP);
  for (int n = 0; n < 10; ++n) fm.step(0.0);
  ASSERT_GT(fm.expected(), 0.5);
  for (int n = 0; n < 50; ++n) fm.step(0.01 * (n + 1));  // flexing: G = 0
  EXPECT_EQ(fm.stance_expected(), 0);
  EXPECT_NEAR(fm.expected(), ForwardModel::fixed_point(kP.alpha, kP.rho, 0), 1e-12);
}

// Eq. 5 under a constant error e: each learner converges to B e / (1 - A).
TEST(DualRateLearner, EachLearnerConvergesToItsFixedPoint) {
  for (double e : {0.3, -0.2}) {
    DualRateLearner l(kP);
    for (int n = 0; n < 20000; ++n) l.step(e);
    EXPECT_NEAR(l.fast(), DualRateLearner::fixed_point(kP.A_f, kP.B_f, e), 1e-12);
    EXPECT_NEAR(l.slow(), DualRateLearner::fixed_point(kP.A_s, kP.B_s, e), 1e-12);
  }
}

// The fast learner settles in tens of steps, the slow one in thousands (within 1% of its fixed point).
TEST(DualRateLearner, FastSettlesInTensSlowInThousandsOfSteps) {
  const double e = 0.3;
  const double ff = DualRateLearner::fixed_point(kP.A_f, kP.B_f, e);
  const double fs = DualRateLearner::fixed_point(kP.A_s, kP.B_s, e);
  DualRateLearner l(kP);
  int fast_settled = -1, slow_settled = -1;
  for (int n = 1; n <= 5000; ++n) {
    l.step(e);
    if (fast_settled < 0 && std::abs(l.fast() - ff) < 0.01 * std::abs(ff)) fast_settled = n;
    if (slow_settled < 0 && std::abs(l.slow() - fs) < 0.01 * std::abs(fs)) slow_settled = n;
  }
  EXPECT_GE(fast_settled, 5);
  EXPECT_LE(fast_settled, 50);
  EXPECT_GE(slow_settled, 500);
  EXPECT_LE(slow_settled, 5000);
}

// gamma1 = K (K_f + K_s) + M and gamma2 = gamma1 + 0.005, at every step.
TEST(DualRateLearner, GammaFollowsTheSumOfBothLearners) {
  DualRateLearner l(kP);
  EXPECT_DOUBLE_EQ(l.gamma1(), kP.M);
  for (int n = 0; n < 300; ++n) {
    l.step(0.2 * std::sin(0.1 * n) + 0.1);
    EXPECT_NEAR(l.gamma1(), std::max(0.0, kP.K * (l.fast() + l.slow()) + kP.M), 1e-15);
    EXPECT_NEAR(l.gamma2(), l.gamma1() + 0.005, 1e-15);
  }
  // The settled gain for a constant error: M + K e (B_s / (1 - A_s) + B_f / (1 - A_f)).
  DualRateLearner s(kP);
  for (int n = 0; n < 20000; ++n) s.step(0.05);
  EXPECT_NEAR(s.gamma1(), kP.M + kP.K * 0.05 * (kP.B_s / (1 - kP.A_s) + kP.B_f / (1 - kP.A_f)), 1e-9);
}

TEST(DualRateLearner, GammaIsClampedAtGammaMin) {
  DualRateLearner l(kP);
  for (int n = 0; n < 5000; ++n) l.step(-1.0);
  EXPECT_LT(kP.K * (l.fast() + l.slow()) + kP.M, 0.0);
  EXPECT_EQ(l.gamma1(), kP.gamma_min);
}

TEST(DualRateLearner, RefusesSlowLearnerThatIsNotSlower) {
  ControllerParams p = kP;
  p.A_s = 0.5;  // A_s <= A_f
  EXPECT_THROW(DualRateLearner{p}, ParamError);
  EXPECT_THROW(controller_param_table().check(p), ParamError);
  p = kP;
  p.B_s = 0.002;  // B_s >= B_f
  EXPECT_THROW(DualRateLearner{p}, ParamError);
  EXPECT_THROW(controller_param_table().check(p), ParamError);
  try {
    controller_param_table().load(YAML::Load("A_s: 0.5"), "bad.yaml");
    FAIL() << "A_s < A_f accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.A_s = 0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace neuroloco
