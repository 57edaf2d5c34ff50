// Gait analysis of one run: what the paper measures and the requirements of its Experiment 1, computed from telemetry alone
// (no DDS, no simulator). Definitions and thresholds: docs/analysis.md; every threshold is a named option below
// with its default, range and meaning declared once in analysis_param_table() (section "analysis").
//
// Pipeline (all over the running phase, i.e. from the drop = the first tick with phase == running):
//  1. Contact per leg: L_contact (or L_grf > grf_fraction * max L_grf), debounced in time: a state (stance or
//     swing) that lasts less than debounce_s is a flicker: it takes its neighbours' value (shortest flickers
//     first), so it neither starts nor ends a stance; a bounce at touchdown keeps the first touch as the onset.
//     Flickers are counted per leg and reported.
//  2. Stance pieces: the debounced stance intervals. A piece starts a STEP (a stance onset) when the swing before
//     it lasted at least min_swing_s (or the leg was in the air at the drop); a shorter lift-off splits the stance
//     into pieces without starting a step. A STRIDE runs from one stance onset of the leg to its next.
//  3. Per stride: period, duty factor (time in stance / period), stance pieces, swing clearance (max L_foot_height over
//     the swing that ends the stride). Per leg over the final window (the last window_s of the run): median
//     stride, median duty factor, median clearance, mean stance pieces per stride, over the complete strides.
//  4. Relative phase of leg L to RF, one sample per onset of L: (onset_L - previous RF onset) / (the RF stride
//     containing onset_L), in cycles, in [0, 1). Circular mean and circular standard deviation
//     (sqrt(-2 ln R) / 2 pi, R = mean resultant length) over a window, per leg.
//  5. A window [t - window_s, t] (t at any tick with t - window_s >= the drop) is STABLE when each of RH, LF, LH has
//     at least min_phase_samples samples in it and a circular std <= max_phase_std. The gait has CONVERGED when
//     the final window is stable; it converged at the end of the first window from which every later window is
//     stable too (settled for good; a transient stable gait that later breaks up does not count, but is reported
//     as first_stable_window_end_s).
//  6. Gait name from the final window's mean phases: the named pattern (trot, pace, bound, pronk, lateral or
//     diagonal sequence walk) whose every relative phase is within gait_match_tol cycle; irregular otherwise or
//     when not converged.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "analysis/telemetry.hpp"
#include "common/gait_patterns.hpp"
#include "common/params.hpp"

namespace neuroloco::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct AnalysisOptions {
  // Contact
  std::string contact_source;  // "flag": L_contact; "grf": stance while L_grf > grf_fraction * max(L_grf)
  double grf_fraction;         // share of the leg's max GRF over the running phase that counts as stance (lab: 0.1)
  double debounce_s;           // a contact state lasting less than this (s) is a flicker, not a change
  double min_swing_s;          // a lift-off shorter than this (s) splits a stance but does not start a step
  // Relative phases and convergence
  double window_s;             // length of the convergence window and of the "final window" (s)
  double max_phase_std;        // a window is stable when every relative phase's circular std is at most this (cycle)
  int min_phase_samples;       // ... and each leg has at least this many phase samples in it
  double gait_match_tol;       // max circular distance of each relative phase to a named pattern (cycle)
  // The paper's requirements of Experiment 1
  double alternation_tol;      // LF-RF and LH-RH within this of 0.5 (cycle)
  double hind_lag_min;         // each hind leg's stance onset follows its ipsilateral fore's by at least (cycle)
  double hind_lag_max;         // ... and at most this (cycle)
  double max_convergence_s;    // converged within this time after the drop (s)
  double max_duty_factor;      // every leg's duty factor over the final window at most this
  double min_swing_clearance_m;  // every leg's median swing clearance over the final window at least this (m)
  double min_speed_mps;        // forward speed over the final window at least this (m/s)
  // Locomotion (locomotion_analysis.hpp)
  double locomotion_window_s;  // speed, heading, cost of transport and steps over the last this many seconds (s)
  // Stability
  double fall_angle_rad;       // fallen when |roll| or |pitch| exceeds this (rad)
  double fall_z_m;             // fallen when the trunk origin's height z drops below this (m)
  // Obstacle (obstacle_analysis.hpp)
  double obstacle_hip_dx_m;        // the hips' x offset from the trunk origin (m)
  double obstacle_cross_margin_m;  // crossed when the trunk is this far past the box's far face (m)
  double obstacle_max_time_s;      // ... within this time after the drop (s)
};

// Section "analysis": declared once with defaults, ranges, units and meaning (AnalysisOptions above).
const ParamTable<AnalysisOptions>& analysis_param_table();
inline AnalysisOptions default_analysis_options() { return analysis_param_table().defaults(); }

// An angle wrapped into (-pi, pi] (rad).
double wrap_pi(double a);

// The median of the finite values of v (NaN when there is none).
double finite_median(std::vector<double> v);

// ---- circular statistics on phases in cycles ----
double wrap01(double phase);                      // into [0, 1)
double circular_distance(double a, double b);     // in [0, 0.5]
struct CircularStat {
  double mean = kNaN;  // circular mean, in [0, 1)
  double std = kNaN;   // circular standard deviation sqrt(-2 ln R) / (2 pi), cycles
  int n = 0;           // samples
};
CircularStat circular_stats(const std::vector<double>& phases);

// ---- gait patterns (common/gait_patterns.hpp): relative phases of RH, LF, LH to RF (cycles) ----
using neuroloco::GaitName;
using neuroloco::GaitPattern;
using neuroloco::gait_patterns;
using neuroloco::to_string;
static_assert(neuroloco::kGaitPatternCount == 6, "GaitMatch::distances lists one NaN per pattern");
struct GaitMatch {
  GaitName name = GaitName::Irregular;     // the match within tol, or Irregular
  GaitName nearest = GaitName::Irregular;  // the nearest pattern whatever the distance
  double distance = kNaN;                  // max over the three legs of the circular distance to `nearest`
  // the same distance to each of gait_patterns(), in its order
  std::array<double, neuroloco::kGaitPatternCount> distances{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
};
GaitMatch classify_gait(const std::array<double, 3>& phase, double tol);

// ---- results ----
struct StancePiece {
  double start_s, end_s;  // debounced stance interval [start, end)
  bool step_onset;        // starts a step (the swing before it lasted >= min_swing_s, or the leg was in the air)
};
struct Stride {
  double onset_s, next_onset_s;  // two consecutive stance onsets of the leg
  double period_s, stance_s, duty_factor;
  double swing_clearance_m;      // max L_foot_height over the swing that ends the stride
  int stance_pieces;             // debounced stance pieces in the stride (1 for a clean step)
};
struct LegGait {
  std::vector<StancePiece> stance;
  std::vector<double> onsets;  // stance onsets (s)
  std::vector<Stride> strides;
  int flickers_ignored = 0;    // contact states shorter than debounce_s over the running phase
  // Over the complete strides in the final window (NaN when there is none):
  int strides_in_window = 0;
  double stride_s = kNaN;                  // median period
  double duty_factor = kNaN;               // median; with no complete stride: the window's share of stance
  double swing_clearance_m = kNaN;         // median of the strides' swing clearances
  double stance_pieces_per_stride = kNaN;  // mean
};
// Index of RH, LF, LH in the relative-phase arrays.
inline constexpr std::array<int, 3> kPhaseLegs = {RH, LF, LH};
struct PhaseSample {
  double t;       // the stance onset of the leg (s)
  int rf_stride;  // index of the RF stride that contains it
  double phase;   // relative to RF, in [0, 1)
};
// Per RF stride, for plotting: the phase of the first onset of RH, LF, LH in that stride (NaN if none) and how
// many onsets each leg had in it (1 in a regular gait).
struct PhaseRow {
  double t_rf_onset, rf_stride_s;
  std::array<double, 3> phase;
  std::array<int, 3> onsets;
};
struct Convergence {
  bool converged = false;                  // the final window is stable
  double window_start_s = kNaN;            // the window at which it settled for good (absolute time)
  double window_end_s = kNaN;
  double time_after_drop_s = kNaN;         // window_end_s - drop (NaN: never)
  double first_stable_window_end_s = kNaN;  // the first stable window at all (may be a transient gait)
};
// The paper's Experiment 1 (a stable gait, the diagonal legs nearly in phase, each hind leg after its fore
// leg, every leg stepping). Each is false when its figure is unknown; the four phase relations are also false
// unless the final window is stable (the mean of scattered phases means nothing); the figures are kept.
struct GaitChecks {
  double lf_rf = kNaN;   // mean phase of LF relative to RF
  double lh_rh = kNaN;   // wrap01(mean LH - mean RH): LH relative to RH
  double rh_lag = kNaN;  // hind follows fore, right side: wrap01(RH - RF) = mean RH
  double lh_lag = kNaN;  // hind follows fore, left side: wrap01(LH - LF)
  bool stable = false;             // the final window is stable (= converged)
  bool converged_in_time = false;  // converged within max_convergence_s of the drop
  bool lf_rf_alternate = false;    // |lf_rf - 0.5| <= alternation_tol
  bool lh_rh_alternate = false;    // |lh_rh - 0.5| <= alternation_tol
  bool rh_follows_rf = false;      // hind_lag_min <= rh_lag <= hind_lag_max
  bool lh_follows_lf = false;      // hind_lag_min <= lh_lag <= hind_lag_max
  bool duty_factor_ok = false;     // every leg's duty factor <= max_duty_factor
  bool swing_clearance_ok = false;  // every leg's median clearance >= min_swing_clearance_m
  bool speed_ok = false;           // speed over the final window >= min_speed_mps
  bool no_fall = false;
  bool all = false;                // every check above
};
struct Motion {
  double distance_m = kNaN;   // x at the end - x at the drop
  double speed_mps = kNaN;    // (x_end - x_a) / (t_end - t_a), a = first tick of the final window
  double speed_window_s = kNaN;  // t_end - t_a actually used
};
struct Stability {
  double max_abs_roll = kNaN, max_abs_pitch = kNaN;  // over the running phase (rad, wrapped; see docs)
  double min_z = kNaN;                               // lowest trunk height (m)
  bool fell = false;
  double fall_time_s = kNaN;                         // first tick of the fall (absolute time)
  std::string fall_cause;                            // "roll", "pitch" or "z"
};
struct GammaStats {
  double mean = kNaN, min = kNaN, max = kNaN;
};
struct Learning {
  std::array<GammaStats, kLegs> final_window;  // over the final window
  std::array<GammaStats, kLegs> running;       // over the whole running phase
};

// One fault of the run: what fault_analysis.hpp measures (definitions there).
struct FaultResult {
  std::string process;       // leg_RF, ..., body_reflex
  double kill_t = kNaN;      // simulated time of fault_due
  double lost_t = kNaN;      // of the loss event
  double detection_ms = kNaN;
  double restart_t = kNaN;   // of restart_due
  double rejoin_t = kNaN;    // of the rejoin event
  double segment_end_s = kNaN;  // the next kill, or the run's end
  double recovery_s = kNaN;
  bool recovered = false;
  bool fell = false;
};

// The obstacle experiment: what obstacle_analysis.hpp measures (definitions there).
struct ObstacleBox {
  double near_x = kNaN, far_x = kNaN, height = kNaN;  // m
  double half_width = kNaN;                           // the box spans |y| <= half_width (m; NaN: unbounded)
};

struct ObstacleStage {
  std::string name;  // approach, climb, cross
  double start_s = kNaN, end_s = kNaN;
  bool reached = false;  // the stage's end condition was met (else it ends at the run's end or the fall)
  double dx_m = kNaN;
  double roll_mean = kNaN, roll_std = kNaN, roll_max_abs = kNaN;
  double pitch_mean = kNaN, pitch_std = kNaN, pitch_max_abs = kNaN;
  double yaw_max_abs = kNaN;
  double z_min = kNaN, z_max = kNaN;
  // Per leg (kLegNames order): the share of its stance time in the stage each servo (hip1, hip2, knee) spent at
  // its torque limit (locomotion_analysis.hpp, stance_limited_share).
  std::array<std::array<double, 3>, kLegs> limited_stance{};
};

struct ObstacleResult {
  bool present = false;  // the scenario had a box
  ObstacleBox box;
  double target_x = kNaN;           // far face + margin: where the trunk must get to
  double x_max = kNaN;              // the furthest the trunk got (m)
  double cross_t = kNaN;            // first tick with x >= target_x (absolute time; NaN: never)
  double cross_after_drop_s = kNaN;
  bool went_around = false;         // the trunk passed the box's x extent beside it (|y| > half_width there)
  bool crossed = false;             // within obstacle_max_time_s of the drop, over the box, without a fall
  bool fell = false;                // the gait analysis's fall, anywhere in the run
  std::vector<ObstacleStage> stages;
};

// How well the robot walks over the last locomotion_window_s (locomotion_analysis.hpp has the definitions).
struct LegLocomotion {
  int strides = 0;                         // complete strides in the window
  double stride_s = kNaN;                  // median period
  double duty_factor = kNaN;               // median
  double swing_clearance_m = kNaN;         // median
  double stance_pieces_per_stride = kNaN;  // mean
  double energy_j = kNaN;                  // servo work of this leg in the window
  std::array<double, 3> limited_stance{kNaN, kNaN, kNaN};  // hip1, hip2, knee: stance share at the torque limit
};

struct Locomotion {
  double start_s = kNaN, end_s = kNaN;  // the window actually used
  double speed_mps = kNaN;
  double heading_change_rad = kNaN;
  double lateral_drift_m = kNaN;
  double displacement_m = kNaN;         // horizontal, trunk origin
  double energy_j = kNaN;               // all legs
  double mass_kg = kNaN;
  double cost_of_transport = kNaN;
  std::array<LegLocomotion, kLegs> legs;
};

struct GaitSummary {
  AnalysisOptions options;
  bool has_drop = false;  // some tick is in the running phase
  double drop_s = kNaN;   // the first running tick
  double end_s = kNaN;    // the last running tick
  double dt_s = kNaN;     // median tick spacing
  std::size_t ignored_trailing_lines = 0;
  std::array<LegGait, kLegs> legs;
  std::array<std::vector<PhaseSample>, 3> phase_samples;  // RH, LF, LH
  std::vector<PhaseRow> phase_series;                     // one row per complete RF stride
  std::array<CircularStat, 3> relative_phase;             // RH, LF, LH over the final window
  Convergence convergence;
  GaitMatch gait;
  GaitChecks checks;
  Motion motion;
  Stability stability;
  Learning learning;
  std::vector<FaultResult> faults;  // filled by analyze_faults (fault_analysis.hpp); empty without faults
  ObstacleResult obstacle;          // filled by analyze_obstacle (obstacle_analysis.hpp); present = false without
  Locomotion locomotion;            // filled by analyze_locomotion (locomotion_analysis.hpp)
};

// Whether the window [a, b] is stable (step 5 above) in an analysed run.
bool window_stable(const GaitSummary& s, double a, double b);

// Throws ParamError if the options are out of range.
GaitSummary analyze(const Telemetry& tel, const AnalysisOptions& opt = default_analysis_options());

// Normalises a ZYX attitude so that roll and pitch are in (-pi, pi] and |pitch| <= pi/2 (the Euler triple
// (roll + pi, pi - pitch, yaw + pi) is the same orientation): guards against roll reading +-pi after a wrap.
void canonical_roll_pitch(double roll, double pitch, double& roll_out, double& pitch_out);

}  // namespace neuroloco::analysis
