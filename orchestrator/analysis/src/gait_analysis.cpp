#include "analysis/gait_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace neuroloco::analysis {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

GammaStats gamma_stats(const std::vector<double>& g, std::size_t from, std::size_t to) {  // [from, to]
  GammaStats s;
  if (g.empty() || from > to) return s;
  double sum = 0, lo = g[from], hi = g[from];
  for (std::size_t i = from; i <= to; ++i) {
    sum += g[i];
    lo = std::min(lo, g[i]);
    hi = std::max(hi, g[i]);
  }
  s.mean = sum / static_cast<double>(to - from + 1);
  s.min = lo;
  s.max = hi;
  return s;
}

// A run of equal raw contact values over tick indices [begin, end).
struct Run {
  std::size_t begin, end;
  bool stance;
};

// Contact of one leg over the running phase, debounced in time (see the header); fills `debounced` and returns
// the number of flickers. A run of equal raw values lasting less than debounce_s is a flicker: it takes the value
// of its neighbours and merges with them. Shorter runs go first (one pass per length in ticks, left to right), so
// a bounce at touchdown (touch 2 ticks, lift 1 tick, then stance) keeps the first touch as the stance onset.
int debounce(const std::vector<bool>& raw, double dt, double debounce_s, std::vector<bool>& debounced) {
  const std::size_t n = raw.size();
  debounced = raw;
  if (n == 0 || !(dt > 0)) return 0;
  int flickers = 0;
  for (std::size_t len = 1; static_cast<double>(len) * dt < debounce_s * (1 - 1e-9); ++len) {
    std::vector<Run> runs;
    for (std::size_t b = 0; b < n;) {
      std::size_t e = b + 1;
      while (e < n && debounced[e] == debounced[b]) ++e;
      runs.push_back({b, e, debounced[b]});
      b = e;
    }
    if (runs.size() < 2) break;
    std::vector<Run> out;
    for (Run r : runs) {
      if (!out.empty() && out.back().stance == r.stance) {  // its left neighbour was a flicker: one run now
        out.back().end = r.end;
        continue;
      }
      if (r.end - r.begin <= len) {  // a flicker: it takes its neighbours' value
        r.stance = !r.stance;
        ++flickers;
        if (!out.empty()) {
          out.back().end = r.end;
          continue;
        }
      }
      out.push_back(r);
    }
    for (const Run& r : out)
      for (std::size_t i = r.begin; i < r.end; ++i) debounced[i] = r.stance;
  }
  return flickers;
}

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

double wrap_pi(double a) {
  double w = std::fmod(a + kPi, kTwoPi);
  if (w < 0) w += kTwoPi;
  w -= kPi;
  return w == -kPi ? kPi : w;
}

double finite_median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

const ParamTable<AnalysisOptions>& analysis_param_table() {
  using O = AnalysisOptions;
  static const ParamTable<O> table{
      "analysis",
      {
          // Contact
          Param<O>::choice("contact_source", &O::contact_source, {"flag", "grf"},
                           "stance from the L_contact flag, or from L_grf > grf_fraction * max(L_grf)"),
          {"grf_fraction", &O::grf_fraction, 0.10, 0.0, 1.0, "1",
           "share of the leg's max GRF that counts as stance (the lab: 10%)"},
          {"debounce_s", &O::debounce_s, 0.05, 0.0, 1.0, "s",
           "a stance or swing shorter than this is a contact flicker, not a change (3 ticks at 60 Hz)"},
          {"min_swing_s", &O::min_swing_s, 0.10, 0.0, 2.0, "s",
           "a lift-off shorter than this splits the stance into pieces but does not start a step"},
          // Relative phases and convergence
          {"window_s", &O::window_s, 5.0, 0.1, 600.0, "s", "length of the convergence window and the final window"},
          {"max_phase_std", &O::max_phase_std, 0.05, 0.0, 0.5, "cycle",
           "a window is stable when each relative phase's circular std is at most this"},
          {"min_phase_samples", &O::min_phase_samples, 3, 1, 1000, "1",
           "a stable window holds at least this many phase samples of each leg"},
          {"gait_match_tol", &O::gait_match_tol, 0.10, 0.0, 0.5, "cycle",
           "max circular distance of each relative phase to a named gait pattern"},
          // The paper's requirements of Experiment 1
          {"alternation_tol", &O::alternation_tol, 0.15, 0.0, 0.5, "cycle",
           "LF relative to RF and LH relative to RH within this of 0.5"},
          {"hind_lag_min", &O::hind_lag_min, 0.15, 0.0, 1.0, "cycle",
           "each hind leg's stance onset follows its ipsilateral fore leg's by at least this"},
          {"hind_lag_max", &O::hind_lag_max, 0.50, 0.0, 1.0, "cycle", "... and by at most this"},
          {"max_convergence_s", &O::max_convergence_s, 10.0, 0.0, 3600.0, "s",
           "the gait must converge within this time after the drop"},
          {"max_duty_factor", &O::max_duty_factor, 0.85, 0.0, 1.0, "1",
           "every leg's duty factor over the final window at most this"},
          {"min_swing_clearance_m", &O::min_swing_clearance_m, 0.03, 0.0, 1.0, "m",
           "every foot's median swing clearance over the final window at least this"},
          {"min_speed_mps", &O::min_speed_mps, 0.10, -10.0, 10.0, "m/s",
           "forward speed over the final window at least this"},
          // Locomotion
          {"locomotion_window_s", &O::locomotion_window_s, 10.0, 0.1, 3600.0, "s",
           "speed, heading change, cost of transport and each foot's step over the last this many seconds"},
          // Stability
          {"fall_angle_rad", &O::fall_angle_rad, 0.5, 0.0, 3.2, "rad", "fallen when |roll| or |pitch| exceeds this"},
          {"fall_z_m", &O::fall_z_m, 0.10, -10.0, 10.0, "m",
           "fallen when the trunk height z is below this (trunk corners touch the ground at about 0.08 m)"},
          // Obstacle (obstacle_analysis.hpp)
          {"obstacle_hip_dx_m", &O::obstacle_hip_dx_m, 0.25, 0.0, 2.0, "m",
           "the hips' x offset from the trunk origin (robots/laikago_like.urdf: 0.25): where the climb begins and ends"},
          {"obstacle_cross_margin_m", &O::obstacle_cross_margin_m, 0.30, 0.0, 10.0, "m",
           "crossed when the trunk origin is this far past the box's far face"},
          {"obstacle_max_time_s", &O::obstacle_max_time_s, 40.0, 0.0, 3600.0, "s",
           "crossed only within this time after the drop"},
      },
      [](const O& o) {
        if (!(o.hind_lag_min <= o.hind_lag_max))
          throw ParamError("analysis.hind_lag_min = " + format_number(o.hind_lag_min) +
                           " must not exceed analysis.hind_lag_max = " + format_number(o.hind_lag_max));
      }};
  return table;
}

double wrap01(double phase) {
  double w = phase - std::floor(phase);
  return w >= 1.0 ? 0.0 : w;
}

double circular_distance(double a, double b) {
  const double d = wrap01(a - b);
  return std::min(d, 1.0 - d);
}

CircularStat circular_stats(const std::vector<double>& phases) {
  CircularStat s;
  s.n = static_cast<int>(phases.size());
  if (phases.empty()) return s;
  std::complex<double> sum = 0;
  for (double p : phases) sum += std::polar(1.0, kTwoPi * p);
  const std::complex<double> m = sum / static_cast<double>(phases.size());
  const double R = std::min(1.0, std::abs(m));
  s.mean = wrap01(std::arg(m) / kTwoPi);
  if (R >= 1.0)
    s.std = 0.0;  // identical samples (R may round to just above 1)
  else
    s.std = R > 0 ? std::sqrt(-2.0 * std::log(R)) / kTwoPi : std::numeric_limits<double>::infinity();
  return s;
}

GaitMatch classify_gait(const std::array<double, 3>& phase, double tol) {
  GaitMatch m;
  for (double p : phase)
    if (!std::isfinite(p)) return m;
  for (std::size_t i = 0; i < gait_patterns().size(); ++i) {
    const GaitPattern& pat = gait_patterns()[i];
    double d = 0;
    for (std::size_t k = 0; k < 3; ++k) d = std::max(d, circular_distance(phase[k], pat.phase[k]));
    m.distances[i] = d;
    if (!(d >= m.distance)) {  // also takes the first (distance NaN)
      m.distance = d;
      m.nearest = pat.name;
    }
  }
  if (m.distance <= tol) m.name = m.nearest;
  return m;
}

void canonical_roll_pitch(double roll, double pitch, double& roll_out, double& pitch_out) {
  double r = wrap_pi(roll), p = wrap_pi(pitch);
  if (std::abs(p) > kPi / 2) {  // the other ZYX triple of the same orientation
    p = wrap_pi(kPi - p);
    r = wrap_pi(r + kPi);
  }
  roll_out = r;
  pitch_out = p;
}

namespace {

// Step 5: every relative phase has enough samples with t in [a, b] and a small enough circular std.
bool window_stable(const std::array<std::vector<PhaseSample>, 3>& samples, const AnalysisOptions& opt, double a,
                   double b, std::array<CircularStat, 3>* stats) {
  bool ok = true;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& v = samples[j];  // sorted by t
    auto lo = std::lower_bound(v.begin(), v.end(), a - 1e-9, [](const PhaseSample& s, double x) { return s.t < x; });
    std::vector<double> ph;
    for (; lo != v.end() && lo->t <= b + 1e-9; ++lo) ph.push_back(lo->phase);
    const CircularStat cs = circular_stats(ph);
    if (stats) (*stats)[j] = cs;
    ok = ok && cs.n >= opt.min_phase_samples && cs.std <= opt.max_phase_std;
  }
  return ok;
}

}  // namespace

bool window_stable(const GaitSummary& s, double a, double b) {
  return window_stable(s.phase_samples, s.options, a, b, nullptr);
}

GaitSummary analyze(const Telemetry& tel, const AnalysisOptions& opt) {
  analysis_param_table().check(opt);
  GaitSummary out;
  out.options = opt;
  out.ignored_trailing_lines = tel.ignored_trailing_lines;
  const std::size_t n = tel.size();

  // The running phase: from the drop (first running tick) to the last running tick.
  std::size_t i0 = n, i1 = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (tel.running[i]) {
      i0 = std::min(i0, i);
      i1 = i;
    }
  if (i0 >= n) return out;
  out.has_drop = true;
  out.drop_s = tel.t[i0];
  out.end_s = tel.t[i1];
  {
    std::vector<double> d;
    for (std::size_t i = 1; i < n; ++i) d.push_back(tel.t[i] - tel.t[i - 1]);
    out.dt_s = d.empty() ? 0.0 : finite_median(d);
  }
  const double dt = out.dt_s;
  const std::size_t m = i1 - i0 + 1;
  auto time_at = [&](std::size_t k) {  // time of running-relative index k; k == m is the end of the last tick
    return k < m ? tel.t[i0 + k] : tel.t[i1] + dt;
  };
  // The final window: ticks with t >= end - window_s.
  const double win_start = out.end_s - opt.window_s;
  std::size_t w0 = i0;
  while (w0 < i1 && tel.t[w0] < win_start - 1e-9) ++w0;

  // ---- 1-3: contact, stance pieces, steps and strides per leg ----
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto& L = tel.legs[static_cast<std::size_t>(leg)];
    LegGait& g = out.legs[static_cast<std::size_t>(leg)];
    std::vector<bool> raw(m);
    double grf_max = 0;
    for (std::size_t k = 0; k < m; ++k) grf_max = std::max(grf_max, L.grf[i0 + k]);
    for (std::size_t k = 0; k < m; ++k)
      raw[k] = opt.contact_source == "grf" ? (grf_max > 0 && L.grf[i0 + k] > opt.grf_fraction * grf_max)
                                    : L.contact[i0 + k] >= 0.5;
    std::vector<bool> c;
    g.flickers_ignored = debounce(raw, dt, opt.debounce_s, c);

    // Stance pieces [b, e) in running-relative ticks; swing before each.
    struct Piece {
      std::size_t b, e;
      bool onset;
    };
    std::vector<Piece> pieces;
    for (std::size_t k = 0; k < m;) {
      if (!c[k]) {
        ++k;
        continue;
      }
      std::size_t e = k + 1;
      while (e < m && c[e]) ++e;
      bool onset;
      if (pieces.empty())
        onset = k > 0;  // the leg was in the air at the drop (the held phase is a swing)
      else
        onset = time_at(k) - time_at(pieces.back().e) >= opt.min_swing_s * (1 - 1e-9);
      pieces.push_back({k, e, onset});
      k = e;
    }
    for (const auto& p : pieces) {
      g.stance.push_back({time_at(p.b), time_at(p.e), p.onset});
      if (p.onset) g.onsets.push_back(time_at(p.b));
    }
    // Strides between consecutive onsets.
    std::vector<std::size_t> onset_piece;
    for (std::size_t j = 0; j < pieces.size(); ++j)
      if (pieces[j].onset) onset_piece.push_back(j);
    for (std::size_t s = 0; s + 1 < onset_piece.size(); ++s) {
      const Piece& first = pieces[onset_piece[s]];
      const Piece& next = pieces[onset_piece[s + 1]];
      Stride st{};
      st.onset_s = time_at(first.b);
      st.next_onset_s = time_at(next.b);
      st.period_s = st.next_onset_s - st.onset_s;
      st.stance_s = 0;
      std::size_t last_end = first.e;
      for (std::size_t j = onset_piece[s]; j < onset_piece[s + 1]; ++j) {
        st.stance_s += time_at(pieces[j].e) - time_at(pieces[j].b);
        last_end = pieces[j].e;
        ++st.stance_pieces;
      }
      st.duty_factor = st.stance_s / st.period_s;
      st.swing_clearance_m = -std::numeric_limits<double>::infinity();
      for (std::size_t k = last_end; k < next.b; ++k) st.swing_clearance_m = std::max(st.swing_clearance_m, L.foot_height[i0 + k]);
      g.strides.push_back(st);
    }
    // Per-leg figures over the complete strides in the final window.
    std::vector<double> periods, duties, clearances;
    double pieces_sum = 0;
    for (const auto& st : g.strides) {
      if (st.onset_s < win_start - 1e-9 || st.next_onset_s > out.end_s + 1e-9) continue;
      periods.push_back(st.period_s);
      duties.push_back(st.duty_factor);
      clearances.push_back(st.swing_clearance_m);
      pieces_sum += st.stance_pieces;
    }
    g.strides_in_window = static_cast<int>(periods.size());
    if (!periods.empty()) {
      g.stride_s = finite_median(periods);
      g.duty_factor = finite_median(duties);
      g.swing_clearance_m = finite_median(clearances);
      g.stance_pieces_per_stride = pieces_sum / static_cast<double>(periods.size());
    } else {  // no complete step: the share of the window in stance (1 for a foot that never lifts)
      std::size_t in_stance = 0;
      for (std::size_t i = w0; i <= i1; ++i) in_stance += c[i - i0] ? 1 : 0;
      g.duty_factor = static_cast<double>(in_stance) / static_cast<double>(i1 - w0 + 1);
    }
  }

  // ---- 4: relative phases from stance onsets ----
  const std::vector<double>& rf = out.legs[RF].onsets;
  for (std::size_t k = 0; k + 1 < rf.size(); ++k)
    out.phase_series.push_back({rf[k], rf[k + 1] - rf[k], {kNaN, kNaN, kNaN}, {0, 0, 0}});
  for (std::size_t j = 0; j < 3; ++j) {
    for (double s : out.legs[static_cast<std::size_t>(kPhaseLegs[j])].onsets) {
      // The RF stride [rf[k], rf[k+1]) that contains s.
      const auto it = std::upper_bound(rf.begin(), rf.end(), s);
      if (it == rf.begin() || it == rf.end()) continue;
      const std::size_t k = static_cast<std::size_t>(it - rf.begin()) - 1;
      const double ph = wrap01((s - rf[k]) / (rf[k + 1] - rf[k]));
      out.phase_samples[j].push_back({s, static_cast<int>(k), ph});
      PhaseRow& row = out.phase_series[k];
      if (row.onsets[j]++ == 0) row.phase[j] = ph;
    }
  }
  auto stable = [&](double a, double b, std::array<CircularStat, 3>* stats) {
    return window_stable(out.phase_samples, opt, a, b, stats);
  };

  // ---- 5: convergence: windows ending at each tick from drop + window_s on ----
  const bool final_stable = stable(win_start, out.end_s, &out.relative_phase);
  std::size_t first_end = i0;
  while (first_end <= i1 && tel.t[first_end] < out.drop_s + opt.window_s - 1e-9) ++first_end;
  if (first_end <= i1) {
    std::size_t settled = i1 + 1;  // earliest tick from which every window is stable
    for (std::size_t i = i1 + 1; i-- > first_end;) {
      const bool ok = stable(tel.t[i] - opt.window_s, tel.t[i], nullptr);
      if (!ok) break;
      settled = i;
    }
    for (std::size_t i = first_end; i <= i1; ++i)
      if (stable(tel.t[i] - opt.window_s, tel.t[i], nullptr)) {
        out.convergence.first_stable_window_end_s = tel.t[i];
        break;
      }
    out.convergence.converged = final_stable && settled <= i1;
    if (out.convergence.converged) {
      out.convergence.window_end_s = tel.t[settled];
      out.convergence.window_start_s = tel.t[settled] - opt.window_s;
      out.convergence.time_after_drop_s = tel.t[settled] - out.drop_s;
    }
  }

  // ---- 6: gait name ----
  const std::array<double, 3> means = {out.relative_phase[0].mean, out.relative_phase[1].mean,
                                       out.relative_phase[2].mean};
  out.gait = classify_gait(means, opt.gait_match_tol);
  if (!out.convergence.converged) out.gait.name = GaitName::Irregular;

  // ---- motion ----
  out.motion.distance_m = tel.x[i1] - tel.x[i0];
  out.motion.speed_window_s = tel.t[i1] - tel.t[w0];
  out.motion.speed_mps = out.motion.speed_window_s > 0 ? (tel.x[i1] - tel.x[w0]) / out.motion.speed_window_s : kNaN;

  // ---- stability ----
  Stability& st = out.stability;
  st.max_abs_roll = st.max_abs_pitch = 0;
  st.min_z = tel.z[i0];
  for (std::size_t i = i0; i <= i1; ++i) {
    double r = 0, p = 0;
    canonical_roll_pitch(tel.roll[i], tel.pitch[i], r, p);
    st.max_abs_roll = std::max(st.max_abs_roll, std::abs(r));
    st.max_abs_pitch = std::max(st.max_abs_pitch, std::abs(p));
    st.min_z = std::min(st.min_z, tel.z[i]);
    if (!st.fell) {
      const char* cause = std::abs(r) > opt.fall_angle_rad    ? "roll"
                          : std::abs(p) > opt.fall_angle_rad  ? "pitch"
                          : tel.z[i] < opt.fall_z_m           ? "z"
                                                              : nullptr;
      if (cause) {
        st.fell = true;
        st.fall_time_s = tel.t[i];
        st.fall_cause = cause;
      }
    }
  }

  // ---- learning ----
  for (std::size_t leg = 0; leg < kLegs; ++leg) {
    out.learning.final_window[leg] = gamma_stats(tel.legs[leg].gamma1, w0, i1);
    out.learning.running[leg] = gamma_stats(tel.legs[leg].gamma1, i0, i1);
  }

  // ---- the paper's requirements of Experiment 1 ----
  GaitChecks& ck = out.checks;
  ck.lf_rf = means[1];
  ck.lh_rh = std::isfinite(means[2]) && std::isfinite(means[0]) ? wrap01(means[2] - means[0]) : kNaN;
  ck.rh_lag = means[0];
  ck.lh_lag = std::isfinite(means[2]) && std::isfinite(means[1]) ? wrap01(means[2] - means[1]) : kNaN;
  ck.stable = out.convergence.converged;
  ck.converged_in_time = out.convergence.converged && out.convergence.time_after_drop_s <= opt.max_convergence_s + 1e-9;
  // Phase relations are only claimed for a stable gait: the mean of scattered phases means nothing.
  const bool st_ok = ck.stable;
  ck.lf_rf_alternate = st_ok && within(ck.lf_rf, 0.5 - opt.alternation_tol, 0.5 + opt.alternation_tol);
  ck.lh_rh_alternate = st_ok && within(ck.lh_rh, 0.5 - opt.alternation_tol, 0.5 + opt.alternation_tol);
  ck.rh_follows_rf = st_ok && within(ck.rh_lag, opt.hind_lag_min, opt.hind_lag_max);
  ck.lh_follows_lf = st_ok && within(ck.lh_lag, opt.hind_lag_min, opt.hind_lag_max);
  ck.duty_factor_ok = ck.swing_clearance_ok = true;
  for (const auto& g : out.legs) {
    ck.duty_factor_ok = ck.duty_factor_ok && within(g.duty_factor, -1e300, opt.max_duty_factor);
    ck.swing_clearance_ok = ck.swing_clearance_ok && within(g.swing_clearance_m, opt.min_swing_clearance_m, 1e300);
  }
  ck.speed_ok = within(out.motion.speed_mps, opt.min_speed_mps, 1e300);
  ck.no_fall = !st.fell;
  ck.all = ck.stable && ck.converged_in_time && ck.lf_rf_alternate && ck.lh_rh_alternate && ck.rh_follows_rf &&
           ck.lh_follows_lf && ck.duty_factor_ok && ck.swing_clearance_ok && ck.speed_ok && ck.no_fall;
  return out;
}

}  // namespace neuroloco::analysis
