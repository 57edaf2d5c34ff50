#include "simulator/simbody_builder.hpp"

#include <stdexcept>

#include <Eigen/Geometry>

namespace neuroloco::sim {

using namespace SimTK;

const BuiltJoint& SimbodyModel::joint(const std::string& name) const {
  for (const auto& j : joints)
    if (j.name == name) return j;
  throw std::out_of_range("model has no moving joint '" + name + "'");
}

namespace {

Transform to_transform(const Pose& p) {
  const Eigen::Quaterniond q(p.R);
  return Transform(Rotation(SimTK::Quaternion(q.w(), q.x(), q.y(), q.z())), Vec3(p.p.x(), p.p.y(), p.p.z()));
}

Eigen::Matrix3d to_eigen(const Rotation& R) {
  Eigen::Matrix3d E;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) E(i, k) = R[i][k];
  return E;
}

Vec3 to_vec(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }

// Accumulates rigid bodies into one: mass, first and second moments about the body origin (Eigen for the
// arithmetic: GCC 12 reports false array-bounds errors inside SimTK::Mat33 here).
struct MassSum {
  double m = 0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();  // sum m_i c_i
  Eigen::Matrix3d I_O = Eigen::Matrix3d::Zero(); // inertia about the body origin, body frame

  // Adds a mass m at c (body frame) with inertia Ic about its COM, body frame.
  // Parallel axes: I_O = Ic + m (|c|^2 1 - c c^T).
  void add(double mi, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
    m += mi;
    mc += mi * c;
    I_O += Ic + mi * (c.dot(c) * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  MassProperties get() const {
    const Eigen::Vector3d com = mc / m;
    const Inertia I(I_O(0, 0), I_O(1, 1), I_O(2, 2), I_O(0, 1), I_O(0, 2), I_O(1, 2));
    return MassProperties(m, Vec3(com.x(), com.y(), com.z()), I);
  }
};

}  // namespace

std::unique_ptr<SimbodyModel> build_simbody(const RobotDesc& robot, const BuildOptions& options) {
  auto model = std::make_unique<SimbodyModel>();
  for (const auto& [name, J] : options.rotor_inertia) {
    if (!robot.has_joint(name)) throw std::invalid_argument(robot.source + ": rotor inertia given for unknown joint '" + name + "'");
    if (!(J >= 0)) throw std::invalid_argument(robot.source + ": rotor inertia of '" + name + "' must be >= 0");
  }

  // Pass 1: group links into bodies. A link reached through a fixed joint belongs to its parent's body.
  // body_of[link] = the body's root link; X_BL[link] = the link frame in that root link's frame.
  std::map<std::string, std::string> body_of;
  std::map<std::string, Transform> X_BL;
  body_of[robot.root] = robot.root;
  X_BL[robot.root] = Transform();
  for (const auto& j : robot.joints) {  // tree order: the parent is known
    if (j.type == JointType::Fixed) {
      body_of[j.child] = body_of.at(j.parent);
      X_BL[j.child] = X_BL.at(j.parent) * to_transform(j.origin);
    } else {
      body_of[j.child] = j.child;
      X_BL[j.child] = Transform();
    }
  }

  // Pass 2: mass properties of each body from its member links (expressed in the body frame).
  std::map<std::string, MassSum> sums;
  for (const auto& l : robot.links) {
    const Transform& X = X_BL.at(l.name);
    const Eigen::Matrix3d R = to_eigen(X.R());  // I_B = R I_L R^T
    const Vec3 c = X * to_vec(l.com);
    sums[body_of.at(l.name)].add(l.mass, Eigen::Vector3d(c[0], c[1], c[2]), R * l.inertia * R.transpose());
    model->mass += l.mass;
  }
  // Rotor inertia: a disk about the joint axis at the child body's origin (the joint frame). In the child
  // frame the axis is the URDF axis; the disk is diag(J/2, J/2, J) in a frame whose z is the axis.
  for (const auto& j : robot.joints) {
    const auto it = options.rotor_inertia.find(j.name);
    if (it == options.rotor_inertia.end() || it->second == 0 || j.type == JointType::Fixed) continue;
    const double J = it->second;
    const Eigen::Matrix3d R_CA = to_eigen(Rotation(UnitVec3(to_vec(j.axis)), ZAxis));
    const Eigen::Matrix3d Id = R_CA * Eigen::Vector3d(J / 2, J / 2, J).asDiagonal() * R_CA.transpose();
    sums[j.child].add(0, Eigen::Vector3d::Zero(), Id);
  }

  // Pass 3: mobilized bodies, parents first.
  std::map<std::string, MobilizedBodyIndex> mobod;
  {
    Body::Rigid body(sums.at(robot.root).get());
    MobilizedBody::Free base(model->matter.Ground(), Transform(), body, Transform());
    model->root = base.getMobilizedBodyIndex();
    mobod[robot.root] = model->root;
  }
  for (const auto& j : robot.joints) {
    if (j.type == JointType::Fixed) continue;
    const std::string& pb = body_of.at(j.parent);
    MobilizedBody& parent = model->matter.updMobilizedBody(mobod.at(pb));
    const Transform X_PJ = X_BL.at(j.parent) * to_transform(j.origin);  // joint frame in the parent body
    const UnitVec3 axis(to_vec(j.axis));
    Body::Rigid body(sums.at(j.child).get());
    MobilizedBodyIndex idx;
    if (j.type == JointType::Prismatic) {
      // Slider translates along x of its frames: rotate x onto the axis on both sides.
      const Rotation R(axis, XAxis);
      MobilizedBody::Slider s(parent, X_PJ * Transform(R), body, Transform(R));
      idx = s.getMobilizedBodyIndex();
    } else {
      // Pin rotates about z of its frames: rotate z onto the axis on both sides (q = URDF angle).
      const Rotation R(axis, ZAxis);
      MobilizedBody::Pin p(parent, X_PJ * Transform(R), body, Transform(R));
      idx = p.getMobilizedBodyIndex();
    }
    mobod[j.child] = idx;
    model->joints.push_back({j.name, j.type, idx, j.lower, j.upper, j.effort, j.velocity});
  }

  for (const auto& l : robot.links) {
    const MobilizedBodyIndex b = mobod.at(body_of.at(l.name));
    const Transform& X = X_BL.at(l.name);
    model->links[l.name] = {b, X};
    for (const auto& s : l.spheres) model->spheres.push_back({l.name, b, X * to_vec(s.center), s.radius});
  }
  return model;
}

}  // namespace neuroloco::sim
