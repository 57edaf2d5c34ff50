// The URDF reader and the Simbody builder: mass and inertia round-trips, fixed-joint merging, joint axes and
// signs, and a clear refusal (file and element named) of every malformed or unsupported robot.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "simulator/robot_model.hpp"
#include "simulator/simbody_builder.hpp"

using namespace neuroloco::sim;

namespace {

const std::string kRobot = std::string(NEUROLOCO_ROBOTS_DIR) + "/laikago_like.urdf";
const std::string kTwoLinks = std::string(NEUROLOCO_TEST_DATA) + "/two_links.urdf";

// A minimal robot around one link definition and one joint definition (for the refusal cases).
std::string robot_with(const std::string& child_link, const std::string& joint) {
  return R"(<?xml version="1.0"?><robot name="bad">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  )" + child_link + joint + "</robot>";
}
const std::string kGoodChild =
    R"(<link name="child"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>)";
const std::string kGoodJoint =
    R"(<joint name="j" type="revolute"><parent link="base"/><child link="child"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)";

std::string error_of(const std::string& xml) {
  try {
    parse_urdf(xml, "bad.urdf");
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "";
}

// The whole model's mass properties about its COM, from Simbody, at a given state.
double system_mass(const SimbodyModel& m, const SimTK::State& s) { return m.matter.calcSystemMass(s); }

}  // namespace

TEST(RobotModel, LaikagoLikeHasTheDeclaredFigures) {
  const RobotDesc r = load_urdf(kRobot);
  EXPECT_EQ(r.root, "trunk");
  EXPECT_NEAR(r.total_mass(), 28.2, 1e-9);
  EXPECT_EQ(r.links.size(), 17u);
  EXPECT_EQ(r.joints.size(), 16u);
  // Thigh 200 mm, calf 275 mm (knee to foot centre), as the paper.
  EXPECT_NEAR(r.joint("LH_knee").origin.p.norm(), 0.200, 1e-12);
  EXPECT_NEAR(r.joint("LH_ankle").origin.p.norm(), 0.275, 1e-12);
  EXPECT_EQ(r.joint("LH_ankle").type, JointType::Fixed);  // the foot is rigid on the calf
  // Mirrored hip1 axes, the same hip2 and knee axes on every leg.
  EXPECT_EQ(r.joint("RF_hip1").axis, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(r.joint("LF_hip1").axis, Eigen::Vector3d(1, 0, 0));
  for (const char* leg : {"RF", "RH", "LF", "LH"}) {
    EXPECT_EQ(r.joint(std::string(leg) + "_hip2").axis, Eigen::Vector3d(0, -1, 0));
    EXPECT_EQ(r.joint(std::string(leg) + "_knee").axis, Eigen::Vector3d(0, -1, 0));
    EXPECT_EQ(r.link(std::string(leg) + "_foot").spheres.size(), 1u);
  }
  EXPECT_EQ(r.link("trunk").spheres.size(), 8u);
}

TEST(RobotModel, BuiltMassEqualsTheUrdfSum) {
  for (const std::string& path : {kRobot, kTwoLinks}) {
    const RobotDesc r = load_urdf(path);
    auto m = build_simbody(r);
    SimTK::State s = m->system.realizeTopology();
    m->system.realize(s, SimTK::Stage::Position);
    EXPECT_NEAR(system_mass(*m, s), r.total_mass(), 1e-12) << path;
    EXPECT_NEAR(m->mass, r.total_mass(), 1e-12) << path;
  }
}

TEST(RobotModel, LinkInertiaRoundTrips) {
  // The arm's inertial is offset and rotated (rpy); Simbody holds it about the body origin in the body frame.
  // Shift it back to the COM and compare with the URDF's inertia re-expressed by hand.
  const RobotDesc r = load_urdf(kTwoLinks);
  auto m = build_simbody(r);
  SimTK::State s = m->system.realizeTopology();
  const auto& arm = m->matter.getMobilizedBody(m->links.at("arm").body);
  const SimTK::MassProperties mp = arm.getBodyMassProperties(s);
  // The arm body also carries the merged tool (0.3 kg at x = 0.2, inertia rotated 90 deg about z).
  const double m_arm = 0.7, m_tool = 0.3;
  EXPECT_NEAR(mp.getMass(), m_arm + m_tool, 1e-12);
  const Eigen::Vector3d c_arm(0.1, 0.02, -0.03), c_tool(0.2, 0, 0);
  const Eigen::Vector3d com = (m_arm * c_arm + m_tool * c_tool) / (m_arm + m_tool);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.getMassCenter()[i], com[i], 1e-12);

  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();  // URDF rpy: R = Rz(y) Ry(p) Rx(r)
  Eigen::Matrix3d Ii;
  Ii << 0.004, 0.0002, -0.0001, 0.0002, 0.005, 0.0003, -0.0001, 0.0003, 0.006;
  const Eigen::Matrix3d I_arm = R * Ii * R.transpose();
  EXPECT_TRUE(r.link("arm").inertia.isApprox(I_arm, 1e-12));
  // Expected inertia about the body origin: both parts shifted by the parallel-axis theorem.
  auto shift = [](double mass, const Eigen::Vector3d& c) {
    return mass * (c.dot(c) * Eigen::Matrix3d::Identity() - c * c.transpose());
  };
  const Eigen::Matrix3d I_tool = 0.001 * Eigen::Matrix3d::Identity();  // isotropic: rotation does nothing
  const Eigen::Matrix3d expected = I_arm + shift(m_arm, c_arm) + I_tool + shift(m_tool, c_tool);
  const SimTK::Inertia& I = mp.getInertia();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(I.toMat33()(i, k), expected(i, k), 1e-12) << i << "," << k;
}

TEST(RobotModel, FixedJointsMergeAndAxesFollowTheUrdf) {
  const RobotDesc r = load_urdf(kTwoLinks);
  auto m = build_simbody(r);
  EXPECT_EQ(m->joints.size(), 3u);                // shoulder, slide, spin; the fixed mount made no body
  EXPECT_EQ(m->matter.getNumBodies(), 5);         // ground, base, arm(+tool), slider, wheel
  EXPECT_EQ(m->links.at("tool").body, m->links.at("arm").body);
  EXPECT_EQ(m->spheres.size(), 2u);               // the box collision is not a contact shape
  EXPECT_EQ(r.link("base").ignored_collisions, 1);
  // The tool sphere sits at the tool frame, 0.2 along the arm.
  for (const auto& sp : m->spheres) {
    if (sp.link == "tool") {
      EXPECT_NEAR((sp.center_B - SimTK::Vec3(0.2, 0, 0)).norm(), 0, 1e-12);
    }
  }

  // A positive shoulder angle rotates the arm about +y: the tool (on +x) moves to -z.
  SimTK::State s = m->system.realizeTopology();
  m->system.realizeModel(s);
  const auto& arm = m->matter.getMobilizedBody(m->joint("shoulder").body);
  arm.setOneQ(s, 0, 0.5);
  const auto& slider = m->matter.getMobilizedBody(m->joint("slide").body);
  slider.setOneQ(s, 0, 0.03);
  m->system.realize(s, SimTK::Stage::Position);
  const SimTK::Vec3 tool = arm.findStationLocationInGround(s, m->links.at("tool").X_BL.p());
  EXPECT_NEAR(tool[0], 0.1 + 0.2 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(tool[2], -0.2 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(slider.getBodyOriginLocation(s)[2], 0.03, 1e-12);  // slides along +z
}

TEST(RobotModel, LeftAndRightHip1ElevateTheirThighOutward) {
  // The paper's convention for every leg: hip1 + moves the foot outward, hip2 + forward, knee + flexes
  // (the foot comes forward and up relative to the thigh).
  const RobotDesc r = load_urdf(kRobot);
  auto m = build_simbody(r);
  SimTK::State s = m->system.realizeTopology();
  m->system.realizeModel(s);
  auto foot = [&](const std::string& leg, double q1, double q2, double q3) {
    m->matter.getMobilizedBody(m->joint(leg + "_hip1").body).setOneQ(s, 0, q1);
    m->matter.getMobilizedBody(m->joint(leg + "_hip2").body).setOneQ(s, 0, q2);
    m->matter.getMobilizedBody(m->joint(leg + "_knee").body).setOneQ(s, 0, q3);
    m->system.realize(s, SimTK::Stage::Position);
    const auto& lf = m->links.at(leg + "_foot");
    return m->matter.getMobilizedBody(lf.body).findStationLocationInGround(s, lf.X_BL.p());
  };
  for (const std::string leg : {"RF", "RH", "LF", "LH"}) {
    const double side = leg[0] == 'L' ? 1 : -1;
    const SimTK::Vec3 p0 = foot(leg, 0, 0, 0);
    EXPECT_NEAR(p0[2], -0.475, 1e-9) << leg;  // straight down: thigh + calf
    EXPECT_GT(side * (foot(leg, 0.3, 0, 0)[1] - p0[1]), 0.1) << leg << " hip1 + moves outward";
    EXPECT_GT(foot(leg, 0, 0.3, 0)[0] - p0[0], 0.1) << leg << " hip2 + moves forward";
    const SimTK::Vec3 flexed = foot(leg, 0, 0, 0.5);
    EXPECT_GT(flexed[0] - p0[0], 0.1) << leg << " knee + brings the foot forward";
    EXPECT_GT(flexed[2] - p0[2], 0.02) << leg << " and up";
    foot(leg, 0, 0, 0);
  }
}

TEST(RobotModel, RefusesAMissingFile) {
  try {
    load_urdf("/nonexistent/robot.urdf");
    FAIL();
  } catch (const UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, RefusesAParseError) {
  const std::string e = error_of("<robot name='x'><link name='a'></robot");
  EXPECT_NE(e.find("bad.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("parse error"), std::string::npos) << e;
}

TEST(RobotModel, RefusesALinkWithoutInertia) {
  const std::string e = error_of(robot_with("<link name='child'/>", kGoodJoint));
  EXPECT_NE(e.find("bad.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'child'"), std::string::npos) << e;
  EXPECT_NE(e.find("no <inertial>"), std::string::npos) << e;
}

TEST(RobotModel, RefusesZeroMassAndZeroInertia) {
  const std::string zero_mass = error_of(robot_with(
      R"(<link name="child"><inertial><mass value="0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>)",
      kGoodJoint));
  EXPECT_NE(zero_mass.find("link 'child' <inertial>: mass 0"), std::string::npos) << zero_mass;
  const std::string zero_inertia = error_of(robot_with(
      R"(<link name="child"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>)",
      kGoodJoint));
  EXPECT_NE(zero_inertia.find("link 'child' <inertial>: <inertia> is not positive definite"), std::string::npos)
      << zero_inertia;
}

TEST(RobotModel, RefusesANegativeOrNonFiniteMass) {
  for (const char* m : {"-2.5", "nan", "inf"}) {
    const std::string e = error_of(robot_with(std::string(R"(<link name="child"><inertial><mass value=")") + m +
                                                  R"("/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>)",
                                              kGoodJoint));
    EXPECT_NE(e.find("bad.urdf: link 'child' <inertial>: mass "), std::string::npos) << m << ": " << e;
    EXPECT_NE(e.find("kg must be positive and finite"), std::string::npos) << m << ": " << e;
  }
}

TEST(RobotModel, RefusesANonPositiveDefiniteOrUnphysicalInertia) {
  // Large products of inertia: an eigenvalue goes negative.
  const std::string npd = error_of(robot_with(
      R"(<link name="child"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0.02" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>)",
      kGoodJoint));
  EXPECT_NE(npd.find("link 'child'"), std::string::npos) << npd;
  EXPECT_NE(npd.find("not positive definite"), std::string::npos) << npd;
  EXPECT_NE(npd.find("ixy=0.02"), std::string::npos) << npd;
  // Positive definite but izz > ixx + iyy: no rigid body has it.
  const std::string tri = error_of(robot_with(
      R"(<link name="child"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/></inertial></link>)",
      kGoodJoint));
  EXPECT_NE(tri.find("triangle inequality"), std::string::npos) << tri;
}

TEST(RobotModel, RefusesUnsupportedAndUnknownJointTypes) {
  const std::string planar = error_of(robot_with(
      kGoodChild, R"(<joint name="j" type="planar"><parent link="base"/><child link="child"/><axis xyz="0 0 1"/></joint>)"));
  EXPECT_NE(planar.find("joint 'j' has type 'planar'"), std::string::npos) << planar;
  EXPECT_NE(planar.find("bad.urdf"), std::string::npos) << planar;
  const std::string floating = error_of(
      robot_with(kGoodChild, R"(<joint name="j" type="floating"><parent link="base"/><child link="child"/></joint>)"));
  EXPECT_NE(floating.find("joint 'j' has type 'floating'"), std::string::npos) << floating;
  const std::string unknown = error_of(
      robot_with(kGoodChild, R"(<joint name="j" type="ball"><parent link="base"/><child link="child"/></joint>)"));
  EXPECT_NE(unknown.find("bad.urdf"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("ball"), std::string::npos) << unknown;  // urdfdom's message names the type
}

TEST(RobotModel, RefusesAZeroAxisAndInvertedLimits) {
  const std::string axis = error_of(robot_with(
      kGoodChild, R"(<joint name="j" type="revolute"><parent link="base"/><child link="child"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"));
  EXPECT_NE(axis.find("joint 'j'"), std::string::npos) << axis;
  const std::string limits = error_of(robot_with(
      kGoodChild, R"(<joint name="j" type="revolute"><parent link="base"/><child link="child"/><axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>)"));
  EXPECT_NE(limits.find("joint 'j' <limit lower=1 upper=-1>"), std::string::npos) << limits;
}

TEST(RobotModel, AcceptsTheMinimalRobot) { EXPECT_EQ(error_of(robot_with(kGoodChild, kGoodJoint)), ""); }
