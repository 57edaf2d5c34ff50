#include "scenario/plant_params.hpp"

namespace neuroloco::sim {

// Parameters (declared once: key, default, range, units, meaning). Why these defaults: docs/plant.md.
const ParamTable<PlantParams>& plant_param_table() {
  using P = PlantParams;
  static const ParamTable<P> t{
      "plant",
      {
          {"substeps", &P::substeps, 12, 1, 256, "1",
           "physics steps per control period (fixed-step semi-explicit Euler; 12 at 60 Hz = 1.39 ms)"},
          {"gravity", &P::gravity, 9.81, 0, 20, "m/s^2", "gravitational acceleration"},
          {"servo.hip1.kp", &P::hip1_kp, 500, 0, 5000, "N m/rad", "hip1 servo stiffness"},
          {"servo.hip1.kd", &P::hip1_kd, 3, 0, 100, "N m s/rad", "hip1 servo damping"},
          {"servo.hip2.kp", &P::hip2_kp, 800, 0, 5000, "N m/rad", "hip2 servo stiffness"},
          {"servo.hip2.kd", &P::hip2_kd, 5, 0, 100, "N m s/rad", "hip2 servo damping"},
          {"servo.knee.kp", &P::knee_kp, 800, 0, 5000, "N m/rad", "knee servo stiffness"},
          {"servo.knee.kd", &P::knee_kd, 5, 0, 100, "N m s/rad", "knee servo damping"},
          {"servo.implicit_damping", &P::implicit_damping, 0, 0, 1, "bool",
           "integrate the servos' damping implicitly: stable at any kd, and kd no longer inflated by a coarse step"},
          {"servo.rotor.hip1", &P::rotor_hip1, 0.004, 0, 0.1, "kg m^2", "hip1 reflected rotor inertia"},
          {"servo.rotor.hip2", &P::rotor_hip2, 0.004, 0, 0.1, "kg m^2", "hip2 reflected rotor inertia"},
          {"servo.rotor.knee", &P::rotor_knee, 0.009, 0, 0.1, "kg m^2", "knee reflected rotor inertia"},
          {"stop.stiffness", &P::stop_stiffness, 10000, 0, 1e5, "N m/rad", "joint end-stop stiffness beyond the URDF range"},
          {"stop.damping", &P::stop_damping, 2, 0, 100, "N m s/rad", "joint end-stop damping (only beyond the range)"},
          {"stop.linear_stiffness", &P::stop_linear_stiffness, 40000, 0, 1e7, "N/m",
           "prismatic (foot spring) end-stop stiffness beyond the URDF travel"},
          {"foot.stiffness", &P::foot_stiffness, 20000, 1000, 1e6, "N/m",
           "foot spring stiffness, for a URDF with a prismatic <leg>_foot_spring"},
          {"foot.damping", &P::foot_damping, 30, 0, 1000, "N s/m", "foot spring damping"},
          {"contact.modulus", &P::contact_modulus, 2e6, 1e4, 1e9, "Pa",
           "Hertz plane-strain modulus E* of foot and trunk contact"},
          {"contact.dissipation", &P::contact_dissipation, 1.1, 0, 10, "s/m", "Hunt-Crossley dissipation c"},
          {"contact.max_damping", &P::contact_max_damping, 200, 0, 1e5, "N s/m",
           "the normal damping 1.5 c F_hertz saturates here (the foot pad's; explicit steps need it below m/h)"},
          {"contact.mu_static", &P::mu_static, 0.9, 0, 3, "1", "static friction coefficient (stick below mu_s N)"},
          {"contact.mu_dynamic", &P::mu_dynamic, 0.8, 0, 3, "1", "dynamic friction coefficient (slide at mu_d N)"},
          {"contact.tangent_stiffness", &P::tangent_stiffness, 5000, 10, 1e6, "N/m",
           "tangential anchor spring (stiction)"},
          {"contact.tangent_damping", &P::tangent_damping, 50, 0, 1e4, "N s/m", "tangential damper"},
          {"contact.threshold", &P::contact_threshold, 1.0, 0, 1000, "N", "contact flag when the vertical GRF exceeds this"},
          {"hold.height", &P::hold_height, 0.5, 0.05, 5, "m", "trunk origin height while held in the air"},
          {"initial.hip1", &P::initial_hip1, 0.0, -3.2, 3.2, "rad", "initial hip1 angle (and first set point)"},
          {"initial.hip2", &P::initial_hip2, -0.6, -3.2, 3.2, "rad", "initial hip2 angle (and first set point)"},
          {"initial.knee", &P::initial_knee, 1.1, -3.2, 3.2, "rad", "initial knee angle (and first set point)"},
          {"noise.grf", &P::grf_noise, 0, 0, 100, "N", "sigma of the seeded Gaussian noise on each foot's GRF"},
          {"noise.attitude", &P::attitude_noise, 0, 0, 0.5, "rad", "sigma of the seeded Gaussian noise on roll, pitch"},
          {"noise.seed", &P::noise_seed, 1, 0, 2147483647, "1", "seed of the sensor noise"},
      },
      [](const P& p) {
        if (p.mu_dynamic > p.mu_static)
          throw ParamError("plant.contact.mu_dynamic = " + format_number(p.mu_dynamic) +
                           " must not exceed plant.contact.mu_static = " + format_number(p.mu_static));
      }};
  return t;
}

const ParamTable<TerrainParams>& terrain_param_table() {
  using T = TerrainParams;
  static const ParamTable<T> t{
      "terrain",
      {
          {"obstacle.enabled", &T::obstacle, 0, 0, 1, "bool", "a box obstacle on the ground ahead"},
          {"obstacle.height", &T::obstacle_height, 0.092, 0.001, 1, "m", "box height (default: a third of the calf)"},
          {"obstacle.distance", &T::obstacle_distance, 1.0, -10, 100, "m", "x of the box's near face (robot starts at x = 0)"},
          {"obstacle.depth", &T::obstacle_depth, 0.5, 0.01, 100, "m", "box extent along x"},
          {"obstacle.width", &T::obstacle_width, 2.0, 0.01, 100, "m", "box extent along y, centred on y = 0"},
      }};
  return t;
}

}  // namespace neuroloco::sim
