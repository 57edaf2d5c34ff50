#include "analysis/locomotion_analysis.hpp"

#include <cmath>
#include <filesystem>

#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

namespace neuroloco::analysis {

namespace {

// The change of an angle from a to b along its samples, unwrapped (each tick-to-tick step taken in (-pi, pi]).
double unwrapped_change(const std::vector<double>& a, std::size_t from, std::size_t to) {
  double sum = 0;
  for (std::size_t i = from + 1; i <= to; ++i) sum += wrap_pi(a[i] - a[i - 1]);
  return sum;
}

}  // namespace

std::array<double, 3> stance_limited_share(const Telemetry& tel, int leg, std::size_t a, std::size_t b) {
  std::array<double, 3> out{kNaN, kNaN, kNaN};
  const auto& contact = tel.legs[static_cast<std::size_t>(leg)].contact;
  std::array<const std::vector<double>*, 3> col{};
  for (std::size_t j = 0; j < 3; ++j) {
    const auto it = tel.extra.find(leg_column(leg, "limited" + std::to_string(j + 1)));
    if (it == tel.extra.end() || it->second.size() != tel.size()) return out;
    col[j] = &it->second;
  }
  double stance_s = 0;
  std::array<double, 3> limited{};
  for (std::size_t i = a + 1; i <= b && i < tel.size(); ++i) {
    if (!(contact[i] > 0.5)) continue;
    stance_s += tel.t[i] - tel.t[i - 1];
    for (std::size_t j = 0; j < 3; ++j) limited[j] += (*col[j])[i] - (*col[j])[i - 1];
  }
  if (stance_s > 0)
    for (std::size_t j = 0; j < 3; ++j) out[j] = limited[j] / stance_s;
  return out;
}

Locomotion analyze_locomotion(const Telemetry& tel, const GaitSummary& gait, double window_s, const RunBody& body) {
  Locomotion out;
  out.mass_kg = body.mass_kg;
  if (!gait.has_drop || tel.size() == 0) return out;
  std::size_t i1 = tel.size() - 1;
  while (i1 > 0 && !tel.running[i1]) --i1;
  std::size_t a = i1;
  while (a > 0 && tel.running[a - 1] && tel.t[a - 1] >= tel.t[i1] - window_s - 1e-9) --a;
  out.start_s = tel.t[a];
  out.end_s = tel.t[i1];
  const double dt = out.end_s - out.start_s;
  if (dt > 0) out.speed_mps = (tel.x[i1] - tel.x[a]) / dt;
  out.heading_change_rad = unwrapped_change(tel.yaw, a, i1);
  out.lateral_drift_m = tel.y[i1] - tel.y[a];
  out.displacement_m = std::hypot(tel.x[i1] - tel.x[a], tel.y[i1] - tel.y[a]);

  double energy = 0;
  bool have_energy = true;
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    LegLocomotion& lg = out.legs[l];
    std::vector<double> stride, duty, clearance;
    double pieces = 0;
    for (const Stride& s : gait.legs[l].strides) {
      if (s.onset_s < out.start_s - 1e-9 || s.next_onset_s > out.end_s + 1e-9) continue;
      stride.push_back(s.period_s);
      duty.push_back(s.duty_factor);
      clearance.push_back(s.swing_clearance_m);
      pieces += s.stance_pieces;
    }
    lg.strides = static_cast<int>(stride.size());
    lg.stride_s = finite_median(stride);
    lg.duty_factor = finite_median(duty);
    lg.swing_clearance_m = finite_median(clearance);
    if (lg.strides > 0) lg.stance_pieces_per_stride = pieces / lg.strides;
    lg.limited_stance = stance_limited_share(tel, leg, a, i1);
    const auto col = tel.extra.find(leg_column(leg, "energy"));
    if (col != tel.extra.end() && col->second.size() == tel.size()) {
      lg.energy_j = col->second[i1] - col->second[a];
      energy += lg.energy_j;
    } else {
      have_energy = false;
    }
  }
  if (have_energy) out.energy_j = energy;
  const double weight = body.mass_kg * body.gravity;
  if (have_energy && std::isfinite(weight) && weight > 0 && out.displacement_m > 0)
    out.cost_of_transport = energy / (weight * out.displacement_m);
  return out;
}

RunBody read_run_body(const std::string& scenario_yaml) {
  namespace fs = std::filesystem;
  RunBody body;
  if (!fs::is_regular_file(scenario_yaml)) return body;
  try {
    const YAML::Node root = YAML::LoadFile(scenario_yaml);
    if (!root.IsMap()) return body;
    if (root["plant"] && root["plant"]["gravity"]) body.gravity = root["plant"]["gravity"].as<double>();
    if (!root["robot"]) return body;
    const std::string urdf = root["robot"].as<std::string>();
    if (!fs::is_regular_file(urdf)) return body;
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf);
    if (!model) return body;
    double m = 0;
    for (const auto& [name, link] : model->links_)
      if (link && link->inertial) m += link->inertial->mass;
    if (m > 0) body.mass_kg = m;
  } catch (const YAML::Exception&) {
  }
  return body;
}

}  // namespace neuroloco::analysis
