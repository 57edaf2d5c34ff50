#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "leg_controller/cpg.hpp"
#include "signal_tools.hpp"

namespace neuroloco {
namespace {

ControllerParams with_mi(double mi) {
  ControllerParams p = controller_param_table().defaults();
  p.MI = mi;
  return p;
}

std::vector<double> run_o1(Cpg& c, int steps, double gamma1 = 0, double gamma2 = 0, double F = 0) {
  std::vector<double> o1;
  for (int i = 0; i < steps; ++i) {
    c.step(gamma1, gamma2, F);
    o1.push_back(c.o1());
  }
  return o1;
}

struct PeriodCase {
  double mi;
  double period;  // steps, from the reference (lab's AMOS and Lilibot controllers)
};

class CpgPeriod : public ::testing::TestWithParam<PeriodCase> {};

// Eq. 1 with gamma = 0: the free SO(2) oscillator's period is set by MI alone.
TEST_P(CpgPeriod, FreeOscillatorPeriodMatchesMI) {
  Cpg c(with_mi(GetParam().mi));
  const auto o1 = run_o1(c, 3000);
  const double period = test::mean_period(o1, 10);
  std::cout << "[ measured ] MI " << GetParam().mi << ": period " << period << " steps (reference "
            << GetParam().period << ")\n";
  EXPECT_NEAR(period, GetParam().period, 0.015 * GetParam().period) << "MI " << GetParam().mi;
}

TEST_P(CpgPeriod, AmplitudeAboutPointEightEight) {
  Cpg c(with_mi(GetParam().mi));
  std::vector<double> o1, o2;
  for (int i = 0; i < 3000; ++i) {
    c.step(0, 0, 0);
    o1.push_back(c.o1());
    o2.push_back(c.o2());
  }
  for (const auto* x : {&o1, &o2}) {
    const double amp = test::max_abs(*x, 1500);
    EXPECT_GT(amp, 0.85);
    EXPECT_LT(amp, 0.92);
  }
}

INSTANTIATE_TEST_SUITE_P(Reference, CpgPeriod,
                         ::testing::Values(PeriodCase{0.05, 68.0}, PeriodCase{0.08, 51.3}, PeriodCase{0.10, 44.7}));

// The oscillator turns clockwise in the (o1, o2) plane: o1 rises while o2 > 0 (w12 > 0) and o2 falls while
// o1 > 0 (w21 < 0). Phase is the angle atan2(o2, o1); its speed is minus its one-step change.
double phase_speed(const Cpg& before, const Cpg& after) {
  double d = std::atan2(after.o2(), after.o1()) - std::atan2(before.o2(), before.o1());
  while (d > M_PI) d -= 2 * M_PI;
  while (d < -M_PI) d += 2 * M_PI;
  return -d;
}

// Eq. 1's feedback terms push a1 down by gamma1 F cos(a1) (cos(a1) > 0 on the cycle) and pull a2 towards 0
// by gamma2 F sin(a2). Projected on the direction of motion (sin phi, -cos phi), the first slows the
// oscillator where o2 > 0 and speeds it where o2 < 0; the second speeds it where o1 o2 > 0 and slows it
// where o1 o2 < 0. Checked at every step of a cycle, away from the axes where the projection vanishes.
TEST(Cpg, ConstantLoadChangesPhaseVelocityAsEq1Says) {
  const ControllerParams p = controller_param_table().defaults();
  Cpg c(p);
  run_o1(c, 500);
  int checked = 0;
  for (int i = 0; i < 120; ++i) {
    const double phi = std::atan2(c.o2(), c.o1());
    if (std::abs(std::sin(phi)) > 0.2 && std::abs(std::cos(phi)) > 0.2) {
      Cpg free = c, load1 = c, load2 = c;
      free.step(0, 0, 0);
      load1.step(0.03, 0, 1.0);
      load2.step(0, 0.03, 1.0);
      const double v0 = phase_speed(c, free);
      EXPECT_LT((phase_speed(c, load1) - v0) * c.o2(), 0) << "gamma1 term at phase " << phi;
      EXPECT_GT((phase_speed(c, load2) - v0) * c.o1() * c.o2(), 0) << "gamma2 term at phase " << phi;
      ++checked;
    }
    c.step(0, 0, 0);
  }
  EXPECT_GT(checked, 60);
}

// Summed over a cycle the slowing wins as the load grows: the period lengthens, and a large enough constant
// load stops the oscillator at a fixed point (this is what holds a loaded leg in stance).
TEST(Cpg, StrongConstantLoadLengthensThenStopsTheCycle) {
  const ControllerParams p = controller_param_table().defaults();
  Cpg free(p);
  const double p0 = test::mean_period(run_o1(free, 6000), 10);
  Cpg loaded(p);
  const double p08 = test::mean_period(run_o1(loaded, 6000, 0.08, 0.08, 1.0), 10);
  EXPECT_GT(p08, 1.3 * p0);
  Cpg stalled(p);
  const auto o1 = run_o1(stalled, 2000, 0.15, 0.155, 1.0);
  EXPECT_EQ(test::upward_crossings(std::vector<double>(o1.begin() + 1000, o1.end())).size(), 0u);
  const double o1_before = stalled.o1(), o2_before = stalled.o2();
  stalled.step(0.15, 0.155, 1.0);
  EXPECT_NEAR(stalled.o1(), o1_before, 1e-9);
  EXPECT_NEAR(stalled.o2(), o2_before, 1e-9);
  // Released from the load, it oscillates again.
  EXPECT_GT(test::upward_crossings(run_o1(stalled, 300)).size(), 3u);
}

}  // namespace
}  // namespace neuroloco
