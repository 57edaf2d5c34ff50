#include "analysis/summary_json.hpp"

#include "analysis/fault_analysis.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <variant>

namespace neuroloco::analysis {

namespace {

template <class F>
Json per_leg(F value) {
  Json o = Json::object();
  for (int leg = 0; leg < kLegs; ++leg) o.set(kLegNames[static_cast<std::size_t>(leg)], value(static_cast<std::size_t>(leg)));
  return o;
}

// Each servo's share of a leg's stance time at its torque limit: {hip1, hip2, knee}.
Json joint_shares(const std::array<double, 3>& v) {
  Json o = Json::object();
  o.set("hip1", v[0]);
  o.set("hip2", v[1]);
  o.set("knee", v[2]);
  return o;
}

Json gamma_section(const std::array<GammaStats, kLegs>& g) {
  Json o = Json::object();
  o.set("gamma_mean", per_leg([&](std::size_t l) { return Json(g[l].mean); }));
  o.set("gamma_min", per_leg([&](std::size_t l) { return Json(g[l].min); }));
  o.set("gamma_max", per_leg([&](std::size_t l) { return Json(g[l].max); }));
  return o;
}

Json options_json(const AnalysisOptions& o) {
  Json j = Json::object();
  for (const auto& p : analysis_param_table().params()) {
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(o.*member)>;
          if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>)
            j.set(p.key, Json(o.*member));
          else
            j.set(p.key, Json(static_cast<double>(o.*member)));
        },
        p.field);
  }
  return j;
}

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// " RF 12/3 ..." per leg, for the text summary: the stance shares (%) of knee and hip2 at their torque limit.
std::string limited_text(const std::array<std::array<double, 3>, kLegs>& v) {
  std::string o;
  for (std::size_t l = 0; l < static_cast<std::size_t>(kLegs); ++l)
    o += std::string(" ") + kLegNames[l] + " " + fmt(v[l][2] * 100, "%.0f") + "/" + fmt(v[l][1] * 100, "%.0f");
  return o;
}

std::string csv_num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

}  // namespace

Json summary_to_json(const GaitSummary& s) {
  Json root = Json::object();

  Json gait = Json::object();
  Json rel = Json::object();
  for (std::size_t j = 0; j < 3; ++j) {
    Json p = Json::object();
    p.set("mean", s.relative_phase[j].mean);
    p.set("std", s.relative_phase[j].std);
    p.set("n", s.relative_phase[j].n);
    rel.set(kLegNames[static_cast<std::size_t>(kPhaseLegs[j])], p);
  }
  gait.set("relative_phase", rel);
  gait.set("converged", s.convergence.converged);
  gait.set("convergence_time_s", s.convergence.time_after_drop_s);
  Json win = Json::object();
  win.set("start_s", s.convergence.window_start_s);
  win.set("end_s", s.convergence.window_end_s);
  gait.set("convergence_window", win);
  gait.set("first_stable_window_end_s", s.convergence.first_stable_window_end_s);
  gait.set("name", to_string(s.gait.name));
  Json nearest = Json::object();
  nearest.set("name", std::isfinite(s.gait.distance) ? Json(to_string(s.gait.nearest)) : Json());
  nearest.set("distance", s.gait.distance);
  gait.set("nearest", nearest);
  Json distance = Json::object();
  for (std::size_t i = 0; i < gait_patterns().size(); ++i)
    distance.set(to_string(gait_patterns()[i].name), s.gait.distances[i]);
  gait.set("distance", distance);
  gait.set("stride_s", per_leg([&](std::size_t l) { return Json(s.legs[l].stride_s); }));
  gait.set("duty_factor", per_leg([&](std::size_t l) { return Json(s.legs[l].duty_factor); }));
  gait.set("swing_clearance_m", per_leg([&](std::size_t l) { return Json(s.legs[l].swing_clearance_m); }));
  gait.set("stance_pieces_per_stride", per_leg([&](std::size_t l) { return Json(s.legs[l].stance_pieces_per_stride); }));
  gait.set("strides_in_window", per_leg([&](std::size_t l) { return Json(s.legs[l].strides_in_window); }));
  gait.set("contact_flickers_ignored", per_leg([&](std::size_t l) { return Json(s.legs[l].flickers_ignored); }));
  Json diff = Json::object();
  diff.set("LF_RF", s.checks.lf_rf);
  diff.set("LH_RH", s.checks.lh_rh);
  diff.set("RH_after_RF", s.checks.rh_lag);
  diff.set("LH_after_LF", s.checks.lh_lag);
  gait.set("phase_differences", diff);
  Json ck = Json::object();
  const GaitChecks& c = s.checks;
  ck.set("stable", c.stable);
  ck.set("converged_in_time", c.converged_in_time);
  ck.set("lf_rf_alternate", c.lf_rf_alternate);
  ck.set("lh_rh_alternate", c.lh_rh_alternate);
  ck.set("rh_follows_rf", c.rh_follows_rf);
  ck.set("lh_follows_lf", c.lh_follows_lf);
  ck.set("duty_factor_ok", c.duty_factor_ok);
  ck.set("swing_clearance_ok", c.swing_clearance_ok);
  ck.set("speed_ok", c.speed_ok);
  ck.set("no_fall", c.no_fall);
  ck.set("all", c.all);
  gait.set("checks", ck);
  root.set("gait", gait);

  Json motion = Json::object();
  motion.set("distance_m", s.motion.distance_m);
  motion.set("speed_last5_mps", s.motion.speed_mps);
  motion.set("speed_window_s", s.motion.speed_window_s);
  root.set("motion", motion);

  const Locomotion& lo = s.locomotion;
  Json loco = Json::object();
  Json lw = Json::object();
  lw.set("start_s", lo.start_s);
  lw.set("end_s", lo.end_s);
  loco.set("window", lw);
  loco.set("speed_mps", lo.speed_mps);
  loco.set("heading_change_rad", lo.heading_change_rad);
  loco.set("lateral_drift_m", lo.lateral_drift_m);
  loco.set("displacement_m", lo.displacement_m);
  loco.set("energy_j", lo.energy_j);
  loco.set("mass_kg", lo.mass_kg);
  loco.set("cost_of_transport", lo.cost_of_transport);
  loco.set("strides", per_leg([&](std::size_t l) { return Json(lo.legs[l].strides); }));
  loco.set("stride_s", per_leg([&](std::size_t l) { return Json(lo.legs[l].stride_s); }));
  loco.set("duty_factor", per_leg([&](std::size_t l) { return Json(lo.legs[l].duty_factor); }));
  loco.set("swing_clearance_m", per_leg([&](std::size_t l) { return Json(lo.legs[l].swing_clearance_m); }));
  loco.set("stance_pieces_per_stride", per_leg([&](std::size_t l) { return Json(lo.legs[l].stance_pieces_per_stride); }));
  loco.set("energy_leg_j", per_leg([&](std::size_t l) { return Json(lo.legs[l].energy_j); }));
  loco.set("torque_limited_stance", per_leg([&](std::size_t l) { return joint_shares(lo.legs[l].limited_stance); }));
  root.set("locomotion", loco);

  Json stab = Json::object();
  stab.set("max_abs_roll", s.stability.max_abs_roll);
  stab.set("max_abs_pitch", s.stability.max_abs_pitch);
  stab.set("min_z_m", s.stability.min_z);
  stab.set("fell", s.stability.fell);
  stab.set("fall_time_s", s.stability.fall_time_s);
  stab.set("fall_cause", s.stability.fell ? Json(s.stability.fall_cause) : Json());
  root.set("stability", stab);

  Json learning = gamma_section(s.learning.final_window);
  learning.set("running", gamma_section(s.learning.running));
  root.set("learning", learning);

  Json faults = Json::array();
  for (const FaultResult& f : s.faults) {
    Json j = Json::object();
    j.set("process", f.process);
    j.set("kill_t", f.kill_t);
    j.set("lost_t", f.lost_t);
    j.set("detection_ms", f.detection_ms);
    j.set("restart_t", f.restart_t);
    j.set("rejoin_t", f.rejoin_t);
    j.set("recovery_s", f.recovery_s);
    j.set("recovered", f.recovered);
    j.set("fell", f.fell);
    faults.push_back(j);
  }
  root.set("faults", faults);

  if (s.obstacle.present) {
    const ObstacleResult& ob = s.obstacle;
    Json j = Json::object();
    Json box = Json::object();
    box.set("near_x", ob.box.near_x);
    box.set("far_x", ob.box.far_x);
    box.set("height_m", ob.box.height);
    box.set("width_m", 2 * ob.box.half_width);
    j.set("box", box);
    j.set("target_x", ob.target_x);
    j.set("crossed", ob.crossed);
    j.set("went_around", ob.went_around);
    j.set("cross_t", ob.cross_t);
    j.set("cross_after_drop_s", ob.cross_after_drop_s);
    j.set("x_max", ob.x_max);
    j.set("fell", ob.fell);
    Json stages = Json::array();
    for (const ObstacleStage& st : ob.stages) {
      Json g = Json::object();
      g.set("name", st.name);
      g.set("start_s", st.start_s);
      g.set("end_s", st.end_s);
      g.set("reached", st.reached);
      g.set("dx_m", st.dx_m);
      g.set("roll_mean", st.roll_mean);
      g.set("roll_std", st.roll_std);
      g.set("roll_max_abs", st.roll_max_abs);
      g.set("pitch_mean", st.pitch_mean);
      g.set("pitch_std", st.pitch_std);
      g.set("pitch_max_abs", st.pitch_max_abs);
      g.set("yaw_max_abs", st.yaw_max_abs);
      g.set("z_min", st.z_min);
      g.set("z_max", st.z_max);
      g.set("torque_limited_stance", per_leg([&](std::size_t l) { return joint_shares(st.limited_stance[l]); }));
      stages.push_back(g);
    }
    j.set("stages", stages);
    root.set("obstacle", j);
  } else {
    root.set("obstacle", Json());
  }

  Json an = Json::object();
  an.set("drop_s", s.drop_s);
  an.set("end_s", s.end_s);
  an.set("dt_s", s.dt_s);
  an.set("ignored_trailing_lines", static_cast<unsigned long>(s.ignored_trailing_lines));
  an.set("options", options_json(s.options));
  root.set("analysis", an);
  return root;
}

std::string summary_json_text(const GaitSummary& s) { return summary_to_json(s).dump(2); }

std::string merge_summary_json(const std::string& existing, const GaitSummary& s) {
  bool blank = true;
  for (char c : existing) blank = blank && (c == ' ' || c == '\n' || c == '\r' || c == '\t');
  Json root = blank ? Json::object() : Json::parse(existing);
  if (!root.is_object()) throw JsonError("JSON: summary is not an object");
  const Json ours = summary_to_json(s);
  for (const auto& [key, value] : ours.members()) root.set(key, value);
  return root.dump(2);
}

void write_phase_series_csv(std::ostream& out, const GaitSummary& s) {
  out << "t_rf_onset,rf_stride_s,RH,LF,LH,RH_onsets,LF_onsets,LH_onsets\n";
  for (const auto& r : s.phase_series) {
    out << csv_num(r.t_rf_onset) << ',' << csv_num(r.rf_stride_s);
    for (double p : r.phase) out << ',' << csv_num(p);
    for (int k : r.onsets) out << ',' << k;
    out << '\n';
  }
}

void write_stance_csv(std::ostream& out, const GaitSummary& s) {
  out << "leg,start_s,end_s,step_onset\n";
  for (int leg = 0; leg < kLegs; ++leg)
    for (const auto& p : s.legs[static_cast<std::size_t>(leg)].stance)
      out << kLegNames[static_cast<std::size_t>(leg)] << ',' << csv_num(p.start_s) << ',' << csv_num(p.end_s) << ','
          << (p.step_onset ? 1 : 0) << '\n';
}

std::string human_summary(const GaitSummary& s) {
  std::string o;
  if (!s.has_drop) return "no tick in the running phase: nothing to analyse\n";
  const double w = s.options.window_s;
  o += "running " + fmt(s.drop_s, "%.2f") + " - " + fmt(s.end_s, "%.2f") + " s (drop at " + fmt(s.drop_s, "%.2f") +
       " s), final window " + fmt(w, "%.1f") + " s\n";
  if (s.ignored_trailing_lines) o += "ignored a truncated last line of the telemetry\n";
  o += "gait: " + std::string(to_string(s.gait.name));
  if (s.convergence.converged)
    o += ", converged " + fmt(s.convergence.time_after_drop_s, "%.2f") + " s after the drop (window " +
         fmt(s.convergence.window_start_s, "%.2f") + "-" + fmt(s.convergence.window_end_s, "%.2f") + " s)";
  else
    o += ", not converged";
  if (std::isfinite(s.gait.distance))
    o += "; nearest " + std::string(to_string(s.gait.nearest)) + " at " + fmt(s.gait.distance) + " cycle";
  o += "\n  relative phase to RF (final window):";
  for (std::size_t j = 0; j < 3; ++j)
    o += std::string("  ") + kLegNames[static_cast<std::size_t>(kPhaseLegs[j])] + " " + fmt(s.relative_phase[j].mean) +
         " +- " + fmt(s.relative_phase[j].std) + " (n " + std::to_string(s.relative_phase[j].n) + ")";
  o += "\n  leg  stride_s  duty  clearance_mm  pieces/stride  strides  flickers  gamma mean [min, max]\n";
  for (std::size_t l = 0; l < kLegs; ++l) {
    const LegGait& g = s.legs[l];
    const GammaStats& ga = s.learning.final_window[l];
    char line[256];
    std::snprintf(line, sizeof line, "  %-3s  %8s  %4s  %12s  %13s  %7d  %8d  %s [%s, %s]\n", kLegNames[l],
                  fmt(g.stride_s).c_str(), fmt(g.duty_factor, "%.2f").c_str(),
                  fmt(g.swing_clearance_m * 1000, "%.1f").c_str(), fmt(g.stance_pieces_per_stride, "%.2f").c_str(),
                  g.strides_in_window, g.flickers_ignored, fmt(ga.mean).c_str(), fmt(ga.min).c_str(),
                  fmt(ga.max).c_str());
    o += line;
  }
  o += "motion: " + fmt(s.motion.distance_m) + " m since the drop, " + fmt(s.motion.speed_mps) + " m/s over the last " +
       fmt(s.motion.speed_window_s, "%.1f") + " s\n";
  const Locomotion& lo = s.locomotion;
  o += "locomotion over " + fmt(lo.start_s, "%.1f") + "-" + fmt(lo.end_s, "%.1f") + " s: " + fmt(lo.speed_mps) +
       " m/s, heading change " + fmt(lo.heading_change_rad, "%.2f") + " rad, cost of transport " +
       fmt(lo.cost_of_transport, "%.2f") + "; per leg (RF RH LF LH) duty";
  for (const LegLocomotion& l : lo.legs) o += " " + fmt(l.duty_factor, "%.2f");
  o += ", clearance mm";
  for (const LegLocomotion& l : lo.legs) o += " " + fmt(l.swing_clearance_m * 1000, "%.0f");
  o += ", pieces/stride";
  for (const LegLocomotion& l : lo.legs) o += " " + fmt(l.stance_pieces_per_stride, "%.1f");
  std::array<std::array<double, 3>, kLegs> lim{};
  for (std::size_t l = 0; l < static_cast<std::size_t>(kLegs); ++l) lim[l] = lo.legs[l].limited_stance;
  o += ", stance at the torque limit, knee/hip2 %:" + limited_text(lim);
  o += "\n";
  o += "stability: max |roll| " + fmt(s.stability.max_abs_roll) + " rad, max |pitch| " +
       fmt(s.stability.max_abs_pitch) + " rad, " +
       (s.stability.fell ? "FELL at " + fmt(s.stability.fall_time_s, "%.2f") + " s (" + s.stability.fall_cause + ")"
                         : std::string("no fall")) +
       "\n";
  const GaitChecks& c = s.checks;
  auto yn = [](bool b) { return b ? "yes" : "NO"; };
  o += std::string("the paper's requirements (Experiment 1): ") + (c.all ? "all pass" : "not all pass") + " (stable " + yn(c.stable) +
       ", in time " + yn(c.converged_in_time) + ", LF-RF alternate " + yn(c.lf_rf_alternate) + ", LH-RH alternate " +
       yn(c.lh_rh_alternate) + ", RH follows RF " + yn(c.rh_follows_rf) + ", LH follows LF " + yn(c.lh_follows_lf) +
       ", duty " + yn(c.duty_factor_ok) + ", clearance " + yn(c.swing_clearance_ok) + ", speed " + yn(c.speed_ok) +
       ", no fall " + yn(c.no_fall) + ")\n";
  for (const FaultResult& f : s.faults)
    o += "fault: " + f.process + " killed at " + fmt(f.kill_t, "%.2f") + " s, seen lost after " +
         fmt(f.detection_ms, "%.0f") + " ms, rejoined at " + fmt(f.rejoin_t, "%.2f") + " s, " +
         (f.recovered ? "stable again " + fmt(f.recovery_s, "%.2f") + " s after the rejoin" : std::string("not stable again")) +
         (f.fell ? ", FELL" : ", no fall") + "\n";
  if (s.obstacle.present) {
    const ObstacleResult& ob = s.obstacle;
    o += "obstacle: " + fmt(ob.box.height * 1000, "%.0f") + " mm box at x " + fmt(ob.box.near_x, "%.2f") + "-" +
         fmt(ob.box.far_x, "%.2f") + " m: " +
         (ob.crossed ? "CROSSED " + fmt(ob.cross_after_drop_s, "%.1f") + " s after the drop"
                     : std::string(ob.went_around ? "WENT AROUND it" : "not crossed") + " (furthest x " +
                           fmt(ob.x_max, "%.2f") + " m, target " + fmt(ob.target_x, "%.2f") + ")") +
         "; stages:";
    for (const ObstacleStage& st : ob.stages)
      o += " " + st.name + (st.reached ? "" : " (unfinished)") + " " + fmt(st.end_s - st.start_s, "%.1f") +
           " s, max |pitch| " + fmt(st.pitch_max_abs, "%.2f") + ", stance at the torque limit, knee/hip2 %:" +
           limited_text(st.limited_stance) + ";";
    o += "\n";
  }
  return o;
}

}  // namespace neuroloco::analysis
