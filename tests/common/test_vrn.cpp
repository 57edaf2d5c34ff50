#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "common/vrn.hpp"

using neuroloco::Vrn;

// The VRN approximately multiplies its inputs: the sign of x*y in all four quadrants.
TEST(Vrn, SignOfProductInAllQuadrants) {
  for (double x : {-0.5, -0.1, 0.1, 0.5})
    for (double y : {-0.3, -0.05, 0.05, 0.3}) {
      const double out = Vrn::map(x, y);
      EXPECT_GT(out * x * y, 0.0) << "x=" << x << " y=" << y << " out=" << out;
    }
  EXPECT_NEAR(Vrn::map(0.0, 0.3), 0.0, 1e-12);
  EXPECT_NEAR(Vrn::map(0.4, 0.0), 0.0, 1e-12);
}

TEST(Vrn, OddInX) {
  for (double x = -1.0; x <= 1.0; x += 0.1)
    for (double y : {0.02, 0.08, 0.2, 0.5}) EXPECT_NEAR(Vrn::map(-x, y), -Vrn::map(x, y), 1e-12);
}

// For x > 0 the output grows with y (the paper's v scales the joint amplitude).
TEST(Vrn, IncreasingInY) {
  for (double x : {0.1, 0.5, 1.0}) {
    double prev = Vrn::map(x, 0.0);
    for (double y = 0.01; y <= 0.6; y += 0.01) {
      const double cur = Vrn::map(x, y);
      EXPECT_GT(cur, prev) << "x=" << x << " y=" << y;
      prev = cur;
    }
  }
}

// Close to c*x*y for small inputs, with c from the network's weights (2.824).
TEST(Vrn, SmallSignalProduct) {
  const double c = Vrn::small_signal_gain();
  std::cout << "[ measured ] VRN small-signal gain c = " << c << "\n";
  EXPECT_NEAR(c, 2.824, 0.005);
  for (double x : {-0.05, -0.02, 0.02, 0.05})
    for (double y : {-0.02, -0.01, 0.01, 0.02})
      EXPECT_NEAR(Vrn::map(x, y), c * x * y, 0.05 * std::abs(c * x * y)) << "x=" << x << " y=" << y;
}

// The stepped network settles on the static map, three steps late.
TEST(Vrn, StepLagsThreeStepsThenSettles) {
  Vrn v;
  EXPECT_EQ(v.step(0.3, 0.08), 0.0);
  EXPECT_EQ(v.step(0.3, 0.08), 0.0);
  EXPECT_DOUBLE_EQ(v.step(0.3, 0.08), Vrn::map(0.3, 0.08));
  EXPECT_DOUBLE_EQ(v.step(0.3, 0.08), Vrn::map(0.3, 0.08));
}
