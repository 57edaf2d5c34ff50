// A robot read from URDF into plain, validated data (no Simbody here): links with their mass properties and
// contact spheres, joints with their frames, axes and limits. The Simbody builder turns this into a
// multibody system; tests and tools can inspect it without a simulator.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace neuroloco::sim {

// Thrown for an unreadable, malformed or unsupported robot; the message names the file and the element.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A rigid transform: a point x given in the child frame is p + R x in the parent frame.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

struct ContactSphere {
  Eigen::Vector3d center;  // in the link frame (m)
  double radius;           // m
};

struct LinkDesc {
  std::string name;
  double mass = 0;                                        // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // centre of mass in the link frame (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // about the COM, expressed in the link frame (kg m^2)
  std::vector<ContactSphere> spheres;                     // collision spheres (other shapes are not contact shapes)
  int ignored_collisions = 0;                             // collision elements that were not spheres
};

enum class JointType { Revolute, Continuous, Prismatic, Fixed };
const char* to_string(JointType t);

struct JointDesc {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent, child;  // link names
  Pose origin;                // child (joint) frame in the parent link frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint frame
  double lower = 0, upper = 0;    // rad or m (continuous: -inf, +inf)
  double effort = 0;              // N m or N (0: unlimited)
  double velocity = 0;            // rad/s or m/s (0: unlimited)
  double damping = 0;             // URDF <dynamics damping>, N m s/rad (informational; the plant declares its own)
};

struct RobotDesc {
  std::string source;  // file the robot came from (for messages)
  std::string name;
  std::string root;    // root link: becomes the floating base
  std::vector<LinkDesc> links;
  std::vector<JointDesc> joints;  // parents before children (tree order from the root)

  double total_mass() const;
  const LinkDesc& link(const std::string& name) const;    // throws UrdfError if absent
  const JointDesc& joint(const std::string& name) const;  // throws UrdfError if absent
  bool has_joint(const std::string& name) const;
};

// Reads and validates a URDF file. Refused (UrdfError naming the file and the element): a missing or unreadable
// file, XML or URDF syntax errors, a link without <inertial>, a non-positive or non-finite mass, an inertia that
// is not symmetric positive definite or breaks the triangle inequality, joint types other than revolute,
// continuous, prismatic and fixed (planar, floating), a zero axis, inverted limits.
RobotDesc load_urdf(const std::string& path);
// The same from URDF text; `source` names it in messages.
RobotDesc parse_urdf(const std::string& xml, const std::string& source);

}  // namespace neuroloco::sim
