// The plant's and the terrain's parameters: the scenario's sections `plant` and `terrain` (keys, defaults,
// ranges and meaning declared once, in plant_params.cpp). The plant (simulator/plant.hpp) is built from them.
#pragma once

#include "common/params.hpp"

namespace neuroloco::sim {

struct PlantParams {
  int substeps;                     // physics steps per control period (fixed-step semi-explicit Euler)
  double gravity;                   // m/s^2
  // Per-joint PD servo: tau = clamp(kp (q_set - q) - kd qd, +-effort) (N m/rad, N m s/rad); docs/plant.md.
  double hip1_kp, hip1_kd, hip2_kp, hip2_kd, knee_kp, knee_kd;
  bool implicit_damping;           // the servos' kd integrated implicitly ((M + h D) du = h M udot), else explicitly
  double rotor_hip1, rotor_hip2, rotor_knee;  // reflected rotor inertia, kg m^2
  double stop_stiffness, stop_damping;        // joint end stops: N m/rad, N m s/rad
  double stop_linear_stiffness;               // prismatic (foot spring) end stops, N/m
  double foot_stiffness, foot_damping;        // foot spring-damper, N/m, N s/m
  double contact_modulus;          // Hertz plane-strain modulus E* (Pa): F = 4/3 E* sqrt(r) d^1.5
  double contact_dissipation;      // Hunt-Crossley c (s/m): F = F_hertz (1 + 1.5 c d_dot)
  double contact_max_damping;      // N s/m: the normal damping 1.5 c F_hertz saturates here
  double mu_static, mu_dynamic;    // friction coefficients (stick while |F_t| <= mu_s N, slide at mu_d N)
  double tangent_stiffness;        // tangential spring from the touchdown anchor, N/m
  double tangent_damping;          // tangential damper, N s/m
  double contact_threshold;        // contact flag: vertical GRF above this, N
  double hold_height;              // trunk origin height while held, m
  double initial_hip1, initial_hip2, initial_knee;  // joint angles at t = 0 (and the first set point), rad
  double grf_noise;                // sensor noise sigma on each GRF, N (seeded, per foot)
  double attitude_noise;           // sensor noise sigma on roll and pitch, rad
  int noise_seed;
};
const ParamTable<PlantParams>& plant_param_table();  // section "plant"

struct TerrainParams {
  bool obstacle;            // a box obstacle on the ground
  double obstacle_height;   // m
  double obstacle_distance; // x of its near face, m (the robot starts at x = 0 facing +x)
  double obstacle_depth;    // extent along x, m
  double obstacle_width;    // extent along y (centred on y = 0), m
};
const ParamTable<TerrainParams>& terrain_param_table();  // section "terrain"

}  // namespace neuroloco::sim
