// URDF (as RobotDesc) to a Simbody multibody system. Generic: no robot or leg names here.
//   - the root link becomes a free (6-dof, quaternion) body: the floating base;
//   - revolute and continuous joints become MobilizedBody::Pin (the joint axis rotated onto the Pin's z on both
//     sides, so q is the URDF joint angle), prismatic joints MobilizedBody::Slider (axis onto x);
//   - a fixed joint merges its child's mass properties into the parent body (no extra body, no constraint);
//   - URDF inertia (about the COM, in the inertial frame) is re-expressed in the body frame and shifted to the
//     body origin, as Simbody's MassProperties wants it;
//   - optional rotor ("armature") inertia per joint is added to the child body as a disk about the joint axis.
// Forces (gravity, servos, contact) are the caller's: add them to `forces` before realizeTopology().
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

#include "simulator/robot_model.hpp"

namespace neuroloco::sim {

struct BuildOptions {
  // Joint name -> reflected rotor inertia about the joint axis (kg m^2), added as a disk Inertia(J/2, J/2, J)
  // about the axis (a pure axial inertia is not a physical rigid body and Simbody refuses it).
  std::map<std::string, double> rotor_inertia;
};

// Where a URDF link ended up: the Simbody body it belongs to (itself, or the body it was merged into through
// fixed joints) and its frame in that body's frame.
struct LinkFrame {
  SimTK::MobilizedBodyIndex body;
  SimTK::Transform X_BL;
};

struct BuiltJoint {
  std::string name;
  JointType type;
  SimTK::MobilizedBodyIndex body;  // the child's mobilized body; its single q and u are this joint's
  double lower, upper, effort, velocity;
};

struct BuiltSphere {
  std::string link;
  SimTK::MobilizedBodyIndex body;
  SimTK::Vec3 center_B;  // in the body frame
  double radius;
};

// Owns the system and its subsystems (handles into the system; declared in this order on purpose).
struct SimbodyModel {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};

  SimTK::MobilizedBodyIndex root;             // the floating base
  std::vector<BuiltJoint> joints;             // non-fixed joints, in tree order
  std::map<std::string, LinkFrame> links;     // every URDF link
  std::vector<BuiltSphere> spheres;           // every contact sphere
  double mass = 0;                            // sum of the link masses (kg)

  const BuiltJoint& joint(const std::string& name) const;  // throws std::out_of_range naming it
};

std::unique_ptr<SimbodyModel> build_simbody(const RobotDesc& robot, const BuildOptions& options = {});

}  // namespace neuroloco::sim
