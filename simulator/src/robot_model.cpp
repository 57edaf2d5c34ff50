#include "simulator/robot_model.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

namespace neuroloco::sim {

const char* to_string(JointType t) {
  switch (t) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Fixed: return "fixed";
  }
  return "?";
}

double RobotDesc::total_mass() const {
  double m = 0;
  for (const auto& l : links) m += l.mass;
  return m;
}

const LinkDesc& RobotDesc::link(const std::string& n) const {
  for (const auto& l : links)
    if (l.name == n) return l;
  throw UrdfError(source + ": no link '" + n + "'");
}

const JointDesc& RobotDesc::joint(const std::string& n) const {
  for (const auto& j : joints)
    if (j.name == n) return j;
  throw UrdfError(source + ": no joint '" + n + "'");
}

bool RobotDesc::has_joint(const std::string& n) const {
  for (const auto& j : joints)
    if (j.name == n) return true;
  return false;
}

namespace {

// urdfdom reports its parse errors through console_bridge; we collect them for the exception message.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

Pose to_pose(const urdf::Pose& p) {
  Pose out;
  out.p = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  out.R = q.normalized().toRotationMatrix();
  return out;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Mass and inertia of one link, checked: m > 0 finite; the inertia about the COM symmetric positive definite
// and physical (each principal moment no larger than the sum of the other two).
void check_inertial(const std::string& source, const LinkDesc& l, const urdf::Inertial& in) {
  const std::string where = source + ": link '" + l.name + "' <inertial>: ";
  if (!std::isfinite(l.mass) || l.mass <= 0)
    throw UrdfError(where + "mass " + num(l.mass) + " kg must be positive and finite");
  const std::string values = " (ixx=" + num(in.ixx) + " ixy=" + num(in.ixy) + " ixz=" + num(in.ixz) +
                             " iyy=" + num(in.iyy) + " iyz=" + num(in.iyz) + " izz=" + num(in.izz) + ")";
  if (!l.inertia.allFinite()) throw UrdfError(where + "<inertia> has a non-finite entry" + values);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(l.inertia);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  if (!(ev(0) > 0))
    throw UrdfError(where + "<inertia> is not positive definite (principal moments " + num(ev(0)) + ", " +
                    num(ev(1)) + ", " + num(ev(2)) + " kg m^2)" + values);
  const double tol = 1e-9 * ev(2);
  if (ev(2) > ev(0) + ev(1) + tol)
    throw UrdfError(where + "<inertia> breaks the triangle inequality (principal moments " + num(ev(0)) + ", " +
                    num(ev(1)) + ", " + num(ev(2)) + " kg m^2: the largest exceeds the sum of the others)" +
                    values);
}

}  // namespace

RobotDesc parse_urdf(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    throw UrdfError(source + ": URDF parse error: " + e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw UrdfError(source + ": URDF parse error: " + (handler.text().empty() ? "not a valid URDF" : handler.text()));
  const auto root = model->getRoot();
  if (!root) throw UrdfError(source + ": URDF has no root link");

  RobotDesc robot;
  robot.source = source;
  robot.name = model->getName();
  robot.root = root->name;

  // Walk the tree from the root so parents come before children (the builder needs that order).
  std::function<void(const urdf::LinkConstSharedPtr&)> visit = [&](const urdf::LinkConstSharedPtr& link) {
    LinkDesc l;
    l.name = link->name;
    if (!link->inertial)
      throw UrdfError(source + ": link '" + l.name +
                      "' has no <inertial> element (every link needs a mass and an inertia; a massless frame "
                      "is not simulated as a silent 1 kg body)");
    const urdf::Inertial& in = *link->inertial;
    const Pose ip = to_pose(in.origin);
    l.mass = in.mass;
    l.com = ip.p;
    Eigen::Matrix3d Ii;  // about the COM, in the inertial frame
    Ii << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    // Re-express into the link frame: I_L = R I_i R^T (R: inertial frame orientation in the link frame).
    l.inertia = ip.R * Ii * ip.R.transpose();
    check_inertial(source, l, in);
    for (const auto& c : link->collision_array) {
      if (c && c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
        const auto* s = static_cast<const urdf::Sphere*>(c->geometry.get());
        if (!(s->radius > 0))
          throw UrdfError(source + ": link '" + l.name + "' <collision><sphere radius=" + num(s->radius) +
                          "> must be positive");
        l.spheres.push_back({to_pose(c->origin).p, s->radius});
      } else {
        ++l.ignored_collisions;
      }
    }
    robot.links.push_back(std::move(l));

    for (const auto& child : link->child_links) {
      const auto& j = child->parent_joint;
      JointDesc d;
      d.name = j->name;
      d.parent = link->name;
      d.child = child->name;
      d.origin = to_pose(j->parent_to_joint_origin_transform);
      const std::string where = source + ": joint '" + d.name + "'";
      switch (j->type) {
        case urdf::Joint::REVOLUTE: d.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: d.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: d.type = JointType::Prismatic; break;
        case urdf::Joint::FIXED: d.type = JointType::Fixed; break;
        case urdf::Joint::FLOATING:
          throw UrdfError(where + " has type 'floating', which is not supported inside the tree (the root link "
                          "is the floating base; supported: revolute, continuous, prismatic, fixed)");
        case urdf::Joint::PLANAR:
          throw UrdfError(where + " has type 'planar', which is not supported (supported: revolute, "
                          "continuous, prismatic, fixed)");
        default:
          throw UrdfError(where + " has an unknown type (supported: revolute, continuous, prismatic, fixed)");
      }
      if (d.type != JointType::Fixed) {
        const Eigen::Vector3d a(j->axis.x, j->axis.y, j->axis.z);
        if (!a.allFinite() || a.norm() < 1e-9)
          throw UrdfError(where + " <axis xyz=\"" + num(a.x()) + " " + num(a.y()) + " " + num(a.z()) +
                          "\"> is zero or not finite");
        d.axis = a.normalized();
      }
      const double inf = std::numeric_limits<double>::infinity();
      d.lower = -inf;
      d.upper = inf;
      if (j->limits) {
        d.effort = j->limits->effort;
        d.velocity = j->limits->velocity;
        if (d.type == JointType::Revolute || d.type == JointType::Prismatic) {
          d.lower = j->limits->lower;
          d.upper = j->limits->upper;
          if (!(d.lower < d.upper))
            throw UrdfError(where + " <limit lower=" + num(d.lower) + " upper=" + num(d.upper) +
                            "> must have lower < upper");
        }
        if (!(d.effort >= 0) || !(d.velocity >= 0))
          throw UrdfError(where + " <limit effort=" + num(d.effort) + " velocity=" + num(d.velocity) +
                          "> must not be negative");
      }
      if (j->dynamics) d.damping = j->dynamics->damping;
      robot.joints.push_back(d);
      visit(child);
    }
  };
  visit(root);
  if (robot.links.size() != model->links_.size())
    throw UrdfError(source + ": " + std::to_string(model->links_.size() - robot.links.size()) +
                    " link(s) are not connected to the root link '" + robot.root + "'");
  return robot;
}

RobotDesc load_urdf(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw UrdfError(path + ": cannot open the URDF file (missing or unreadable)");
  std::stringstream text;
  text << f.rdbuf();
  return parse_urdf(text.str(), path);
}

}  // namespace neuroloco::sim
