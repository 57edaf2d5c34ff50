#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "body_reflex/attitude_reflex.hpp"

namespace neuroloco {
namespace {

constexpr int RF = 0, RH = 1, LF = 2, LH = 3;
constexpr double kDt = 1.0 / 60.0;
const ReflexParams kP = reflex_param_table().defaults();

// Holds a constant attitude with every foot loaded until the network settles.
std::array<ReflexCommand, 4> settle(double roll, double pitch, std::array<double, 4> grf = {70, 70, 70, 70},
                                    const ReflexParams& p = kP) {
  AttitudeReflex r(p, kDt);
  std::array<ReflexCommand, 4> out{};
  for (int n = 0; n < 120; ++n) out = r.step({roll, pitch, grf});
  return out;
}

bool extends(const ReflexCommand& c) { return c.knee < 0 && c.hip2 < 0; }
bool flexes(const ReflexCommand& c) { return c.knee > 0 && c.hip2 > 0; }

// Positive roll lowers the right side (x forward, y left, z up): the right legs are downhill and extend,
// the left legs are uphill and flex.
TEST(AttitudeReflex, RollExtendsDownhillLegsAndFlexesUphillLegs) {
  for (double roll : {0.02, 0.1}) {
    auto c = settle(roll, 0);
    EXPECT_TRUE(extends(c[RF]) && extends(c[RH])) << roll;
    EXPECT_TRUE(flexes(c[LF]) && flexes(c[LH])) << roll;
    c = settle(-roll, 0);
    EXPECT_TRUE(flexes(c[RF]) && flexes(c[RH])) << -roll;
    EXPECT_TRUE(extends(c[LF]) && extends(c[LH])) << -roll;
  }
}

// Positive pitch lowers the front: the fore legs are downhill and extend, the hind legs flex.
TEST(AttitudeReflex, PitchExtendsDownhillLegsAndFlexesUphillLegs) {
  for (double pitch : {0.02, 0.1}) {
    auto c = settle(0, pitch);
    EXPECT_TRUE(extends(c[RF]) && extends(c[LF])) << pitch;
    EXPECT_TRUE(flexes(c[RH]) && flexes(c[LH])) << pitch;
    c = settle(0, -pitch);
    EXPECT_TRUE(extends(c[RH]) && extends(c[LH])) << -pitch;
    EXPECT_TRUE(flexes(c[RF]) && flexes(c[LF])) << -pitch;
  }
}

// The paper's sign pattern (section III.C): in roll, ipsilateral legs respond with the same sign and
// contralateral legs with opposite signs. In pitch the weight is the same for fore and hind legs; the paper's
// own rule (the downhill leg extends, the uphill leg flexes) fixes the sign by which end is downhill, so fore
// and hind legs respond with the same magnitude and opposite directions, and left and right alike.
TEST(AttitudeReflex, SignPatternOfTheWeights) {
  const auto r = settle(0.01, 0);
  EXPECT_GT(r[RF].knee * r[RH].knee, 0);
  EXPECT_GT(r[LF].knee * r[LH].knee, 0);
  EXPECT_LT(r[RF].knee * r[LF].knee, 0);
  EXPECT_LT(r[RH].knee * r[LH].knee, 0);
  EXPECT_DOUBLE_EQ(r[RF].knee, -r[LF].knee);

  const auto p = settle(0, 0.01);
  EXPECT_DOUBLE_EQ(std::abs(p[RF].knee), std::abs(p[RH].knee));
  EXPECT_DOUBLE_EQ(p[RF].knee, p[LF].knee);
  EXPECT_DOUBLE_EQ(p[RH].knee, p[LH].knee);
  EXPECT_DOUBLE_EQ(p[RF].hip2, p[LF].hip2);
}

// N2 and N3 are gated by the VRN: a leg in swing (no ground force) does not respond, and a lightly loaded
// leg responds less than a fully loaded one.
TEST(AttitudeReflex, LegInSwingDoesNotRespond) {
  const auto c = settle(0.1, 0.03, {0, 70, 70, 0});
  EXPECT_NEAR(c[RF].knee, 0.0, 1e-12);
  EXPECT_NEAR(c[RF].hip2, 0.0, 1e-12);
  EXPECT_NEAR(c[LH].knee, 0.0, 1e-12);
  EXPECT_LT(c[RH].knee, -0.1);  // the loaded downhill leg does respond
  EXPECT_GT(c[LF].knee, 0.1);
  const auto light = settle(0.05, 0, {10, 10, 10, 10});
  const auto heavy = settle(0.05, 0, {70, 70, 70, 70});
  EXPECT_LT(std::abs(light[RF].knee), std::abs(heavy[RF].knee));
}

// N1 differentiates the attitude (a recurrent leaky differencer): a tilt that is still growing draws a
// stronger response than the same tilt held, and the derivative part fades once the tilt stops.
TEST(AttitudeReflex, DerivativeTermLeadsAndFades) {
  ReflexParams p = kP;
  p.roll_gain = 2.0;  // keep N2 out of saturation so the derivative shows
  AttitudeReflex moving(p, kDt), held(p, kDt);
  std::array<ReflexCommand, 4> m{}, h{};
  const std::array<double, 4> grf{70, 70, 70, 70};
  for (int n = 0; n <= 30; ++n) {
    m = moving.step({0.002 * n, 0, grf});  // reaches 0.06 rad at n = 30
    h = held.step({0.06, 0, grf});
  }
  EXPECT_LT(m[RF].knee, h[RF].knee);  // more extension while the right side is still going down
  for (int n = 0; n < 120; ++n) m = moving.step({0.06, 0, grf});
  EXPECT_NEAR(m[RF].knee, h[RF].knee, 1e-6);
}

// With leaky output neurons the command rises more slowly to the same settled value.
TEST(AttitudeReflex, LeakyOutputsSettleSlowerOnTheSameValue) {
  ReflexParams leaky = kP;
  leaky.output_retention = 0.9;
  AttitudeReflex fast(kP, kDt), slow(leaky, kDt);
  const std::array<double, 4> grf{70, 70, 70, 70};
  std::array<ReflexCommand, 4> f{}, s{};
  for (int n = 0; n < 10; ++n) f = fast.step({0.05, 0, grf}), s = slow.step({0.05, 0, grf});
  EXPECT_LT(f[RF].knee, s[RF].knee);  // both extend (negative); the leaky one has not got there yet
  EXPECT_LT(s[RF].knee, 0.0);
  for (int n = 0; n < 300; ++n) f = fast.step({0.05, 0, grf}), s = slow.step({0.05, 0, grf});
  EXPECT_NEAR(s[RF].knee, f[RF].knee, 1e-9);
}

TEST(AttitudeReflex, LevelBodyGivesNoCommand) {
  for (const auto& c : settle(0, 0)) {
    EXPECT_NEAR(c.knee, 0.0, 1e-12);
    EXPECT_NEAR(c.hip2, 0.0, 1e-12);
  }
}

TEST(AttitudeReflex, DisabledGivesZero) {
  ReflexParams p = kP;
  p.enabled = false;
  for (const auto& c : settle(0.2, 0.2, {70, 70, 70, 70}, p)) {
    EXPECT_EQ(c.knee, 0.0);
    EXPECT_EQ(c.hip2, 0.0);
  }
}

TEST(AttitudeReflex, NonFiniteInputIsRejectedAndCounted) {
  AttitudeReflex r(kP, kDt);
  const auto c = r.step({std::numeric_limits<double>::quiet_NaN(), 0, {70, 70, 70, 70}});
  for (const auto& x : c) EXPECT_EQ(x.knee, 0.0);
  EXPECT_EQ(r.rejected(), 1u);
}

TEST(AttitudeReflex, RefusesBadSetup) {
  ReflexParams p = kP;
  p.rate_retention = 1.5;
  EXPECT_THROW(AttitudeReflex(p, kDt), ParamError);
  EXPECT_THROW(AttitudeReflex(kP, 0.0), ParamError);
}

}  // namespace
}  // namespace neuroloco
