// The analysis's part of summary.json, its merge into an existing summary (keeping keys it does not own, such as
// the orchestrator's "timing"), the per-stride tables the figures read, and a short human summary.
//
// Layout (NaN figures print as null; legs always RF, RH, LF, LH; phases in cycles, angles in rad):
//   gait: {relative_phase: {RH: {mean, std, n}, LF: .., LH: ..}, converged, convergence_time_s (after the drop),
//          convergence_window: {start_s, end_s}, first_stable_window_end_s, name, nearest: {name, distance},
//          distance: {trot, pace, bound, pronk, lateral_sequence_walk, diagonal_sequence_walk},
//          stride_s: {RF..}, duty_factor: {RF..}, swing_clearance_m: {RF..}, stance_pieces_per_stride: {RF..},
//          strides_in_window: {RF..}, contact_flickers_ignored: {RF..},
//          phase_differences: {LF_RF, LH_RH, RH_after_RF, LH_after_LF}, checks: {stable, converged_in_time,
//          lf_rf_alternate, lh_rh_alternate, rh_follows_rf, lh_follows_lf, duty_factor_ok, swing_clearance_ok,
//          speed_ok, no_fall, all}}
//   motion: {distance_m, speed_last5_mps, speed_window_s}
//   locomotion: {window: {start_s, end_s}, speed_mps, heading_change_rad, lateral_drift_m, displacement_m, energy_j,
//                mass_kg, cost_of_transport, strides: {RF..}, stride_s: {RF..}, duty_factor: {RF..},
//                swing_clearance_m: {RF..}, stance_pieces_per_stride: {RF..}, energy_leg_j: {RF..},
//                torque_limited_stance: {RF: {hip1, hip2, knee}, ..}}
//               (locomotion_analysis.hpp: over the last locomotion_window_s)
//   stability: {max_abs_roll, max_abs_pitch, min_z_m, fell, fall_time_s, fall_cause}
//   learning: {gamma_mean: {RF..}, gamma_min: {..}, gamma_max: {..}  (final window),
//              running: {gamma_mean, gamma_min, gamma_max}  (whole running phase)}
//   faults: [{process, kill_t, lost_t, detection_ms, restart_t, rejoin_t, recovery_s, recovered, fell}]
//           (fault_analysis.hpp; [] for a run without faults)
//   obstacle: {box: {near_x, far_x, height_m, width_m}, target_x, crossed, went_around, cross_t,
//              cross_after_drop_s, x_max, fell,
//              stages: [{name, start_s, end_s, reached, dx_m, roll_mean, roll_std, roll_max_abs, pitch_mean,
//                        pitch_std, pitch_max_abs, yaw_max_abs, z_min, z_max,
//                        torque_limited_stance: {RF: {hip1, hip2, knee}, ..}}]}
//             (obstacle_analysis.hpp; null for a run without a box)
//   analysis: {drop_s, end_s, dt_s, ignored_trailing_lines, options: {every AnalysisOptions value}}
#pragma once

#include <array>
#include <iosfwd>
#include <string>

#include "analysis/gait_analysis.hpp"
#include "analysis/json.hpp"

namespace neuroloco::analysis {

// The top-level keys of summary.json that the analysis writes (and replaces whole on a merge).
inline constexpr std::array<const char*, 8> kAnalysisSummaryKeys = {
    "gait", "motion", "locomotion", "stability", "learning", "faults", "obstacle", "analysis"};

// The sections above as one JSON object.
Json summary_to_json(const GaitSummary& s);
// The same as text (pretty-printed).
std::string summary_json_text(const GaitSummary& s);
// `existing` (the text of a summary.json, may be empty) with the analysis keys replaced or appended and every other
// top-level key kept in its place. Throws JsonError if `existing` is not empty and not a JSON object.
std::string merge_summary_json(const std::string& existing, const GaitSummary& s);

// gait_phases.csv: one row per complete RF stride:
//   t_rf_onset,rf_stride_s,RH,LF,LH,RH_onsets,LF_onsets,LH_onsets  (phase of the first onset in that stride; empty
//   when the leg had no onset in it)
void write_phase_series_csv(std::ostream& out, const GaitSummary& s);
// stance.csv: the debounced stance intervals: leg,start_s,end_s,step_onset (1 when the piece starts a step)
void write_stance_csv(std::ostream& out, const GaitSummary& s);

// A few lines for a terminal.
std::string human_summary(const GaitSummary& s);

}  // namespace neuroloco::analysis
