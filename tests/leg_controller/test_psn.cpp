#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "leg_controller/psn.hpp"

namespace neuroloco {
namespace {

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

struct Routed {
  double hip2_from_p0, hip2_from_p1, knee_from_p0, knee_from_p1;
};

// Drives the PSN with two independent signals and correlates each output with each input (the network
// delays its input by two steps: N6..N9, then N10 and N11).
Routed route(double d) {
  ControllerParams p = controller_param_table().defaults();
  PhaseSwitchingNetwork psn(p);
  std::vector<double> p0, p1, hip2, knee;
  for (int n = 0; n < 2000; ++n) {
    p0.push_back(std::sin(2 * M_PI * n / 53.0));
    p1.push_back(std::sin(2 * M_PI * n / 17.0));  // a different rhythm, so the two are uncorrelated
    psn.step(p0.back(), p1.back(), d);
    hip2.push_back(psn.hip2_signal());
    knee.push_back(psn.knee_signal());
  }
  const int lag = 2, skip = 100;
  auto sub = [&](const std::vector<double>& x, int off) {
    return std::vector<double>(x.begin() + skip + off, x.end() - lag + off);
  };
  return {correlation(sub(hip2, lag), sub(p0, 0)), correlation(sub(hip2, lag), sub(p1, 0)),
          correlation(sub(knee, lag), sub(p0, 0)), correlation(sub(knee, lag), sub(p1, 0))};
}

// d = 0: hip2 (N11) follows the PCPG of o1 and the knee (N10) that of o2; d = 1 swaps them.
TEST(Psn, SwitchSwapsWhichSignalDrivesHip2AndKnee) {
  const Routed r0 = route(0.0);
  EXPECT_GT(r0.hip2_from_p0, 0.95);
  EXPECT_LT(std::abs(r0.hip2_from_p1), 0.05);
  EXPECT_GT(r0.knee_from_p1, 0.95);
  EXPECT_LT(std::abs(r0.knee_from_p0), 0.05);

  const Routed r1 = route(1.0);
  EXPECT_GT(r1.hip2_from_p1, 0.95);
  EXPECT_LT(std::abs(r1.hip2_from_p0), 0.05);
  EXPECT_GT(r1.knee_from_p0, 0.95);
  EXPECT_LT(std::abs(r1.knee_from_p1), 0.05);
}

}  // namespace
}  // namespace neuroloco
