#include "simulator/plant.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "simulator/contact.hpp"
#include "simulator/robot_model.hpp"
#include "simulator/simbody_builder.hpp"

namespace neuroloco::sim {

using namespace SimTK;

// ---------------------------------------------------------------------------------------------------------------
namespace {

constexpr const char* kJointSuffix[3] = {"_hip1", "_hip2", "_knee"};
constexpr const char* kSpringSuffix = "_foot_spring";
constexpr const char* kFootSuffix = "_foot";

struct Servo {
  int q, u;                  // indices into the state's Q and U
  double kp, kd, effort, vmax, lower, upper;
  double set;                // set point, rad (within [lower, upper])
  bool enabled = true;
};

struct Stop {  // end stops of every moving joint: one-sided spring-damper beyond [lower, upper]
  int q, u;
  double lower, upper, k, c;
};

struct Spring {  // foot spring-damper on a prismatic joint: F = -k q - c qd (q = compression, rest at 0)
  int q, u;
  double k, c;
};

struct Sphere {
  MobilizedBodyIndex body;
  Vec3 center_B;
  double r;
  int leg;      // 0..3 for a foot, -1 otherwise
  bool trunk;   // on the floating base
};

// The servo's PD law before its limits.
double servo_pd(const Servo& s, double q, double qd) { return s.kp * (s.set - q) - s.kd * qd; }

// Servo torque: tau = kp (q_set - q) - kd qd, clipped to the effort limit; at the velocity limit the motor
// gives no torque that would speed the joint up further (a flat-then-zero torque-speed curve).
double servo_torque(const Servo& s, double q, double qd) {
  if (!s.enabled) return 0;
  double tau = servo_pd(s, q, qd);
  if (s.effort > 0) tau = std::clamp(tau, -s.effort, s.effort);
  if (s.vmax > 0 && std::abs(qd) >= s.vmax && tau * qd > 0) tau = 0;
  return tau;
}

double stop_force(const Stop& s, double q, double qd) {
  if (q > s.upper) return std::min(0.0, -s.k * (q - s.upper) - s.c * qd);
  if (q < s.lower) return std::max(0.0, -s.k * (q - s.lower) - s.c * qd);
  return 0;
}

}  // namespace

// Everything that acts on the robot besides gravity, evaluated once per physics step (so the servos run at the
// physics rate): servos, end stops, foot springs, contacts, the external trunk force. The tangent (stiction)
// states are the plant's: calcForce reads `cur` and writes the proposed `next`; the plant commits after a step.
class PlantForce : public Force::Custom::Implementation {
 public:
  PlantForce(const SimbodyMatterSubsystem& matter) : matter_(matter) {}

  void calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                 Vector& mobilityForces) const override {
    const Vector& q = state.getQ();
    const Vector& u = state.getU();
    for (std::size_t k = 0; k < servos.size(); ++k) {
      const Servo& s = servos[k];
      servo_tau[k] = servo_torque(s, q[s.q], u[s.u]);
      mobilityForces[s.u] += servo_tau[k];
    }
    for (const auto& s : stops) mobilityForces[s.u] += stop_force(s, q[s.q], u[s.u]);
    for (const auto& s : springs) mobilityForces[s.u] += -s.k * q[s.q] - s.c * u[s.u];
    contacts(state, &bodyForces, next);
    if (push != Vec3(0)) bodyForces[root][1] += push;
  }
  Real calcPotentialEnergy(const State&) const override { return 0; }

  // Contact forces at `state` from the current tangent states; applies them if bodyForces is given, writes the
  // proposed tangent states into `nxt`, and the per-foot vertical GRF, the per-foot force vector and the trunk flag
  // into grf / foot_force / trunk_hit.
  void contacts(const State& state, Vector_<SpatialVec>* bodyForces, std::vector<TangentState>& nxt) const {
    for (double& g : grf) g = 0;
    for (Vec3& g : foot_force) g = Vec3(0);
    trunk_hit = false;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const Sphere& sp = spheres[i];
      const MobilizedBody& mb = matter_.getMobilizedBody(sp.body);
      const Transform& X_GB = mb.getBodyTransform(state);
      const Vec3 c = X_GB * sp.center_B;
      SurfaceContact k[kSurfaces];
      bool hit[kSurfaces] = {ground_contact(c, sp.r, k[0]), terrain.has_box && box_contact(c, sp.r, terrain.box, k[1])};
      for (int s = 0; s < kSurfaces; ++s) {
        const std::size_t ti = i * kSurfaces + static_cast<std::size_t>(s);
        if (!hit[s]) {
          nxt[ti] = TangentState{};
          continue;
        }
        const SpatialVec& V = mb.getBodyVelocity(state);
        const Vec3 r = k[s].point - X_GB.p();
        const Vec3 v = V[1] + V[0] % r;  // velocity of the body's material point at the contact
        const Vec3 f = contact_force(k[s], v, sp.r, model, cur[ti], h, nxt[ti]);
        if (bodyForces) {
          (*bodyForces)[sp.body][0] += r % f;
          (*bodyForces)[sp.body][1] += f;
        }
        if (sp.leg >= 0) {
          grf[static_cast<std::size_t>(sp.leg)] += f[2];
          foot_force[static_cast<std::size_t>(sp.leg)] += f;
        }
        if (sp.trunk) trunk_hit = true;
      }
    }
  }

  std::vector<Servo> servos;  // leg-major: leg * 3 + joint
  mutable std::vector<double> servo_tau;  // the servo torques of the last evaluation, as servos (N m)
  std::vector<Stop> stops;
  std::vector<Spring> springs;
  std::vector<Sphere> spheres;
  TerrainGeometry terrain;
  ContactModel model{};
  double h = 0;
  MobilizedBodyIndex root;
  Vec3 push = Vec3(0);
  std::vector<TangentState> cur;           // per sphere x surface, at the start of the step
  mutable std::vector<TangentState> next;  // proposed by the last evaluation
  mutable std::array<double, kLegs> grf{};
  mutable std::array<Vec3, kLegs> foot_force{Vec3(0), Vec3(0), Vec3(0), Vec3(0)};
  mutable bool trunk_hit = false;

 private:
  const SimbodyMatterSubsystem& matter_;
};

struct Plant::Impl {
  PlantParams p;
  TerrainParams terrain;
  double rate = 60;
  double hold_until = 0;
  double h = 0;
  long tick = 0;
  long rejected = 0;
  long clamped = 0;
  bool held = false;
  std::unique_ptr<SimbodyModel> model;
  PlantForce* force = nullptr;  // owned by the force subsystem
  State state;
  int root_q = 0;  // first q of the floating base (quaternion w x y z, then position)
  int u0 = 0;      // first u of the matter subsystem (the mass matrix's row 0)
  int root_u = 0;  // first of the floating base's six u
  std::array<int, kLegs> spring_q{};
  std::array<bool, kLegs> has_spring{};
  Vector qdot, u_new;  // scratch, sized once
  Matrix mass;               // scratch of the implicit servo damping, sized once: M,
  Eigen::MatrixXd A;         // M + h D,
  Eigen::VectorXd b, du;     // h M udot and the solution,
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  std::vector<double> damp;  // per mobility: h kd of an unsaturated servo, else 0
  std::mt19937_64 rng;
  std::array<double, kLegs> grf_noise{};
  double roll_noise = 0, pitch_noise = 0;
  std::array<double, kLegs> servo_energy{};  // J since t = 0, per leg: the sum of |tau omega| dt of its servos
  std::array<double, 3 * kLegs> servo_limited{};  // s since t = 0, per servo: the physics steps at its torque limit

  void draw_noise() {
    std::normal_distribution<double> n(0.0, 1.0);
    for (double& g : grf_noise) g = p.grf_noise > 0 ? p.grf_noise * n(rng) : 0;
    roll_noise = p.attitude_noise > 0 ? p.attitude_noise * n(rng) : 0;
    pitch_noise = p.attitude_noise > 0 ? p.attitude_noise * n(rng) : 0;
  }

  // The servos' damping taken implicitly, as MuJoCo's Euler integrator takes joint damping: the damper acts with
  // the new velocities, M (u(n+1) - u(n)) = h (f(n) + D u(n) - D u(n+1)), so (M + h D) du = h M udot(n), D the
  // kd of each servo whose torque is not saturated (a clipped torque has no velocity term). Stable at any kd; at a
  // coarse step it damps the light modes a little less than kd would, where the explicit step damps them more (by
  // about 1.6 on a thigh's 0.011 kg m^2 at 1.39 ms, docs/plant.md); both converge to kd's motion. The base's rows
  // are held at du = 0 while it is locked. The servo torques of the step become those of the new velocities.
  void implicit_servo_damping() {
    const Vector& u = state.getU();
    const Vector& qv = state.getQ();
    std::fill(damp.begin(), damp.end(), 0.0);
    bool any = false;
    for (const Servo& s : force->servos) {
      if (!s.enabled || s.kd <= 0) continue;
      if (servo_torque(s, qv[s.q], u[s.u]) != servo_pd(s, qv[s.q], u[s.u])) continue;  // at a limit: no kd term
      damp[static_cast<std::size_t>(s.u - u0)] = h * s.kd;
      any = true;
    }
    if (!any) return;
    model->matter.calcM(state, mass);
    const int n = mass.nrow();
    auto locked = [&](int i) { return held && i >= root_u - u0 && i < root_u - u0 + 6; };
    for (int r = 0; r < n; ++r) {
      double acc = 0;
      for (int c = 0; c < n; ++c) {
        A(r, c) = locked(r) || locked(c) ? (r == c ? 1.0 : 0.0) : mass(r, c);
        acc += A(r, c) * (u_new[u0 + c] - u[u0 + c]);
      }
      A(r, r) += damp[static_cast<std::size_t>(r)];
      b(r) = locked(r) ? 0.0 : acc;
    }
    ldlt.compute(A);  // the same size every step: no allocation
    du = ldlt.solve(b);
    for (int r = 0; r < n; ++r) u_new[u0 + r] = u[u0 + r] + du(r);
    for (std::size_t k = 0; k < force->servos.size(); ++k) {
      const Servo& s = force->servos[k];
      if (damp[static_cast<std::size_t>(s.u - u0)] > 0) force->servo_tau[k] -= s.kd * (u_new[s.u] - u[s.u]);
    }
  }

  // One physics step of fixed-step semi-explicit (symplectic) Euler:
  //   u(n+1) = u(n) + h udot(q(n), u(n));   q(n+1) = q(n) + h N(q(n)) u(n+1);  quaternion renormalised.
  // The same scheme as Simbody's SemiExplicitEulerIntegrator, without its per-step bookkeeping; the locked base
  // (held phase) has udot = 0 and u = 0, so it stays put.
  void physics_step(double t_next) {
    MultibodySystem& sys = model->system;
    sys.realize(state, Stage::Acceleration);
    {
      const Vector& ud = state.getUDot();
      const Vector& u = state.getU();
      for (int i = 0; i < u.size(); ++i) u_new[i] = u[i] + h * ud[i];
    }
    if (p.implicit_damping) implicit_servo_damping();
    {
      Vector& u = state.updU();  // element copies: no temporaries, no allocation
      for (int i = 0; i < u.size(); ++i) u[i] = u_new[i];
    }
    // The servos' work over the step, |tau omega| h with the torques of the step and the new velocities (the
    // cost of transport's numerator: a motor pays for braking as for driving).
    // And the time each spent at its torque limit (servo_torque clips to exactly +-effort).
    for (std::size_t k = 0; k < force->servos.size(); ++k) {
      const Servo& sv = force->servos[k];
      servo_energy[k / 3] += std::abs(force->servo_tau[k] * u_new[sv.u]) * h;
      if (sv.effort > 0 && std::abs(force->servo_tau[k]) >= sv.effort) servo_limited[k] += h;
    }
    model->matter.multiplyByN(state, false, u_new, qdot);  // N(q) depends on q only: Position stage is valid
    Vector& q = state.updQ();
    for (int i = 0; i < q.size(); ++i) q[i] += h * qdot[i];
    double n2 = 0;
    for (int i = 0; i < 4; ++i) n2 += q[root_q + i] * q[root_q + i];
    const double inv = 1.0 / std::sqrt(n2);
    for (int i = 0; i < 4; ++i) q[root_q + i] *= inv;
    state.setTime(t_next);
    std::swap(force->cur, force->next);
  }
};

Plant::Plant(const std::string& urdf_path, const PlantParams& params, const TerrainParams& terrain,
             double control_rate_hz, double hold_until_s)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  plant_param_table().check(params);
  terrain_param_table().check(terrain);
  if (!(control_rate_hz > 0 && control_rate_hz <= 10000))
    throw std::invalid_argument("plant: control rate " + format_number(control_rate_hz) + " Hz must be in (0, 10000]");
  if (!std::isfinite(hold_until_s)) throw std::invalid_argument("plant: hold_until must be finite");
  m.p = params;
  m.terrain = terrain;
  m.rate = control_rate_hz;
  m.hold_until = hold_until_s;
  m.h = 1.0 / (control_rate_hz * params.substeps);
  // Stability of semi-explicit Euler on this model (docs/plant.md): the servo damping acts on light modes
  // (a thigh swinging between hip2 and knee, about 0.01 kg m^2 with the rotor); measured here, kd 5 was stable
  // at h = 1.39 ms (kd*h = 0.0069) and went unstable at 1.67 ms (0.0083). Refuse what is known to blow up.
  const double kd_max = std::max({params.hip1_kd, params.hip2_kd, params.knee_kd});
  if (!params.implicit_damping && kd_max * m.h > 0.008)
    throw std::invalid_argument("plant: servo kd " + format_number(kd_max) + " N m s/rad with a physics step of " +
                                format_number(m.h) + " s gives kd*h = " + format_number(kd_max * m.h) +
                                " > 0.008: the integrator goes unstable; raise plant.substeps, lower kd or set "
                                "plant.servo.implicit_damping");

  const RobotDesc robot = load_urdf(urdf_path);
  BuildOptions opt;
  const double rotor[3] = {params.rotor_hip1, params.rotor_hip2, params.rotor_knee};
  for (const char* leg : kLegNames)
    for (int j = 0; j < 3; ++j) {
      const std::string name = std::string(leg) + kJointSuffix[j];
      if (!robot.has_joint(name))
        throw UrdfError(urdf_path + ": the plant needs joint '" + name + "' (legs " +
                        "RF, RH, LF, LH with joints <leg>_hip1, <leg>_hip2, <leg>_knee)");
      const JointType type = robot.joint(name).type;
      if (type != JointType::Revolute && type != JointType::Continuous)
        throw UrdfError(urdf_path + ": joint '" + name + "' must be revolute or continuous, not " + to_string(type));
      opt.rotor_inertia[name] = rotor[j];
    }
  m.model = build_simbody(robot, opt);
  SimbodyModel& sm = *m.model;
  Force::Gravity(sm.forces, sm.matter, -ZAxis, params.gravity);
  m.force = new PlantForce(sm.matter);
  Force::Custom(sm.forces, m.force);  // the subsystem owns it
  PlantForce& f = *m.force;

  m.state = sm.system.realizeTopology();
  sm.system.realizeModel(m.state);
  const int q0 = m.state.getQStart(sm.matter.getMySubsystemIndex());
  const int u0 = m.state.getUStart(sm.matter.getMySubsystemIndex());
  auto qi = [&](MobilizedBodyIndex b) { return q0 + sm.matter.getMobilizedBody(b).getFirstQIndex(m.state); };
  auto ui = [&](MobilizedBodyIndex b) { return u0 + sm.matter.getMobilizedBody(b).getFirstUIndex(m.state); };
  m.root_q = qi(sm.root);
  m.u0 = u0;
  m.root_u = ui(sm.root);

  const double kp[3] = {params.hip1_kp, params.hip2_kp, params.knee_kp};
  const double kd[3] = {params.hip1_kd, params.hip2_kd, params.knee_kd};
  const double q_init[3] = {params.initial_hip1, params.initial_hip2, params.initial_knee};
  for (int leg = 0; leg < kLegs; ++leg)
    for (int j = 0; j < 3; ++j) {
      const BuiltJoint& bj = sm.joint(std::string(kLegNames[static_cast<std::size_t>(leg)]) + kJointSuffix[j]);
      Servo s{qi(bj.body), ui(bj.body), kp[j], kd[j], bj.effort, bj.velocity, bj.lower, bj.upper, 0, true};
      s.set = std::clamp(q_init[j], bj.lower, bj.upper);
      f.servos.push_back(s);
      f.servo_tau.push_back(0.0);
      sm.matter.getMobilizedBody(bj.body).setOneQ(m.state, 0, s.set);
    }
  for (const auto& bj : sm.joints) {
    const bool prismatic = bj.type == JointType::Prismatic;
    if (bj.type == JointType::Continuous) continue;
    f.stops.push_back({qi(bj.body), ui(bj.body), bj.lower, bj.upper,
                       prismatic ? params.stop_linear_stiffness : params.stop_stiffness,
                       prismatic ? 0.0 : params.stop_damping});
  }
  for (int leg = 0; leg < kLegs; ++leg) {
    const std::string name = std::string(kLegNames[static_cast<std::size_t>(leg)]) + kSpringSuffix;
    for (const auto& bj : sm.joints)
      if (bj.name == name) {
        if (bj.type != JointType::Prismatic)
          throw UrdfError(urdf_path + ": joint '" + name + "' must be prismatic (the foot spring)");
        f.springs.push_back({qi(bj.body), ui(bj.body), params.foot_stiffness, params.foot_damping});
        m.spring_q[static_cast<std::size_t>(leg)] = qi(bj.body);
        m.has_spring[static_cast<std::size_t>(leg)] = true;
      }
  }
  for (const auto& s : sm.spheres) {
    int leg = -1;
    for (int l = 0; l < kLegs; ++l)
      if (s.link == std::string(kLegNames[static_cast<std::size_t>(l)]) + kFootSuffix) leg = l;
    f.spheres.push_back({s.body, s.center_B, s.radius, leg, s.body == sm.root});
  }
  for (int l = 0; l < kLegs; ++l) {
    const std::string foot = std::string(kLegNames[static_cast<std::size_t>(l)]) + kFootSuffix;
    bool found = false;
    for (const auto& s : f.spheres) found = found || s.leg == l;
    if (!found && !sm.links.count(foot))
      throw UrdfError(urdf_path + ": the plant needs link '" + foot + "' (each leg's foot: RF_foot, RH_foot, " +
                      "LF_foot, LH_foot, with a <collision><sphere>)");
    if (!found) throw UrdfError(urdf_path + ": link '" + foot + "' needs a <collision><sphere> (the foot)");
  }
  f.terrain.has_box = terrain.obstacle;
  f.terrain.box = Box{Vec3(terrain.obstacle_distance, -terrain.obstacle_width / 2, 0),
                      Vec3(terrain.obstacle_distance + terrain.obstacle_depth, terrain.obstacle_width / 2,
                           terrain.obstacle_height)};
  // The contact's normal damper acts on the bodies that carry contact spheres: semi-explicit Euler integrates it
  // stably while max_damping * h stays below the lightest such body's mass (a limp leg's foot slammed into the
  // ground blew up above it). Refuse what is known to blow up, as for the servos' kd.
  double lightest = 1e300;
  for (const auto& sp : f.spheres)
    lightest = std::min(lightest, sm.matter.getMobilizedBody(sp.body).getBodyMass(m.state));
  if (params.contact_max_damping * m.h > lightest)
    throw std::invalid_argument("plant: contact max_damping " + format_number(params.contact_max_damping) +
                                " N s/m with a physics step of " + format_number(m.h) + " s exceeds m/h = " +
                                format_number(lightest / m.h) + " of the lightest body with a contact sphere (" +
                                format_number(lightest) + " kg): the integrator goes unstable; raise plant.substeps "
                                "or lower plant.contact.max_damping");
  f.model = {params.contact_modulus, params.contact_dissipation, params.contact_max_damping, params.mu_static,
             params.mu_dynamic, params.tangent_stiffness, params.tangent_damping};
  f.h = m.h;
  f.root = sm.root;
  f.cur.assign(f.spheres.size() * kSurfaces, TangentState{});
  f.next = f.cur;

  // Initial placement: trunk level at hold.height; without a hold, lowered until the lowest contact sphere
  // touches the terrain under it (the robot starts standing at the initial pose).
  const MobilizedBody& base = sm.matter.getMobilizedBody(sm.root);
  base.setQToFitTranslation(m.state, Vec3(0, 0, params.hold_height));
  m.held = hold_until_s > 0;
  if (!m.held) {
    sm.system.realize(m.state, Stage::Position);
    double gap = 1e9;
    for (const auto& s : f.spheres)
      gap = std::min(gap, clearance(sm.matter.getMobilizedBody(s.body).getBodyTransform(m.state) * s.center_B, s.r,
                                    f.terrain));
    base.setQToFitTranslation(m.state, Vec3(0, 0, params.hold_height - gap));
  } else {
    base.lock(m.state, Motion::Position);
  }
  sm.system.realize(m.state, Stage::Velocity);
  m.u_new.resize(m.state.getNU());
  {
    const int nu = sm.matter.getNumMobilities();
    m.mass.resize(nu, nu);
    m.A.resize(nu, nu);
    m.b.resize(nu);
    m.du.resize(nu);
    m.ldlt = Eigen::LDLT<Eigen::MatrixXd>(nu);
    m.damp.assign(static_cast<std::size_t>(nu), 0.0);
  }
  m.qdot.resize(m.state.getNQ());
  m.rng.seed(static_cast<std::uint64_t>(params.noise_seed));
  m.draw_noise();
}

Plant::~Plant() = default;

PlantSensors Plant::step(const std::array<LegSetPoint, kLegs>& set_points) {
  Impl& m = *impl_;
  PlantForce& f = *m.force;
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegSetPoint& sp = set_points[static_cast<std::size_t>(leg)];
    if (!(std::isfinite(sp.q[0]) && std::isfinite(sp.q[1]) && std::isfinite(sp.q[2]))) {
      ++m.rejected;  // hold the last set point
      continue;
    }
    bool clamped = false;
    for (int j = 0; j < 3; ++j) {
      Servo& s = f.servos[static_cast<std::size_t>(leg * 3 + j)];
      s.set = std::clamp(sp.q[j], s.lower, s.upper);
      clamped = clamped || s.set != sp.q[j];
    }
    m.clamped += clamped;
  }
  m.state.invalidateAllCacheAtOrAbove(Stage::Dynamics);  // the forces' inputs changed
  const double t0 = static_cast<double>(m.tick) / m.rate;
  if (m.held && t0 >= m.hold_until - 1e-9) {
    m.model->matter.getMobilizedBody(m.model->root).unlock(m.state);  // release: an Instance-stage change
    m.held = false;
  }
  for (int k = 1; k <= m.p.substeps; ++k)
    m.physics_step(t0 + static_cast<double>(k) / (m.rate * m.p.substeps));
  ++m.tick;
  m.state.setTime(static_cast<double>(m.tick) / m.rate);  // exact tick time, no accumulated rounding
  m.draw_noise();
  return sensors();
}

PlantSensors Plant::sensors() const {
  const Impl& m = *impl_;
  const PlantForce& f = *m.force;
  const SimbodyModel& sm = *m.model;
  sm.system.realize(m.state, Stage::Velocity);
  PlantSensors out{};
  out.t = m.state.getTime();
  out.held = m.held;
  const Vector& q = m.state.getQ();
  const Vector& u = m.state.getU();
  static thread_local std::vector<TangentState> scratch;
  scratch.resize(f.cur.size());
  f.contacts(m.state, nullptr, scratch);
  for (int leg = 0; leg < kLegs; ++leg) {
    const std::size_t l = static_cast<std::size_t>(leg);
    LegSensors& s = out.legs[l];
    for (int j = 0; j < 3; ++j) {
      const Servo& sv = f.servos[static_cast<std::size_t>(leg * 3 + j)];
      s.q[j] = q[sv.q];
      s.qd[j] = u[sv.u];
      s.tau[j] = servo_torque(sv, q[sv.q], u[sv.u]);
    }
    s.enabled = f.servos[l * 3].enabled;
    s.energy = m.servo_energy[l];
    for (std::size_t j = 0; j < 3; ++j) s.limited[j] = m.servo_limited[l * 3 + j];
    s.grf = f.grf[l] + m.grf_noise[l];
    s.force = f.foot_force[l].norm() + m.grf_noise[l];  // the same sensor noise as the vertical force's
    s.contact = f.grf[l] > m.p.contact_threshold;
    s.spring = m.has_spring[l] ? q[m.spring_q[l]] : 0;
    s.foot_height = 1e9;
    bool placed = false;  // s.foot is the centre of the leg's first sphere
    for (const auto& sp : f.spheres)
      if (sp.leg == leg) {
        const Vec3 c = sm.matter.getMobilizedBody(sp.body).getBodyTransform(m.state) * sp.center_B;
        s.foot_height = std::min(s.foot_height, clearance(c, sp.r, f.terrain));
        if (!placed) s.foot[0] = c[0], s.foot[1] = c[1], s.foot[2] = c[2];
        placed = true;
      }
  }
  const MobilizedBody& base = sm.matter.getMobilizedBody(sm.root);
  const Transform& X = base.getBodyTransform(m.state);
  const SpatialVec& V = base.getBodyVelocity(m.state);
  BodySensors& b = out.body;
  b.x = X.p()[0];
  b.y = X.p()[1];
  b.z = X.p()[2];
  // ZYX angles: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Vec3 ypr = X.R().convertThreeAxesRotationToThreeAngles(BodyRotationSequence, ZAxis, YAxis, XAxis);
  b.yaw = ypr[0];
  b.pitch = ypr[1] + m.pitch_noise;
  b.roll = ypr[2] + m.roll_noise;
  b.wx = V[0][0];
  b.wy = V[0][1];
  b.wz = V[0][2];
  b.vx = V[1][0];
  b.vy = V[1][1];
  b.vz = V[1][2];
  b.trunk_contact = f.trunk_hit;
  return out;
}

void Plant::set_leg_enabled(int leg, bool enabled) {
  if (leg < 0 || leg >= kLegs) throw std::out_of_range("plant: leg index " + std::to_string(leg) + " not in 0..3");
  for (int j = 0; j < 3; ++j) impl_->force->servos[static_cast<std::size_t>(leg * 3 + j)].enabled = enabled;
  impl_->state.invalidateAllCacheAtOrAbove(Stage::Dynamics);
}
bool Plant::leg_enabled(int leg) const {
  if (leg < 0 || leg >= kLegs) throw std::out_of_range("plant: leg index " + std::to_string(leg) + " not in 0..3");
  return impl_->force->servos[static_cast<std::size_t>(leg * 3)].enabled;
}
void Plant::set_trunk_force(double fx, double fy, double fz) {
  impl_->force->push = Vec3(fx, fy, fz);
  impl_->state.invalidateAllCacheAtOrAbove(Stage::Dynamics);
}
double Plant::time() const { return impl_->state.getTime(); }
double Plant::physics_step() const { return impl_->h; }
double Plant::control_period() const { return 1.0 / impl_->rate; }
double Plant::total_mass() const {
  impl_->model->system.realize(impl_->state, Stage::Position);
  return impl_->model->matter.calcSystemMass(impl_->state);
}
long Plant::rejected_set_points() const { return impl_->rejected; }
long Plant::clamped_set_points() const { return impl_->clamped; }
const PlantParams& Plant::params() const { return impl_->p; }
const TerrainParams& Plant::terrain() const { return impl_->terrain; }

}  // namespace neuroloco::sim
