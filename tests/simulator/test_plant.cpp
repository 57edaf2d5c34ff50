// The plant's physics: standing force balance, the held phase, the obstacle, limits, robustness, determinism.
// Assertions are physical properties, never timing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <unistd.h>
#include <random>

#include "simulator/contact.hpp"
#include "simulator/plant.hpp"
#include "simulator/robot_model.hpp"

using namespace neuroloco;
using namespace neuroloco::sim;

namespace {

const std::string kRobot = std::string(NEUROLOCO_ROBOTS_DIR) + "/laikago_like.urdf";

PlantParams defaults() { return plant_param_table().defaults(); }
TerrainParams flat() { return terrain_param_table().defaults(); }

std::array<LegSetPoint, kLegs> pose(const PlantParams& p) {
  std::array<LegSetPoint, kLegs> s{};
  for (auto& l : s) l = {{p.initial_hip1, p.initial_hip2, p.initial_knee}};
  return s;
}

double total_grf(const PlantSensors& s) {
  double g = 0;
  for (const auto& l : s.legs) g += l.grf;
  return g;
}

bool all_finite(const PlantSensors& s) {
  bool ok = std::isfinite(s.t);
  const BodySensors& b = s.body;
  for (double v : {b.x, b.y, b.z, b.roll, b.pitch, b.yaw, b.vx, b.vy, b.vz, b.wx, b.wy, b.wz}) ok = ok && std::isfinite(v);
  for (const auto& l : s.legs) {
    for (int j = 0; j < 3; ++j) ok = ok && std::isfinite(l.q[j]) && std::isfinite(l.qd[j]) && std::isfinite(l.tau[j]);
    ok = ok && std::isfinite(l.grf) && std::isfinite(l.foot_height) && std::isfinite(l.spring);
  }
  return ok;
}

}  // namespace

TEST(Plant, TotalMassIsTheUrdfSum) {
  Plant plant(kRobot, defaults(), flat(), 60, 0);
  EXPECT_NEAR(plant.total_mass(), load_urdf(kRobot).total_mass(), 1e-12);
  EXPECT_NEAR(plant.total_mass(), 28.2, 1e-9);
  EXPECT_NEAR(plant.physics_step(), 1.0 / (60.0 * defaults().substeps), 1e-15);
}

TEST(Plant, StandsStillUnderTheServos) {
  const PlantParams p = defaults();
  Plant plant(kRobot, p, flat(), 60, 0);
  const double mg = plant.total_mass() * p.gravity;
  double z_min = 1e9, z_max = -1e9, x0 = 0, y0 = 0;
  for (int k = 0; k < 7 * 60; ++k) {
    const PlantSensors s = plant.step(pose(p));
    if (s.t < 2.0) continue;  // settling after the start on the ground (a slow, lightly damped rocking)
    if (k == 120) {
      x0 = s.body.x;
      y0 = s.body.y;
    }
    const double sum = total_grf(s);
    ASSERT_NEAR(sum, mg, 0.02 * mg) << "t " << s.t;  // sum of vertical GRF = m g within 2%, every tick
    for (const auto& l : s.legs) {
      EXPECT_GT(l.grf, 0.18 * sum) << "t " << s.t;  // each foot roughly a quarter
      EXPECT_LT(l.grf, 0.32 * sum) << "t " << s.t;
      EXPECT_TRUE(l.contact);
      EXPECT_LT(l.foot_height, 0);  // pressed into the ground a little
      EXPECT_GT(l.foot_height, -0.006);
      EXPECT_EQ(l.spring, 0);  // the foot is rigid: no spring
    }
    z_min = std::min(z_min, s.body.z);
    z_max = std::max(z_max, s.body.z);
    EXPECT_FALSE(s.body.trunk_contact);
  }
  EXPECT_LT(z_max - z_min, 0.005);  // trunk height constant within 5 mm over 5 s
  const PlantSensors end = plant.sensors();
  EXPECT_NEAR(end.body.x, x0, 0.003);  // no creep
  EXPECT_NEAR(end.body.y, y0, 0.003);
  EXPECT_NEAR(end.body.roll, 0, 0.01);
  EXPECT_NEAR(end.body.pitch, 0, 0.02);
}

// A URDF may give each foot a prismatic <leg>_foot_spring instead of the rigid ankle: the plant then applies
// plant.foot.stiffness/damping and reports the compression, which carries the standing load along the calf
// (k q = the foot's vertical force times the cosine of the calf's angle from vertical, hip2 + knee).
TEST(Plant, ASprungFootVariantCarriesTheLoadOnItsSpring) {
  std::ifstream in(kRobot);
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* leg : {"RF", "RH", "LF", "LH"}) {
    const std::string fixed = std::string("<joint name=\"") + leg + "_ankle\" type=\"fixed\">";
    const auto at = urdf.find(fixed);
    ASSERT_NE(at, std::string::npos) << leg;
    urdf.replace(at, fixed.size(), std::string("<joint name=\"") + leg + "_foot_spring\" type=\"prismatic\">");
    const auto axis = urdf.find("<axis xyz=\"0 0 1\"/>", at);
    ASSERT_NE(axis, std::string::npos);
    urdf.insert(axis + 20, "\n    <limit lower=\"-0.005\" upper=\"0.03\" effort=\"1000\" velocity=\"10\"/>");
  }
  const std::string path = ::testing::TempDir() + "/sprung_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(path) << urdf;
  PlantParams p = defaults();
  p.contact_max_damping = 150;  // the sprung part (0.24 kg) is lighter than the rigid calf and foot
  Plant plant(path, p, flat(), 60, 0);
  PlantSensors s{};
  for (int k = 0; k < 4 * 60; ++k) s = plant.step(pose(p));
  for (const auto& l : s.legs) {
    EXPECT_GT(l.spring, 0.0);
    const double along_calf = l.grf * std::cos(p.initial_hip2 + p.initial_knee);
    EXPECT_NEAR(p.foot_stiffness * l.spring, along_calf, 0.1 * along_calf);  // the spring carries the foot's load
  }
  EXPECT_NEAR(total_grf(s), plant.total_mass() * p.gravity, 0.02 * plant.total_mass() * p.gravity);
  std::remove(path.c_str());
}

TEST(Plant, DoesNotCreepUnderASidewaysPush) {
  const PlantParams p = defaults();
  Plant plant(kRobot, p, flat(), 60, 0);
  for (int k = 0; k < 60; ++k) plant.step(pose(p));
  plant.set_trunk_force(0, 20, 0);  // 20 N sideways, constant
  double y_a = 0, y_b = 0;
  for (int k = 0; k < 7 * 60; ++k) {
    const PlantSensors s = plant.step(pose(p));
    if (k >= 60 && k < 240) y_a += s.body.y / 180;   // mean over 2..4 s after the push
    if (k >= 240) y_b += s.body.y / 180;             // mean over 5..8 s
  }
  // The trunk leans over elastically (mm) but the feet stick: the mean position does not drift.
  EXPECT_LT(std::abs(y_b - y_a), 0.002);
  EXPECT_LT(std::abs(y_b), 0.03);
}

TEST(Plant, HeldPhaseThenLandsAndSettles) {
  const PlantParams p = defaults();
  const double drop = 0.5;
  Plant plant(kRobot, p, flat(), 60, drop);
  const PlantSensors s0 = plant.sensors();
  EXPECT_TRUE(s0.held);
  EXPECT_DOUBLE_EQ(s0.body.z, p.hold_height);
  std::array<LegSetPoint, kLegs> wiggle = pose(p);
  for (int k = 0; k < 30; ++k) {  // legs move freely while the trunk stays put
    for (auto& l : wiggle) l.q[1] = p.initial_hip2 + 0.3 * std::sin(k * 0.3);
    const PlantSensors s = plant.step(wiggle);
    if (s.t < drop - 1e-9) {
      EXPECT_TRUE(s.held);
      EXPECT_EQ(s.body.x, s0.body.x);
      EXPECT_EQ(s.body.y, s0.body.y);
      EXPECT_EQ(s.body.z, s0.body.z);
      EXPECT_EQ(s.body.pitch, s0.body.pitch);
      EXPECT_EQ(s.body.vz, 0);
      EXPECT_EQ(total_grf(s), 0);  // feet in the air
    }
  }
  // Released at t = 0.5 s: falls, lands, settles to standing.
  const double mg = plant.total_mass() * p.gravity;
  bool fell = false, touched = false;
  PlantSensors s{};
  for (int k = 0; k < 4 * 60; ++k) {
    s = plant.step(pose(p));
    EXPECT_FALSE(s.held);
    fell = fell || s.body.vz < -0.3;
    touched = touched || total_grf(s) > 0.5 * mg;
  }
  EXPECT_TRUE(fell);
  EXPECT_TRUE(touched);
  EXPECT_NEAR(total_grf(s), mg, 0.02 * mg);
  EXPECT_NEAR(s.body.vz, 0, 0.01);
  EXPECT_GT(s.body.z, 0.38);
  EXPECT_LT(s.body.z, p.hold_height);
  EXPECT_FALSE(s.body.trunk_contact);
}

// The foot's world position (LegSensors::foot, telemetry L_foot_x/y/z) is the centre of its contact sphere: the
// URDF's chain written out by hand (hip1 about -x on the right legs and +x on the left, hip2 and knee about -y,
// thigh 200 mm, calf 275 mm to the sphere), placed by the trunk's recorded pose (ZYX), while the legs swing in
// the air and after the robot has landed and rocks; on flat ground its height is the clearance plus the radius.
TEST(Plant, ReportsEachFootsSphereCentreInTheWorld) {
  const PlantParams p = defaults();
  Plant plant(kRobot, p, flat(), 60, 0.5);
  auto expected = [](const PlantSensors& s, int leg) {
    const LegSensors& l = s.legs[static_cast<std::size_t>(leg)];
    const double fore = (leg == 0 || leg == 2) ? 1 : -1, left = leg >= 2 ? 1 : -1;
    const double q1 = left * l.q[0], q2 = l.q[1], q23 = l.q[1] + l.q[2];
    // In the hip1 joint's frame: the sagittal chain, then the abduction about x.
    const double sx = 0.2 * std::sin(q2) + 0.275 * std::sin(q23), sz = -(0.2 * std::cos(q2) + 0.275 * std::cos(q23));
    const double sy = left * 0.037;
    const double h[3] = {fore * 0.219 + sx, left * 0.0875 + sy * std::cos(q1) - sz * std::sin(q1),
                         sy * std::sin(q1) + sz * std::cos(q1)};
    // Trunk to world: R = Rz(yaw) Ry(pitch) Rx(roll).
    const double cr = std::cos(s.body.roll), sr = std::sin(s.body.roll), cp = std::cos(s.body.pitch),
                 sp = std::sin(s.body.pitch), cy = std::cos(s.body.yaw), sy2 = std::sin(s.body.yaw);
    const double R[3][3] = {{cy * cp, cy * sp * sr - sy2 * cr, cy * sp * cr + sy2 * sr},
                            {sy2 * cp, sy2 * sp * sr + cy * cr, sy2 * sp * cr - cy * sr},
                            {-sp, cp * sr, cp * cr}};
    std::array<double, 3> w{s.body.x, s.body.y, s.body.z};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) w[static_cast<std::size_t>(i)] += R[i][k] * h[k];
    return w;
  };
  std::array<LegSetPoint, kLegs> set = pose(p);
  int checked = 0;
  for (int k = 0; k < 3 * 60; ++k) {
    for (std::size_t leg = 0; leg < set.size(); ++leg) {
      set[leg].q[0] = p.initial_hip1 + 0.15 * std::sin(0.2 * k + static_cast<double>(leg));
      set[leg].q[1] = p.initial_hip2 + 0.3 * std::sin(0.3 * k + static_cast<double>(leg));
    }
    const PlantSensors s = plant.step(set);
    for (int leg = 0; leg < kLegs; ++leg) {
      const LegSensors& l = s.legs[static_cast<std::size_t>(leg)];
      const std::array<double, 3> w = expected(s, leg);
      for (int i = 0; i < 3; ++i) ASSERT_NEAR(l.foot[i], w[static_cast<std::size_t>(i)], 1e-9) << "t " << s.t;
      EXPECT_NEAR(l.foot_height, l.foot[2] - 0.026, 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * 60 * kLegs);
  EXPECT_FALSE(plant.sensors().held);  // the last ticks were on the ground
}

TEST(Plant, FeetOnTheBoxCarryLoadAndDoNotSinkThrough) {
  // Dropped from the held phase onto a 92 mm box under all four feet: the feet land on the top face, carry the
  // weight, and stay on it (they do not sink through).
  PlantParams p = defaults();
  p.hold_height = 0.6;
  TerrainParams t = flat();
  t.obstacle = true;
  t.obstacle_distance = -0.5;
  t.obstacle_depth = 1.0;
  t.obstacle_width = 1.0;
  Plant plant(kRobot, p, t, 60, 0.3);
  PlantSensors s{};
  for (int k = 0; k < 4 * 60; ++k) {
    s = plant.step(pose(p));
    // The landing impact (a 90 mm fall) presses the feet about 1 cm in for a moment; never through.
    for (const auto& l : s.legs) EXPECT_GT(l.foot_height, -0.015) << "t " << s.t;
  }
  const double mg = plant.total_mass() * p.gravity;
  EXPECT_NEAR(total_grf(s), mg, 0.02 * mg);
  for (const auto& l : s.legs) {
    EXPECT_TRUE(l.contact);
    EXPECT_GT(l.grf, 0.18 * mg);
    EXPECT_LT(l.foot_height, 0);
    EXPECT_GT(l.foot_height, -0.006);
  }
  // Standing about 0.42 m above the box top.
  EXPECT_GT(s.body.z, t.obstacle_height + 0.40);
  EXPECT_LT(s.body.z, t.obstacle_height + 0.44);
  EXPECT_FALSE(s.body.trunk_contact);
}

TEST(Plant, StepsOntoTheBoxEdgeWithoutFallingIn) {
  // Front feet put down just past the box's near edge carry load on its top face.
  const PlantParams p = defaults();
  TerrainParams t = flat();
  t.obstacle = true;
  t.obstacle_distance = 0.2;  // front feet at x ~ 0.24: 40 mm onto the top
  t.obstacle_depth = 0.4;
  t.obstacle_width = 1.0;
  t.obstacle_height = 0.02;  // a low step so the rigid stance pose stays balanced
  Plant plant(kRobot, p, t, 60, 0);
  PlantSensors s{};
  for (int k = 0; k < 2 * 60; ++k) s = plant.step(pose(p));
  for (int l : {0, 2}) {
    EXPECT_TRUE(s.legs[static_cast<std::size_t>(l)].contact);
    EXPECT_GT(s.legs[static_cast<std::size_t>(l)].grf, 40);
    EXPECT_GT(s.legs[static_cast<std::size_t>(l)].foot_height, -0.008);
  }
}

TEST(Plant, TrunkHitsTheBoxAndTheGroundInsteadOfPassingThrough) {
  const PlantParams p = defaults();
  TerrainParams t = flat();
  t.obstacle = true;
  t.obstacle_distance = -0.35;  // a box under the whole trunk (and the feet)
  t.obstacle_depth = 0.7;
  Plant plant(kRobot, p, t, 60, 0);
  for (int l = 0; l < kLegs; ++l) plant.set_leg_enabled(l, false);  // limp: the robot collapses
  PlantSensors s{};
  bool hit = false;
  for (int k = 0; k < 3 * 60; ++k) {
    s = plant.step(pose(p));
    hit = hit || s.body.trunk_contact;
    EXPECT_GT(s.body.z, 0.0);
  }
  EXPECT_TRUE(hit);
  EXPECT_TRUE(s.body.trunk_contact);
  // Resting on the 92 mm box: trunk spheres (30 mm, 50 mm below the origin) on its top.
  EXPECT_GT(s.body.z, t.obstacle_height + 0.05);
  for (const auto& l : s.legs)
    for (double tau : l.tau) EXPECT_EQ(tau, 0);
}

TEST(Plant, TrunkHitsTheBoxFace) {
  // A tall box whose near face cuts 10 mm into the trunk's front corner spheres (x = 0.25 + 0.03): while held,
  // the trunk reports contact; released, the box pushes it back (-x) instead of letting it pass.
  const PlantParams p = defaults();
  TerrainParams t = flat();
  t.obstacle = true;
  t.obstacle_distance = 0.27;
  t.obstacle_height = 0.8;
  t.obstacle_depth = 0.5;
  Plant plant(kRobot, p, t, 60, 0.2);
  const PlantSensors held = plant.step(pose(p));
  EXPECT_TRUE(held.held);
  EXPECT_TRUE(held.body.trunk_contact);
  PlantSensors s{};
  for (int k = 0; k < 60; ++k) s = plant.step(pose(p));
  EXPECT_FALSE(s.held);
  EXPECT_LT(s.body.x, -0.005);
  EXPECT_TRUE(all_finite(s));
}

TEST(Plant, JointAndTorqueLimitsHoldUnderExtremeSetPoints) {
  const RobotDesc robot = load_urdf(kRobot);
  const PlantParams p = defaults();
  double worst = 0;
  for (double hold : {10.0, 0.0}) {  // flailing in the air, then on the ground
    Plant plant(kRobot, p, flat(), 60, hold);
    for (int k = 0; k < 6 * 60; ++k) {
      const double sign = (k / 30) % 2 ? 1.0 : -1.0;  // slam from one extreme to the other every 0.5 s
      std::array<LegSetPoint, kLegs> sp{};
      for (auto& l : sp) l = {{10 * sign, -10 * sign, 10 * sign}};
      const PlantSensors s = plant.step(sp);
      ASSERT_TRUE(all_finite(s));
      for (int leg = 0; leg < kLegs; ++leg) {
        const char* suffix[3] = {"_hip1", "_hip2", "_knee"};
        for (int j = 0; j < 3; ++j) {
          const JointDesc& jd = robot.joint(std::string(kLegNames[static_cast<std::size_t>(leg)]) + suffix[j]);
          const LegSensors& l = s.legs[static_cast<std::size_t>(leg)];
          // Set points are clamped into the range; momentum carries a slammed leg a little into the end stop.
          worst = std::max({worst, jd.lower - l.q[j], l.q[j] - jd.upper});
          EXPECT_GE(l.q[j], jd.lower - 0.08) << jd.name << " t " << s.t;
          EXPECT_LE(l.q[j], jd.upper + 0.08) << jd.name << " t " << s.t;
          EXPECT_LE(std::abs(l.tau[j]), jd.effort) << jd.name;
          // At the velocity limit the motor gives no torque that would speed the joint up further.
          if (std::abs(l.qd[j]) >= jd.velocity) {
            EXPECT_LE(l.tau[j] * l.qd[j], 0) << jd.name;
          }
        }
      }
    }
  }
  RecordProperty("worst_overshoot_rad", std::to_string(worst));
  std::printf("worst overshoot beyond a joint range: %.4f rad\n", worst);
}

TEST(Plant, SixtySecondsOfRandomSetPointsStayFinite) {
  const RobotDesc robot = load_urdf(kRobot);
  const PlantParams p = defaults();
  Plant plant(kRobot, p, flat(), 60, 1.0);
  std::mt19937_64 rng(7);
  std::array<LegSetPoint, kLegs> sp = pose(p);
  const char* suffix[3] = {"_hip1", "_hip2", "_knee"};
  for (int k = 0; k < 60 * 60; ++k) {
    if (k % 6 == 0)  // a new random set point within the joint ranges every 0.1 s
      for (int leg = 0; leg < kLegs; ++leg)
        for (int j = 0; j < 3; ++j) {
          const JointDesc& jd = robot.joint(std::string(kLegNames[static_cast<std::size_t>(leg)]) + suffix[j]);
          sp[static_cast<std::size_t>(leg)].q[j] = std::uniform_real_distribution<double>(jd.lower, jd.upper)(rng);
        }
    const PlantSensors s = plant.step(sp);
    ASSERT_TRUE(all_finite(s)) << "t " << s.t;
    ASSERT_GT(s.body.z, -0.01) << "t " << s.t;  // never through the floor
  }
}

TEST(Plant, IsDeterministic) {
  const PlantParams p = [] {
    PlantParams q = defaults();
    q.grf_noise = 2.0;
    q.attitude_noise = 0.01;
    return q;
  }();
  Plant a(kRobot, p, flat(), 60, 0.3), b(kRobot, p, flat(), 60, 0.3);
  for (int k = 0; k < 120; ++k) {
    std::array<LegSetPoint, kLegs> sp = pose(p);
    for (auto& l : sp) l.q[1] += 0.2 * std::sin(0.1 * k);
    const PlantSensors sa = a.step(sp), sb = b.step(sp);
    ASSERT_EQ(sa.t, sb.t);
    ASSERT_EQ(sa.body.x, sb.body.x);
    ASSERT_EQ(sa.body.z, sb.body.z);
    ASSERT_EQ(sa.body.pitch, sb.body.pitch);
    for (std::size_t l = 0; l < kLegs; ++l) {
      ASSERT_EQ(sa.legs[l].grf, sb.legs[l].grf);
      ASSERT_EQ(sa.legs[l].q[2], sb.legs[l].q[2]);
      ASSERT_EQ(sa.legs[l].tau[1], sb.legs[l].tau[1]);
    }
  }
}

// A non-finite set point is not applied: the plant holds the leg's last good one, exactly as if that one had been
// sent again; one beyond a joint's range is the range's end. Each is counted.
TEST(Plant, BadSetPointsHoldTheLastGoodOneOrAreClampedAndAreCounted) {
  const PlantParams p = defaults();
  Plant a(kRobot, p, flat(), 60, 0), b(kRobot, p, flat(), 60, 0), c(kRobot, p, flat(), 60, 0);
  std::array<LegSetPoint, kLegs> good = pose(p);
  good[0].q[1] += 0.1;
  for (int k = 0; k < 30; ++k) {
    a.step(good);
    b.step(good);
    c.step(good);
  }
  std::array<LegSetPoint, kLegs> nan = good, beyond = good, at_limit = good;
  nan[0].q[1] = std::nan("");
  nan[3].q[2] = std::numeric_limits<double>::infinity();
  beyond[2].q[2] = 50.0;
  at_limit[2].q[2] = 1e9;  // clamped to the same end of the range
  for (int k = 0; k < 30; ++k) {
    const PlantSensors sa = a.step(good), sb = b.step(nan);
    const PlantSensors sc = c.step(k % 2 ? beyond : at_limit);
    for (std::size_t l = 0; l < kLegs; ++l)
      for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(sa.legs[l].q[j], sb.legs[l].q[j]) << "tick " << k;
    ASSERT_TRUE(all_finite(sc));
  }
  EXPECT_EQ(b.rejected_set_points(), 60);  // two legs, 30 ticks
  EXPECT_EQ(b.clamped_set_points(), 0);
  EXPECT_EQ(c.clamped_set_points(), 30);
  EXPECT_EQ(c.rejected_set_points(), 0);
  EXPECT_EQ(a.rejected_set_points() + a.clamped_set_points(), 0);
}

TEST(Plant, LimpLegsHaveNoTorqueAndNonFiniteSetPointsAreRejected) {
  const PlantParams p = defaults();
  Plant plant(kRobot, p, flat(), 60, 0);
  plant.set_leg_enabled(1, false);
  EXPECT_FALSE(plant.leg_enabled(1));
  std::array<LegSetPoint, kLegs> sp = pose(p);
  sp[2].q[1] = std::nan("");
  const PlantSensors s = plant.step(sp);
  EXPECT_EQ(plant.rejected_set_points(), 1);
  for (double tau : s.legs[1].tau) EXPECT_EQ(tau, 0);
  EXPECT_FALSE(s.legs[1].enabled);
  EXPECT_TRUE(all_finite(s));
  EXPECT_THROW(plant.set_leg_enabled(4, true), std::out_of_range);
}

// Each leg's energy is the servos' work as the integrator does it: with one physics step per tick, a tick adds
// exactly sum_j |tau_j omega_j| h (the torques of the step's start, the velocities of its end; checked on the ticks
// whose set point is the one the sensors' torques were computed with). It never decreases, and a limp leg adds
// nothing.
TEST(Plant, ServoEnergyIsTheSumOfTheServosAbsoluteWork) {
  PlantParams p = defaults();
  p.substeps = 1;
  const double rate = 60.0 * defaults().substeps;  // the default physics step, one per tick
  Plant plant(kRobot, p, flat(), rate, 0);
  plant.set_leg_enabled(3, false);
  const double h = plant.physics_step();
  PlantSensors s = plant.sensors();
  double moved = 0;
  for (int n = 0; n < 1500; ++n) {
    std::array<LegSetPoint, kLegs> sp = pose(p);
    const double swing = (n / 180) % 2 ? 0.25 : -0.25;  // the legs step to and fro every 0.25 s
    for (auto& l : sp) l.q[1] += swing, l.q[2] += std::abs(swing);
    const bool same_set_point = n > 0 && n % 180 != 0;
    const PlantSensors next = plant.step(sp);
    for (int leg = 0; leg < kLegs; ++leg) {
      const LegSensors &a = s.legs[static_cast<std::size_t>(leg)], &b = next.legs[static_cast<std::size_t>(leg)];
      double expected = 0;
      for (int j = 0; j < 3; ++j) expected += std::abs(a.tau[j] * b.qd[j]) * h;
      if (same_set_point) {
        ASSERT_NEAR(b.energy - a.energy, expected, 1e-9 * (1 + std::abs(b.energy))) << "leg " << leg << " tick " << n;
      }
      ASSERT_GE(b.energy, a.energy);
    }
    s = next;
  }
  for (int leg = 0; leg < 3; ++leg) moved = std::max(moved, s.legs[static_cast<std::size_t>(leg)].energy);
  EXPECT_GT(moved, 1.0) << "J: the stepping legs did work";
  EXPECT_EQ(s.legs[3].energy, 0.0) << "the limp leg";
}

// Each servo's time at its torque limit counts the physics steps whose torque was clipped: with one physics step per
// tick, a tick adds h exactly when the torque the sensors report (the one the next step applies, while the set point
// is unchanged) is at the effort limit, and 0 otherwise. Standing never reaches the limit; slamming does.
TEST(Plant, TorqueLimitedTimeCountsThePhysicsStepsAtTheLimit) {
  const RobotDesc robot = load_urdf(kRobot);
  PlantParams p = defaults();
  p.substeps = 1;
  Plant plant(kRobot, p, flat(), 60.0 * defaults().substeps, 0);
  const double h = plant.physics_step();
  const char* suffix[3] = {"_hip1", "_hip2", "_knee"};
  PlantSensors s = plant.sensors();
  double standing_limited = 0, slammed_limited = 0;
  for (int n = 0; n < 1800; ++n) {
    const bool slam = n >= 720;  // stand for 1 s, then slam from one extreme to the other every 0.25 s
    std::array<LegSetPoint, kLegs> sp = pose(p);
    const double sign = ((n - 720) / 180) % 2 ? 1.0 : -1.0;
    if (slam)
      for (auto& l : sp) l = {{2 * sign, -2 * sign, 2 * sign}};
    const bool same_set_point = n > 0 && n != 720 && (!slam || (n - 720) % 180 != 0);
    const PlantSensors next = plant.step(sp);
    for (int leg = 0; leg < kLegs; ++leg) {
      const LegSensors &a = s.legs[static_cast<std::size_t>(leg)], &b = next.legs[static_cast<std::size_t>(leg)];
      for (int j = 0; j < 3; ++j) {
        const double effort = robot.joint(std::string(kLegNames[static_cast<std::size_t>(leg)]) + suffix[j]).effort;
        const double added = b.limited[j] - a.limited[j];
        if (same_set_point) {
          ASSERT_NEAR(added, std::abs(a.tau[j]) >= effort ? h : 0.0, 1e-12) << "leg " << leg << " joint " << j << " tick " << n;
        }
        ASSERT_GE(added, 0.0);
        ASSERT_LE(added, h + 1e-12);
      }
    }
    s = next;
    if (n == 719)
      for (const LegSensors& l : s.legs) standing_limited += l.limited[0] + l.limited[1] + l.limited[2];
  }
  for (const LegSensors& l : s.legs) slammed_limited = std::max({slammed_limited, l.limited[1], l.limited[2]});
  EXPECT_EQ(standing_limited, 0.0) << "s: a standing servo is never at its limit";
  EXPECT_GT(slammed_limited, 0.05) << "s: slamming a leg from one extreme to the other saturates its servos";
}

TEST(Plant, HalvingTheStepKeepsTheStandingFigures) {
  // The default step is adequate: at half the step, standing height and the fore/hind GRF split agree within
  // 5% (the scripted-trot distance is reported by plant_bench --mode accuracy).
  PlantParams p = defaults();
  auto stand = [&](int substeps) {
    PlantParams q = p;
    q.substeps = substeps;
    Plant plant(kRobot, q, flat(), 60, 0);
    PlantSensors s{};
    for (int k = 0; k < 3 * 60; ++k) s = plant.step(pose(q));
    return s;
  };
  const PlantSensors a = stand(p.substeps), b = stand(2 * p.substeps);
  EXPECT_NEAR(b.body.z, a.body.z, 0.05 * a.body.z);
  const double front_a = (a.legs[0].grf + a.legs[2].grf) / total_grf(a);
  const double front_b = (b.legs[0].grf + b.legs[2].grf) / total_grf(b);
  EXPECT_NEAR(front_b, front_a, 0.05 * front_a);
}

// plant.servo.implicit_damping takes the servos' kd with the new velocities ((M + h D) du = h M udot): a kd far
// beyond the explicit step's limit is stable, the held trunk stays put, and at a fine step both schemes follow the
// same motion (they converge to one solution; they differ only by the coarse step's error).
TEST(Plant, ImplicitServoDampingIsStableBeyondTheExplicitLimitAndConvergesWithTheExplicitStep) {
  PlantParams p = defaults();
  p.implicit_damping = true;
  p.hip2_kd = p.knee_kd = 50;  // kd h = 0.069 at 1.39 ms: the explicit step refuses it (RefusesBadSetup)
  Plant stiff(kRobot, p, flat(), 60, 0.5);
  const double mg = stiff.total_mass() * p.gravity;
  const PlantSensors held = stiff.sensors();
  std::array<LegSetPoint, kLegs> wiggle = pose(p);
  PlantSensors s{};
  for (int k = 0; k < 4 * 60; ++k) {
    for (auto& l : wiggle) l.q[1] = p.initial_hip2 + (k < 30 ? 0.3 * std::sin(k * 0.3) : 0.0);
    s = stiff.step(wiggle);
    ASSERT_TRUE(all_finite(s)) << "t " << s.t;
    if (s.held) {
      EXPECT_EQ(s.body.x, held.body.x);  // the locked trunk is not moved by the implicit solve
      EXPECT_EQ(s.body.z, held.body.z);
    }
  }
  EXPECT_NEAR(total_grf(s), mg, 0.02 * mg);  // landed and stands
  EXPECT_NEAR(s.body.vz, 0, 0.01);

  // Legs swung in the air (trunk held) with a kd the explicit step takes only at 48 substeps and finer: the two
  // schemes' knee angles differ by the step's error, which halves with the step (first order), so they converge
  // to the same motion. (A wrong implicit term, twice the damping say, leaves a gap that does not shrink.)
  auto swing = [&](bool implicit, int substeps) {
    PlantParams q = defaults();
    q.implicit_damping = implicit;
    q.substeps = substeps;
    q.hip2_kd = q.knee_kd = 20;
    Plant plant(kRobot, q, flat(), 60, 100);
    std::vector<double> knee;
    std::array<LegSetPoint, kLegs> sp = pose(q);
    for (int k = 0; k < 60; ++k) {
      for (auto& l : sp) {
        l.q[1] = q.initial_hip2 + 0.4 * std::sin(k * 0.25);
        l.q[2] = q.initial_knee + 0.4 * std::cos(k * 0.25);
      }
      knee.push_back(plant.step(sp).legs[0].q[2]);
    }
    return knee;
  };
  auto largest_gap = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
    return d;
  };
  const double at48 = largest_gap(swing(true, 48), swing(false, 48));
  const double at96 = largest_gap(swing(true, 96), swing(false, 96));
  EXPECT_LT(at96, 0.65 * at48);
  EXPECT_LT(at96, 0.002);  // rad
}

TEST(Plant, RefusesBadSetup) {
  PlantParams p = defaults();
  EXPECT_THROW(Plant("/nonexistent.urdf", p, flat(), 60, 0), UrdfError);
  EXPECT_THROW(Plant(kRobot, p, flat(), 0, 0), std::invalid_argument);
  p.knee_kd = 50;  // kd * h far beyond the stability limit of the integrator
  EXPECT_THROW(Plant(kRobot, p, flat(), 60, 0), std::invalid_argument);
  p = defaults();
  p.contact_max_damping = 400;  // h * 400 N s/m above the 0.3 kg of a calf with its foot
  EXPECT_THROW(Plant(kRobot, p, flat(), 60, 0), std::invalid_argument);
  p.substeps = 24;  // at half the step it is stable again
  EXPECT_NO_THROW(Plant(kRobot, p, flat(), 60, 0));
  p = defaults();
  p.mu_dynamic = 2.0;  // above mu_static
  EXPECT_THROW(Plant(kRobot, p, flat(), 60, 0), ParamError);
  EXPECT_THROW(plant_param_table().load(YAML::Load("plant: {contact: {modulus: -1}}")["plant"], "s.yaml"), ParamError);
}

// The plant needs each leg's three joints (revolute or continuous) and foot link by name; a robot without one is
// refused naming it.
TEST(Plant, RefusesARobotWithoutALegsFootLinkOrJoint) {
  std::ifstream in(kRobot);
  const std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = ::testing::TempDir() + "/no_foot_" + std::to_string(::getpid()) + ".urdf";
  auto refusal = [&](const std::string& from, const std::string& to) {
    std::string text = urdf;
    std::size_t count = 0;
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()), ++count)
      text.replace(at, from.size(), to);
    EXPECT_GT(count, 0u) << from << " is not in " << kRobot;
    std::ofstream(path) << text;
    std::string message;
    try {
      Plant(path, defaults(), flat(), 60, 0);
    } catch (const UrdfError& e) {
      message = e.what();
    }
    std::remove(path.c_str());
    return message;
  };
  const std::string foot = refusal("\"RF_foot\"", "\"RF_toe\"");
  EXPECT_NE(foot.find(path), std::string::npos) << foot;
  EXPECT_NE(foot.find(path + ": the plant needs link 'RF_foot'"), std::string::npos) << foot;
  const std::string joint = refusal("\"LH_knee\"", "\"LH_elbow\"");
  EXPECT_NE(joint.find(path + ": the plant needs joint 'LH_knee'"), std::string::npos) << joint;
  const std::string type = refusal("name=\"RF_knee\" type=\"revolute\"", "name=\"RF_knee\" type=\"prismatic\"");
  EXPECT_NE(type.find(path + ": joint 'RF_knee' must be revolute or continuous, not prismatic"), std::string::npos)
      << type;
}

TEST(Contact, SphereAgainstGroundAndBox) {
  SurfaceContact k{};
  EXPECT_FALSE(ground_contact(SimTK::Vec3(0, 0, 0.03), 0.026, k));
  ASSERT_TRUE(ground_contact(SimTK::Vec3(0, 0, 0.02), 0.026, k));
  EXPECT_NEAR(k.depth, 0.006, 1e-15);
  const Box box{SimTK::Vec3(1, -1, 0), SimTK::Vec3(1.5, 1, 0.092)};
  // On top.
  ASSERT_TRUE(box_contact(SimTK::Vec3(1.2, 0, 0.092 + 0.02), 0.026, box, k));
  EXPECT_NEAR(k.depth, 0.006, 1e-12);
  EXPECT_EQ(k.n, SimTK::Vec3(0, 0, 1));
  // Against the near face.
  ASSERT_TRUE(box_contact(SimTK::Vec3(0.98, 0, 0.05), 0.026, box, k));
  EXPECT_EQ(k.n, SimTK::Vec3(-1, 0, 0));
  // On the edge: the normal points from the edge to the centre.
  ASSERT_TRUE(box_contact(SimTK::Vec3(0.99, 0, 0.102), 0.026, box, k));
  EXPECT_NEAR(k.n[0], -std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(k.n[2], std::sqrt(0.5), 1e-9);
  // Deep inside: pushed out through the nearest face (the top).
  ASSERT_TRUE(box_contact(SimTK::Vec3(1.25, 0, 0.08), 0.026, box, k));
  EXPECT_EQ(k.n, SimTK::Vec3(0, 0, 1));
  EXPECT_NEAR(k.depth, 0.026 + 0.012, 1e-12);
  TerrainGeometry t;
  t.has_box = true;
  t.box = box;
  EXPECT_NEAR(clearance(SimTK::Vec3(1.2, 0, 0.2), 0.026, t), 0.2 - 0.092 - 0.026, 1e-12);
  EXPECT_NEAR(clearance(SimTK::Vec3(0.5, 0, 0.2), 0.026, t), 0.2 - 0.026, 1e-12);
}

// The normal damping is Hunt-Crossley's 1.5 c F_hertz until it saturates at max_damping.
TEST(Contact, NormalDampingIsHuntCrossleyUntilItSaturates) {
  ContactModel m{2e6, 1.1, 1e9, 0.9, 0.8, 5000, 50};
  SurfaceContact k;
  ground_contact(SimTK::Vec3(0, 0, 0.026 - 0.004), 0.026, k);  // 4 mm deep
  const double K = 4.0 / 3.0 * 2e6 * std::sqrt(0.026), elastic = K * 0.004 * std::sqrt(0.004);
  TangentState cur, next;
  const double h = 1.0 / 720, vn = -2.0;  // approaching at 2 m/s
  const double full = contact_force(k, SimTK::Vec3(0, 0, vn), 0.026, m, cur, h, next)[2];
  EXPECT_NEAR(full, elastic * (1 - 1.5 * 1.1 * vn), 1e-9 * full);
  m.max_damping = 100;
  ASSERT_LT(m.max_damping, 1.5 * 1.1 * elastic);  // it saturates here
  const double saturated = contact_force(k, SimTK::Vec3(0, 0, vn), 0.026, m, cur, h, next)[2];
  EXPECT_NEAR(saturated, elastic - 100 * vn, 1e-9 * saturated);
  EXPECT_LT(saturated, full);
}

TEST(Contact, SticksBelowTheFrictionLimitAndSlidesAbove) {
  const ContactModel m{2e6, 0.2, 200, 0.9, 0.8, 5000, 50};
  SurfaceContact k{};
  ASSERT_TRUE(ground_contact(SimTK::Vec3(0, 0, 0.023), 0.026, k));
  TangentState cur, next;
  // Touchdown with no slip: purely normal force, Hertz K d^1.5.
  const SimTK::Vec3 f0 = contact_force(k, SimTK::Vec3(0), 0.026, m, cur, 1e-3, next);
  const double fn = 4.0 / 3.0 * 2e6 * std::sqrt(0.026) * std::pow(0.003, 1.5);
  EXPECT_NEAR(f0[2], fn, 1e-9);
  EXPECT_NEAR(f0[0], 0, 1e-12);
  // A small displacement from the anchor: an elastic restoring force, the anchor stays.
  cur.active = true;
  cur.s = SimTK::Vec3(0.001, 0, 0);
  const SimTK::Vec3 f1 = contact_force(k, SimTK::Vec3(0), 0.026, m, cur, 1e-3, next);
  EXPECT_NEAR(f1[0], -5.0, 1e-9);
  EXPECT_EQ(next.s, cur.s);
  // A large one: Coulomb at mu_d N, the anchor slides to where the spring carries exactly that.
  cur.s = SimTK::Vec3(0.1, 0, 0);
  const SimTK::Vec3 f2 = contact_force(k, SimTK::Vec3(0), 0.026, m, cur, 1e-3, next);
  EXPECT_NEAR(f2[0], -0.8 * fn, 1e-9);
  EXPECT_NEAR(next.s[0], 0.8 * fn / 5000, 1e-12);
}
