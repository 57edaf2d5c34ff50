// The locomotion analysis on synthetic telemetry whose truth is known: speed, heading change across the yaw's
// wrap-around, lateral drift, the cost of transport from the servos' energy columns, each foot's step figures
// over the window only, and the robot's mass read from a run's scenario.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "analysis/locomotion_analysis.hpp"
#include "synthetic_telemetry.hpp"

namespace neuroloco::analysis {
namespace {

using namespace testing;
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// A synthetic trot at `speed` with a yaw that turns at `yaw_rate` (wrapped into (-pi, pi] as the plant reports
// it), y drifting at `vy`, and each leg's servos doing `power` W.
Telemetry walk(double speed, double yaw_rate, double vy, double power, SyntheticRun r = {}) {
  r.speed_mps = speed;
  Telemetry tel = make_telemetry(r);
  for (std::size_t i = 0; i < tel.size(); ++i) {
    const double t = tel.t[i], after = std::max(0.0, t - r.drop_s);
    tel.yaw[i] = std::remainder(3.0 + yaw_rate * after, 2 * kPi);  // starts near pi: wraps
    tel.y[i] = vy * after;
    for (int leg = 0; leg < kLegs; ++leg) tel.extra[leg_column(leg, "energy")].push_back(power * t);
  }
  return tel;
}

TEST(Locomotion, SpeedHeadingDriftAndCostOfTransportOverTheWindow) {
  const Telemetry tel = walk(0.4, 0.01, 0.02, 25.0);
  const GaitSummary g = analyze(tel);
  const Locomotion lo = analyze_locomotion(tel, g, 10.0, {28.2, 9.81});
  EXPECT_NEAR(lo.end_s - lo.start_s, 10.0, 1e-9);
  EXPECT_NEAR(lo.end_s, 20.0, 1e-9);
  EXPECT_NEAR(lo.speed_mps, 0.4, 1e-9);
  EXPECT_NEAR(lo.heading_change_rad, 0.1, 1e-9) << "unwrapped across +-pi";
  EXPECT_NEAR(lo.lateral_drift_m, 0.2, 1e-9);
  EXPECT_NEAR(lo.displacement_m, std::hypot(4.0, 0.2), 1e-9);
  EXPECT_NEAR(lo.energy_j, 4 * 25.0 * 10.0, 1e-6);
  EXPECT_NEAR(lo.cost_of_transport, 1000.0 / (28.2 * 9.81 * std::hypot(4.0, 0.2)), 1e-9);
  for (const LegLocomotion& l : lo.legs) {
    EXPECT_NEAR(l.stride_s, 1.2, 1e-6);
    EXPECT_NEAR(l.duty_factor, 0.6, 0.02);
    EXPECT_NEAR(l.swing_clearance_m, 0.05, 0.002);
    EXPECT_DOUBLE_EQ(l.stance_pieces_per_stride, 1.0);
    EXPECT_GE(l.strides, 7);  // 10 s of 1.2 s strides, the complete ones
    EXPECT_NEAR(l.energy_j, 250.0, 1e-6);
  }
}

// Only the strides inside the window count: a gait whose clearance changes halfway is measured after the change.
TEST(Locomotion, StepFiguresComeFromTheWindowOnly) {
  SyntheticRun r;
  r.duration_s = 40;
  r.gait = [](double t) {
    SyntheticGait g = trot();
    g.clearance_m = t < 25 ? std::array<double, 4>{0.02, 0.02, 0.02, 0.02} : std::array<double, 4>{0.07, 0.07, 0.07, 0.07};
    return g;
  };
  const Telemetry tel = walk(0.3, 0.0, 0.0, 10.0, r);
  const Locomotion lo = analyze_locomotion(tel, analyze(tel), 10.0, {28.2, 9.81});
  for (const LegLocomotion& l : lo.legs) EXPECT_NEAR(l.swing_clearance_m, 0.07, 0.003);
}

// Without energy columns, or without a mass, there is no cost of transport; the window never starts before the drop.
// The servos' time at the torque limit is counted in stance only: a knee at its limit 30 % of each stance tick
// (and all of each swing tick, which does not count), hip1 10 %, hip2 never.
TEST(Locomotion, TorqueLimitedShareIsOfTheStanceTimeOnly) {
  Telemetry tel = walk(0.4, 0.0, 0.0, 25.0);
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto& contact = tel.legs[static_cast<std::size_t>(leg)].contact;
    std::array<std::vector<double>*, 3> col{};
    for (int j = 0; j < 3; ++j) {
      col[static_cast<std::size_t>(j)] = &tel.extra[leg_column(leg, "limited" + std::to_string(j + 1))];
      col[static_cast<std::size_t>(j)]->push_back(0.0);
    }
    for (std::size_t i = 1; i < tel.size(); ++i) {
      const double dt = tel.t[i] - tel.t[i - 1];
      const bool stance = contact[i] > 0.5;
      col[0]->push_back(col[0]->back() + (stance ? 0.1 * dt : 0.0));
      col[1]->push_back(col[1]->back());
      col[2]->push_back(col[2]->back() + (stance ? 0.3 : 1.0) * dt);
    }
  }
  const Locomotion lo = analyze_locomotion(tel, analyze(tel), 10.0, {28.2, 9.81});
  for (const LegLocomotion& l : lo.legs) {
    EXPECT_NEAR(l.limited_stance[0], 0.1, 1e-9);
    EXPECT_NEAR(l.limited_stance[1], 0.0, 1e-12);
    EXPECT_NEAR(l.limited_stance[2], 0.3, 1e-9);
  }
  // Telemetry without the columns (an older run) has no figure.
  const Telemetry old = walk(0.4, 0.0, 0.0, 25.0);
  const Locomotion without = analyze_locomotion(old, analyze(old), 10.0, {28.2, 9.81});
  for (double v : without.legs[0].limited_stance) EXPECT_TRUE(std::isnan(v));
}

TEST(Locomotion, NoEnergyOrNoMassGivesNoCostOfTransportAndTheWindowStartsAtTheDrop) {
  SyntheticRun r;
  r.duration_s = 9;
  const Telemetry plain = make_telemetry(r);
  const Locomotion a = analyze_locomotion(plain, analyze(plain), 10.0, {28.2, 9.81});
  EXPECT_TRUE(std::isnan(a.energy_j));
  EXPECT_TRUE(std::isnan(a.cost_of_transport));
  EXPECT_NEAR(a.start_s, 4.0, 1e-9);
  const Telemetry tel = walk(0.3, 0.0, 0.0, 10.0, r);
  const Locomotion b = analyze_locomotion(tel, analyze(tel), 10.0, RunBody{});
  EXPECT_TRUE(std::isfinite(b.energy_j));
  EXPECT_TRUE(std::isnan(b.cost_of_transport));
  // On a lighter planet the same work over the same distance is a larger cost of transport.
  const Locomotion earth = analyze_locomotion(tel, analyze(tel), 10.0, {28.2, 9.81});
  const Locomotion mars = analyze_locomotion(tel, analyze(tel), 10.0, {28.2, 3.71});
  EXPECT_NEAR(mars.cost_of_transport, earth.cost_of_transport * 9.81 / 3.71, 1e-9 * mars.cost_of_transport);
}

// The mass of the robot a scenario names, the sum of its links' inertial masses (NaN when it cannot be read), and
// the scenario's gravity (9.81 when it does not say); the cost of transport divides by their product.
TEST(Locomotion, RobotMassAndGravityFromTheScenario) {
  const fs::path dir = fs::temp_directory_path() / ("neuroloco_mass_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path urdf = dir / "two.urdf";
  std::ofstream(urdf) << R"(<robot name="two">
  <link name="a"><inertial><mass value="2.5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="b"><inertial><mass value="0.7"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
)";
  std::ofstream(dir / "scenario.yaml") << "robot: " << urdf.string() << "\nplant: {gravity: 3.71}\n";
  const RunBody body = read_run_body((dir / "scenario.yaml").string());
  EXPECT_NEAR(body.mass_kg, 3.2, 1e-12);
  EXPECT_EQ(body.gravity, 3.71);
  std::ofstream(dir / "missing.yaml") << "robot: " << (dir / "none.urdf").string() << "\n";
  EXPECT_TRUE(std::isnan(read_run_body((dir / "missing.yaml").string()).mass_kg));
  EXPECT_EQ(read_run_body((dir / "missing.yaml").string()).gravity, 9.81);
  EXPECT_TRUE(std::isnan(read_run_body((dir / "absent.yaml").string()).mass_kg));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace neuroloco::analysis
