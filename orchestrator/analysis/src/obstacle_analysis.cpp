#include "analysis/obstacle_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "analysis/locomotion_analysis.hpp"

namespace neuroloco::analysis {
namespace {

struct Moments {
  double n = 0, sum = 0, sum2 = 0, max_abs = 0;
  void add(double v) {
    n += 1;
    sum += v;
    sum2 += v * v;
    max_abs = std::max(max_abs, std::abs(v));
  }
  double mean() const { return n > 0 ? sum / n : kNaN; }
  double std() const { return n > 0 ? std::sqrt(std::max(0.0, sum2 / n - mean() * mean())) : kNaN; }
  double max() const { return n > 0 ? max_abs : kNaN; }
};

// The figures of the ticks [a, b] (indices, inclusive).
ObstacleStage stage_of(const Telemetry& tel, const std::string& name, std::size_t a, std::size_t b, bool reached) {
  ObstacleStage st;
  st.name = name;
  st.start_s = tel.t[a];
  st.end_s = tel.t[b];
  st.reached = reached;
  st.dx_m = tel.x[b] - tel.x[a];
  Moments roll, pitch;
  double yaw = 0, z_min = tel.z[a], z_max = tel.z[a];
  for (std::size_t i = a; i <= b; ++i) {
    double r = 0, p = 0;
    canonical_roll_pitch(tel.roll[i], tel.pitch[i], r, p);
    roll.add(r);
    pitch.add(p);
    yaw = std::max(yaw, std::abs(std::remainder(tel.yaw[i], 2 * M_PI)));
    z_min = std::min(z_min, tel.z[i]);
    z_max = std::max(z_max, tel.z[i]);
  }
  st.roll_mean = roll.mean();
  st.roll_std = roll.std();
  st.roll_max_abs = roll.max();
  st.pitch_mean = pitch.mean();
  st.pitch_std = pitch.std();
  st.pitch_max_abs = pitch.max();
  st.yaw_max_abs = yaw;
  st.z_min = z_min;
  st.z_max = z_max;
  for (int leg = 0; leg < kLegs; ++leg) st.limited_stance[static_cast<std::size_t>(leg)] = stance_limited_share(tel, leg, a, b);
  return st;
}

}  // namespace

ObstacleResult analyze_obstacle(const Telemetry& tel, const GaitSummary& gait, const ObstacleBox& box) {
  ObstacleResult r;
  r.present = true;
  r.box = box;
  const AnalysisOptions& o = gait.options;
  r.target_x = box.far_x + o.obstacle_cross_margin_m;
  r.fell = gait.stability.fell;
  if (!gait.has_drop) return r;
  std::size_t first = 0;
  while (first < tel.size() && !tel.running[first]) ++first;
  // The stages end at the run's last tick, or at the fall: what the robot does lying down is not a stage.
  std::size_t last = tel.size() - 1;
  if (gait.stability.fell)
    while (last > first && tel.t[last] > gait.stability.fall_time_s) --last;
  r.x_max = *std::max_element(tel.x.begin() + static_cast<std::ptrdiff_t>(first), tel.x.end());
  std::size_t until = last;  // the ticks that count for went_around: up to the crossing, else to the end
  for (std::size_t i = first; i < tel.size(); ++i)
    if (tel.x[i] >= r.target_x) {
      r.cross_t = tel.t[i];
      r.cross_after_drop_s = tel.t[i] - gait.drop_s;
      until = i;
      break;
    }
  for (std::size_t i = first; i <= until; ++i)
    if (tel.x[i] >= box.near_x && tel.x[i] <= box.far_x && std::abs(tel.y[i]) > box.half_width) r.went_around = true;
  r.crossed = std::isfinite(r.cross_t) && r.cross_after_drop_s <= o.obstacle_max_time_s && !r.went_around &&
              !(gait.stability.fell && gait.stability.fall_time_s <= r.cross_t);

  // The stages' end conditions, in order; each stage starts where the one before it ended.
  const double dx = o.obstacle_hip_dx_m;
  const struct {
    const char* name;
    double x_end;  // the stage ends at the first tick with x >= x_end
  } stages[] = {{"approach", box.near_x - dx}, {"climb", box.near_x + dx}, {"cross", r.target_x}};
  std::size_t a = first;
  for (const auto& s : stages) {
    if (a > last) break;
    std::size_t b = a;
    while (b < last && tel.x[b] < s.x_end) ++b;
    const bool reached = tel.x[b] >= s.x_end;
    r.stages.push_back(stage_of(tel, s.name, a, b, reached));
    if (!reached) break;
    a = b;  // the boundary tick ends one stage and starts the next
  }
  return r;
}

bool read_obstacle_box(const std::string& scenario_yaml, ObstacleBox& box) {
  if (!std::filesystem::exists(scenario_yaml)) return false;
  YAML::Node root;
  try {
    root = YAML::LoadFile(scenario_yaml);
  } catch (const YAML::Exception& e) {
    throw TelemetryError(scenario_yaml + ": " + e.what());
  }
  const YAML::Node ob = root.IsMap() && root["terrain"] ? root["terrain"]["obstacle"] : YAML::Node();
  if (!ob || !ob.IsMap() || !ob["enabled"]) return false;
  try {
    if (!ob["enabled"].as<bool>()) return false;
    // scenario.yaml of a run directory is the resolved scenario: every key is there.
    const double near = ob["distance"].as<double>(), depth = ob["depth"].as<double>();
    box = ObstacleBox{near, near + depth, ob["height"].as<double>(),
                      ob["width"] ? ob["width"].as<double>() / 2 : kNaN};
  } catch (const YAML::Exception& e) {
    throw TelemetryError(scenario_yaml + ": terrain.obstacle: " + e.what());
  }
  return true;
}

}  // namespace neuroloco::analysis
