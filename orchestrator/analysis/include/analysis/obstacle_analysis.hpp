// The obstacle experiment (the paper's Experiment 2): did the robot get over the box, and how did roll, pitch and
// displacement go stage by stage. Computed from telemetry (trunk x, z, roll, pitch, yaw) and the box of the
// run's scenario (terrain.obstacle: distance = x of its near face, depth, height).
//
// Stages, over the running phase, by where the trunk is (hip_dx = obstacle_hip_dx_m, the hips' x offset from
// the trunk origin; the robot faces +x):
//   approach: from the drop until the fore hips reach the near face (x + hip_dx >= near);
//   climb:    until the hind hips pass the near face (x - hip_dx >= near): every leg has had to get up;
//   cross:    until the trunk origin is obstacle_cross_margin_m past the far face (x >= far + margin).
// A stage that is never finished ends at the run's end (or the fall) with reached = false; a stage that is never
// begun is absent. crossed: the cross stage was finished, within obstacle_max_time_s of the drop, without a fall,
// and over the box: went_around is set when the trunk origin was beside the box (|y| > its half width) at some
// tick while its x was within the box's extent (a robot that turned can walk round a box of finite width).
// Per stage: duration, x displacement, mean/std/max |.| of roll and pitch (rad), max |yaw| (rad: how far the robot
// turned away from the box), lowest and highest trunk z (m).
#pragma once

#include <string>
#include <vector>

#include "analysis/gait_analysis.hpp"
#include "analysis/telemetry.hpp"

namespace neuroloco::analysis {

ObstacleResult analyze_obstacle(const Telemetry& tel, const GaitSummary& gait, const ObstacleBox& box);

// The box of a run directory's scenario.yaml (terrain.obstacle); present = false when the file, the key or
// `enabled` is missing or false. Throws TelemetryError on a file that is not YAML.
bool read_obstacle_box(const std::string& scenario_yaml, ObstacleBox& box);

}  // namespace neuroloco::analysis
