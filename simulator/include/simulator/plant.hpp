// The plant: the quadruped of robots/*.urdf in Simbody, stepped one control period at a time.
// No DDS here: the tick loop (tick_loop.hpp) steps it, for the simulator process and the in-process run.
//
//   Plant plant(urdf, plant_params, terrain_params, 60.0, 1.0);   // held in the air until t = 1 s
//   PlantSensors s = plant.sensors();
//   for (...) s = plant.step(set_points);                           // one control period; servos at physics rate
//
// Legs are RF, RH, LF, LH (in that order everywhere); joints per leg hip1, hip2, knee in the paper's signs
// (hip1 + elevates, hip2 + forward, knee + flexes), the same for every leg (the URDF mirrors the axes).
// World frame: z up, x forward, ground at z = 0. Deterministic: the same inputs give bit-identical outputs.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "common/legs.hpp"
#include "scenario/plant_params.hpp"

namespace neuroloco::sim {

// Legs RF, RH, LF, LH: the project's one list (common/legs.hpp).
constexpr int kLegs = kLegCount;
using neuroloco::kLegNames;

struct LegSetPoint {
  double q[3];  // hip1, hip2, knee (rad, paper convention)
};

struct LegSensors {
  double q[3], qd[3];     // joint angles (rad) and velocities (rad/s)
  double tau[3];          // servo torques applied (N m)
  double energy;          // J since t = 0: the sum over the physics steps of |tau omega| h of the leg's three servos
  double limited[3];      // s since t = 0 that each servo (hip1, hip2, knee) spent at its torque limit
  double grf;             // vertical ground reaction force on the foot (N, continuous, >= 0 without noise)
  double force;           // magnitude of the foot's whole contact force, normal and tangential (N)
  bool contact;           // grf above plant.contact_threshold
  double foot_height;  // the foot's lowest point above the surface under it (m; negative while penetrating)
  double foot[3];      // the centre of the foot's contact sphere in the world (m; the first sphere of <leg>_foot)
  double spring;          // foot spring compression (m)
  bool enabled;           // false while the leg is limp
};

struct BodySensors {
  double x, y, z;            // trunk origin in the world (m)
  double roll, pitch, yaw;   // ZYX (yaw about z, then pitch about y, then roll about x), rad
  double vx, vy, vz;         // trunk origin velocity, world frame (m/s)
  double wx, wy, wz;         // trunk angular velocity, world frame (rad/s)
  bool trunk_contact;        // a trunk contact sphere touches the ground or the obstacle
};

struct PlantSensors {
  double t;   // simulated time, s
  bool held;  // the trunk is still held in the air
  std::array<LegSensors, kLegs> legs;
  BodySensors body;
};

class Plant {
 public:
  // Builds the robot from `urdf_path`; the trunk is held fixed at plant.hold_height until `hold_until_s`
  // (legs free), then released at the start of the first control period at or after it. hold_until_s <= 0:
  // no hold, the robot starts standing on the ground at the initial pose. Throws (UrdfError, ParamError, std::invalid_argument) at setup with the offending values.
  Plant(const std::string& urdf_path, const PlantParams& params, const TerrainParams& terrain,
        double control_rate_hz = 60.0, double hold_until_s = 0.0);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  PlantSensors sensors() const;  // at the current time
  // Advances one control period (substeps physics steps; servos evaluated every physics step). Set points are
  // clamped into the joint ranges; a non-finite set point is ignored (the last one is held) and counted.
  PlantSensors step(const std::array<LegSetPoint, kLegs>& set_points);

  // A limp leg has no servo torque (its end stops and foot spring remain). Hold = keep sending the last set point.
  void set_leg_enabled(int leg, bool enabled);
  bool leg_enabled(int leg) const;
  // A constant external force on the trunk's origin, world frame (N), e.g. a push; until changed.
  void set_trunk_force(double fx, double fy, double fz);

  double time() const;
  double physics_step() const;   // s
  double control_period() const; // s
  double total_mass() const;     // kg, of the built model
  long rejected_set_points() const;  // a leg's set point at a control period: non-finite, the last one held
  long clamped_set_points() const;   // a leg's set point at a control period: outside a joint's range, clamped
  const PlantParams& params() const;
  const TerrainParams& terrain() const;


 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace neuroloco::sim
