// How well the robot walks, whatever its coordination: speed, heading, cost of transport and each foot's step
// over the last locomotion_window_s of the run (analysis option; 10 s by default), from telemetry alone.
//
//   speed:          (x_end - x_a) / (t_end - t_a), a = the first tick of the window (m/s, along the world x axis);
//   heading change: yaw_end - yaw_a, yaw unwrapped over the window (rad; + = turned left);
//   lateral drift:  y_end - y_a (m);
//   cost of transport: the servos' work in the window, the sum over the legs of the change of L_energy (each
//                   the integral of |tau omega| over the physics steps), over m g times the trunk's horizontal
//                   displacement in the window (the lab's definition); m is the robot's mass from its URDF, g
//                   the run's plant.gravity.
//   per leg, over the strides wholly inside the window (gait_analysis.hpp's strides): median stride, median duty
//                   factor, median swing clearance, mean stance pieces per stride; and the share of its stance
//                   time each servo (hip1, hip2, knee) spent at its torque limit (stance_limited_share).
// The window starts no earlier than the drop; NaN where a figure cannot be had (no stride, no energy column, no
// mass, no displacement).
#pragma once

#include <string>

#include "analysis/gait_analysis.hpp"
#include "analysis/telemetry.hpp"

namespace neuroloco::analysis {

// What the cost of transport needs of a run: the robot's mass (NaN when unknown: no cost of transport) and gravity.
struct RunBody {
  double mass_kg = kNaN;
  double gravity = 9.81;  // m/s^2, the plant's default when the scenario does not say
};

// The share of leg's stance time in the ticks (a, b] that each of its servos (hip1, hip2, knee) spent at its
// torque limit: the sum of the L_limited<j> increments over the ticks flagged in contact, over their time. NaN
// without the columns (telemetry of an older run) or without a stance tick.
std::array<double, 3> stance_limited_share(const Telemetry& tel, int leg, std::size_t a, std::size_t b);

Locomotion analyze_locomotion(const Telemetry& tel, const GaitSummary& gait, double window_s, const RunBody& body);

// From a run directory's scenario.yaml: the total mass of the robot its `robot` URDF describes (every link's
// inertial mass; NaN when the file, the key or the URDF is missing or unreadable) and its plant.gravity.
RunBody read_run_body(const std::string& scenario_yaml);

}  // namespace neuroloco::analysis
