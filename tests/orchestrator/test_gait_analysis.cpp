// Gait analysis on synthetic telemetry whose truth is known: relative phases, convergence, gait names, contact
// debouncing, duty factor, clearance, falls, speed and the learned gains.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/gait_analysis.hpp"
#include "synthetic_telemetry.hpp"

namespace neuroloco::analysis {
namespace {

using namespace testing;

const AnalysisOptions kOpt = default_analysis_options();
constexpr double kTick = 1.0 / 60;

GaitSummary analyze_gait(const SyntheticGait& g, double duration = 20, double drop = 4) {
  SyntheticRun r;
  r.duration_s = duration;
  r.drop_s = drop;
  r.gait = [g](double) { return g; };
  return analyze(make_telemetry(r), kOpt);
}

TEST(CircularStats, MeanAndStdWrapAroundZero) {
  const CircularStat s = circular_stats({0.98, 0.99, 0.0, 0.01, 0.02});
  EXPECT_NEAR(circular_distance(s.mean, 0.0), 0.0, 1e-12);
  EXPECT_GT(s.std, 0.01);
  EXPECT_LT(s.std, 0.02);
  // Two samples 0.1 cycle apart: R = cos(0.1 pi), std = sqrt(-2 ln R) / 2 pi.
  const CircularStat t = circular_stats({0.45, 0.55});
  EXPECT_NEAR(t.mean, 0.5, 1e-12);
  EXPECT_NEAR(t.std, std::sqrt(-2 * std::log(std::cos(0.1 * M_PI))) / (2 * M_PI), 1e-12);
  EXPECT_NEAR(circular_distance(0.95, 0.05), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(wrap01(-0.25), 0.75);
}

TEST(GaitAnalysis, SyntheticTrotIsNamedTrotWithTheTruePhasesAndConvergesAWindowAfterTheDrop) {
  const GaitSummary s = analyze_gait(trot());
  ASSERT_TRUE(s.has_drop);
  EXPECT_NEAR(s.drop_s, 4.0, 1e-9);
  EXPECT_EQ(s.gait.name, GaitName::Trot);
  const std::array<double, 3> truth = {0.5, 0.5, 0.0};  // RH, LF, LH relative to RF
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(circular_distance(s.relative_phase[j].mean, truth[j]), 0.01) << "leg " << kPhaseLegs[j];
    EXPECT_LT(s.relative_phase[j].std, 0.01);
    EXPECT_GE(s.relative_phase[j].n, kOpt.min_phase_samples);
  }
  // Regular from the start: the first full window after the drop is already stable.
  ASSERT_TRUE(s.convergence.converged);
  EXPECT_NEAR(s.convergence.time_after_drop_s, kOpt.window_s, kTick + 1e-9);
  EXPECT_NEAR(s.convergence.window_start_s, s.drop_s, kTick + 1e-9);
  EXPECT_NEAR(s.convergence.first_stable_window_end_s, s.convergence.window_end_s, 1e-9);
  EXPECT_TRUE(s.checks.converged_in_time);
}

struct NamedGait {
  const char* label;
  SyntheticGait gait;
  GaitName name;
};

class GaitNames : public ::testing::TestWithParam<NamedGait> {};

TEST_P(GaitNames, NamesTheGaitFromItsRelativePhases) {
  const GaitSummary s = analyze_gait(GetParam().gait);
  ASSERT_TRUE(s.convergence.converged);
  EXPECT_EQ(s.gait.name, GetParam().name) << "got " << to_string(s.gait.name);
  EXPECT_LT(s.gait.distance, 0.02);
  for (std::size_t j = 0; j < 3; ++j)
    EXPECT_LT(circular_distance(s.relative_phase[j].mean,
                                GetParam().gait.offset[static_cast<std::size_t>(kPhaseLegs[j])]),
              0.01);
}

INSTANTIATE_TEST_SUITE_P(
    AllPatterns, GaitNames,
    ::testing::Values(NamedGait{"trot", trot(), GaitName::Trot}, NamedGait{"pace", pace(), GaitName::Pace},
                      NamedGait{"bound", bound(), GaitName::Bound}, NamedGait{"pronk", pronk(), GaitName::Pronk},
                      NamedGait{"ls_walk", lateral_sequence_walk(), GaitName::LateralSequenceWalk},
                      NamedGait{"ds_walk", diagonal_sequence_walk(), GaitName::DiagonalSequenceWalk}),
    [](const ::testing::TestParamInfo<NamedGait>& p) { return std::string(p.param.label); });

// The stability threshold against onset jitter: each stride every leg's onset moves by a uniform random amount
// in [-a, a] cycle (std a / sqrt(3)). Below the 0.05 cycle threshold the gait converges and keeps its name; well
// above it, it does not.
class OnsetJitter : public ::testing::TestWithParam<double> {};

TEST_P(OnsetJitter, ConvergesOnlyWhenTheSpreadIsBelowTheThreshold) {
  const double a = GetParam();
  SyntheticRun r;
  r.duration_s = 40;
  r.gait = [a](double t) {
    SyntheticGait g = diagonal_sequence_walk();
    const int k = static_cast<int>(std::floor((t - 4) / g.stride_s));
    std::mt19937 rng(static_cast<unsigned>(k + 1000));
    std::uniform_real_distribution<double> u(-a, a);
    for (std::size_t leg = 1; leg < 4; ++leg) g.offset[leg] += u(rng);
    return g;
  };
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  const double spread = a / std::sqrt(3.0);
  if (spread < 0.6 * kOpt.max_phase_std) {
    EXPECT_TRUE(s.convergence.converged) << "jitter " << a;
    EXPECT_EQ(s.gait.name, GaitName::DiagonalSequenceWalk);
    for (const auto& rp : s.relative_phase) EXPECT_LT(rp.std, kOpt.max_phase_std);
  } else if (spread > 1.6 * kOpt.max_phase_std) {
    EXPECT_FALSE(s.convergence.converged) << "jitter " << a;
    EXPECT_EQ(s.gait.name, GaitName::Irregular);
  }
}

INSTANTIATE_TEST_SUITE_P(Amplitudes, OnsetJitter, ::testing::Values(0.0, 0.01, 0.03, 0.05, 0.15, 0.2));

// ... and its distance to every pattern: 0.125 cycle to both neighbours, the largest of its three legs' to each other
// (pace: RH 0.375 from 0, LH 0.375 from 0.5; pronk: LH 0.125 from 0 but LF 0.5 from 0).
TEST(GaitAnalysis, ARegularGaitBetweenPatternsIsIrregularButReportsItsNearest) {
  const GaitSummary s = analyze_gait(gait_with_offsets(0.375, 0.5, 0.875));  // halfway trot / DS walk
  ASSERT_TRUE(s.convergence.converged);
  EXPECT_EQ(s.gait.name, GaitName::Irregular);
  EXPECT_NEAR(s.gait.distance, 0.125, 0.01);
  const std::array<std::pair<GaitName, double>, 6> expected{{{GaitName::Trot, 0.125},
                                                             {GaitName::DiagonalSequenceWalk, 0.125},
                                                             {GaitName::Pace, 0.375},
                                                             {GaitName::Bound, 0.5},
                                                             {GaitName::Pronk, 0.5},
                                                             {GaitName::LateralSequenceWalk, 0.375}}};
  for (const auto& [name, d] : expected)
    for (std::size_t i = 0; i < gait_patterns().size(); ++i)
      if (gait_patterns()[i].name == name) {
        EXPECT_NEAR(s.gait.distances[i], d, 0.01) << to_string(name);
      }
}

TEST(GaitAnalysis, ScatteredOnsetsNeverConvergeAndAreIrregular) {
  SyntheticRun r;
  r.duration_s = 30;
  // Each leg's offset jumps every stride: its onsets scatter relative to RF.
  r.gait = [](double t) {
    SyntheticGait g = trot();
    const int k = static_cast<int>(std::floor((t - 4) / 1.2));
    std::mt19937 rng(static_cast<unsigned>(k + 100));
    std::uniform_real_distribution<double> u(0, 1);
    g.offset = {0, u(rng), u(rng), u(rng)};
    return g;
  };
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  EXPECT_FALSE(s.convergence.converged);
  EXPECT_TRUE(std::isnan(s.convergence.time_after_drop_s));
  EXPECT_EQ(s.gait.name, GaitName::Irregular);
  EXPECT_FALSE(s.checks.all);
}

TEST(GaitAnalysis, ASwitchFromInPhaseToTrotAtTwelveSecondsConvergesAboutAWindowLater) {
  SyntheticRun r;
  r.duration_s = 30;
  r.gait = [](double t) { return t < 12 ? pronk() : trot(); };
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  ASSERT_TRUE(s.convergence.converged);
  EXPECT_EQ(s.gait.name, GaitName::Trot);
  // Settled for good once the window holds only trot samples: about 12 + 5 s. Exactly: the last in-phase onset is
  // at 4 + 6 * 1.2 = 11.2 s (the next one would have been 12.4 s), so the first window without it ends one tick
  // after 16.2 s.
  EXPECT_NEAR(s.convergence.window_end_s, 17.0, 1.0);
  EXPECT_NEAR(s.convergence.window_end_s, 11.2 + 5 + kTick, 1e-6);
  EXPECT_NEAR(s.convergence.time_after_drop_s, s.convergence.window_end_s - 4.0, 1e-9);
  EXPECT_FALSE(s.checks.converged_in_time);  // 13 s after the drop > 10 s
  // The in-phase start was itself a stable (transient) pattern, reported apart.
  EXPECT_NEAR(s.convergence.first_stable_window_end_s, 9.0, kTick + 1e-9);
}

TEST(GaitAnalysis, ContactFlickersOfOneOrTwoTicksCreateNoStanceOnsets) {
  SyntheticRun clean;
  clean.gait = [](double) { return trot(); };
  SyntheticRun flicker = clean;
  // Stance onsets of RF fall at 4 + 1.2 k s; stance lasts 0.72 s, swing 0.48 s. Flicker into swing mid-stance
  // and into stance mid-swing, 1 and 2 ticks each, on every leg.
  int expected = 0;
  for (int leg = 0; leg < 4; ++leg) {
    const double off = trot().offset[static_cast<std::size_t>(leg)] * 1.2;
    for (int k = 1; k < 12; ++k) {
      const double onset = 4 + off + 1.2 * k;
      flicker.overrides.push_back({leg, onset + 0.3, 1 + k % 2, false});  // lift flicker in stance
      flicker.overrides.push_back({leg, onset + 0.95, 1 + (k + 1) % 2, true});  // touch flicker in swing
      expected += 2;
    }
  }
  const GaitSummary a = analyze(make_telemetry(clean), kOpt);
  const GaitSummary b = analyze(make_telemetry(flicker), kOpt);
  int flickers = 0;
  for (std::size_t leg = 0; leg < 4; ++leg) {
    ASSERT_EQ(a.legs[leg].onsets.size(), b.legs[leg].onsets.size()) << "leg " << leg;
    for (std::size_t k = 0; k < a.legs[leg].onsets.size(); ++k)
      EXPECT_NEAR(a.legs[leg].onsets[k], b.legs[leg].onsets[k], 1e-9);
    EXPECT_NEAR(b.legs[leg].stance_pieces_per_stride, 1.0, 1e-12);
    EXPECT_EQ(a.legs[leg].flickers_ignored, 0);
    flickers += b.legs[leg].flickers_ignored;
  }
  EXPECT_EQ(flickers, expected);  // and the output says how many it ignored
  EXPECT_EQ(b.gait.name, GaitName::Trot);

  // Without debouncing the same flickers are steps, and the gait breaks up.
  AnalysisOptions raw = kOpt;
  raw.debounce_s = 0;
  raw.min_swing_s = 0;
  const GaitSummary c = analyze(make_telemetry(flicker), raw);
  EXPECT_GT(c.legs[RF].onsets.size(), a.legs[RF].onsets.size());
}

TEST(GaitAnalysis, ABounceAtTouchdownKeepsTheFirstTouchAsTheOnset) {
  SyntheticRun r;
  r.gait = [](double) { return trot(); };
  // RF touches down at 16.0 s (tick 960), bounces off at tick 962 for one tick, then stays down.
  r.overrides.push_back({RF, 16.0 + 2 * kTick, 1, false});
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  EXPECT_EQ(s.legs[RF].flickers_ignored, 1);
  bool found = false;
  for (double onset : s.legs[RF].onsets) found = found || std::abs(onset - 16.0) < 1e-9;
  EXPECT_TRUE(found);
}

TEST(GaitAnalysis, ALiftOffLongerThanAFlickerButShorterThanASwingSplitsTheStanceWithoutAStep) {
  SyntheticRun r;
  r.gait = [](double) { return trot(); };
  // RF: a 5-tick (83 ms) lift-off in the middle of the stance starting at 4 + 1.2 * 10 = 16 s.
  r.overrides.push_back({RF, 16.3, 5, false});
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  const auto& strides = s.legs[RF].strides;
  int split = 0;
  for (const auto& st : strides) {
    EXPECT_NEAR(st.period_s, 1.2, kTick + 1e-9);
    if (st.stance_pieces == 2) {
      ++split;
      EXPECT_NEAR(st.onset_s, 16.0, 1e-9);
      EXPECT_NEAR(st.duty_factor, 0.6 - 5 * kTick / 1.2, 1.5 * kTick / 1.2);
    } else {
      EXPECT_EQ(st.stance_pieces, 1);
    }
  }
  EXPECT_EQ(split, 1);
  EXPECT_GT(s.legs[RF].stance_pieces_per_stride, 1.0);
}

TEST(GaitAnalysis, DutyFactorStrideAndSwingClearancePerLeg) {
  SyntheticGait g = diagonal_sequence_walk();
  g.duty = 0.7;
  g.stride_s = 1.4;
  g.clearance_m = {0.060, 0.020, 0.055, 0.045};
  const GaitSummary s = analyze_gait(g, 24);
  for (std::size_t leg = 0; leg < 4; ++leg) {
    const LegGait& l = s.legs[leg];
    EXPECT_GE(l.strides_in_window, 2);  // 1.4 s strides in a 5 s window
    EXPECT_NEAR(l.stride_s, 1.4, kTick + 1e-9) << leg;
    EXPECT_NEAR(l.duty_factor, 0.7, kTick / 1.4 + 1e-9) << leg;
    EXPECT_NEAR(l.swing_clearance_m, g.clearance_m[leg], 0.01 * g.clearance_m[leg]) << leg;
    EXPECT_DOUBLE_EQ(l.stance_pieces_per_stride, 1.0);
  }
  EXPECT_TRUE(s.checks.duty_factor_ok);
  EXPECT_FALSE(s.checks.swing_clearance_ok);  // RH shuffles at 20 mm < 30 mm
}

TEST(GaitAnalysis, DutyFactorFromGrfThresholdMatchesTheContactFlag) {
  SyntheticGait g = trot();
  g.duty = 0.65;
  AnalysisOptions o = kOpt;
  o.contact_source = "grf";
  SyntheticRun r;
  r.gait = [g](double) { return g; };
  const GaitSummary s = analyze(make_telemetry(r), o);
  for (std::size_t leg = 0; leg < 4; ++leg) EXPECT_NEAR(s.legs[leg].duty_factor, 0.65, kTick / 1.2 + 1e-9);
  EXPECT_EQ(s.gait.name, GaitName::Trot);
}

TEST(GaitAnalysis, AFootThatNeverLiftsHasDutyFactorOneAndNoStrides) {
  SyntheticRun r;
  r.overrides.push_back({LH, 4.0, 16 * 60 + 1, true});
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  EXPECT_EQ(s.legs[LH].strides_in_window, 0);
  EXPECT_DOUBLE_EQ(s.legs[LH].duty_factor, 1.0);
  EXPECT_TRUE(std::isnan(s.legs[LH].stride_s));
  EXPECT_FALSE(s.checks.duty_factor_ok);
  EXPECT_FALSE(s.convergence.converged);  // no LH phase samples
}

TEST(GaitAnalysis, PaperRequirementsPassForTheProbesWalkAndFailForPaceAndInPhase) {
  const GaitSummary walk = analyze_gait(diagonal_sequence_walk());
  EXPECT_NEAR(walk.checks.lf_rf, 0.5, 0.01);
  EXPECT_NEAR(walk.checks.lh_rh, 0.5, 0.01);
  EXPECT_NEAR(walk.checks.rh_lag, 0.25, 0.01);  // RH touches down a quarter cycle after RF
  EXPECT_NEAR(walk.checks.lh_lag, 0.25, 0.01);
  EXPECT_TRUE(walk.checks.all) << "speed " << walk.motion.speed_mps;

  const GaitSummary p = analyze_gait(pace());
  EXPECT_TRUE(p.checks.lf_rf_alternate);
  EXPECT_TRUE(p.checks.lh_rh_alternate);
  EXPECT_FALSE(p.checks.rh_follows_rf);  // hind and fore together
  EXPECT_FALSE(p.checks.lh_follows_lf);

  const GaitSummary ls = analyze_gait(lateral_sequence_walk());
  EXPECT_NEAR(ls.checks.rh_lag, 0.75, 0.01);  // the hind leg leads: it "follows" by 0.75
  EXPECT_FALSE(ls.checks.rh_follows_rf);

  const GaitSummary in_phase = analyze_gait(pronk());
  EXPECT_FALSE(in_phase.checks.lf_rf_alternate);
  EXPECT_FALSE(in_phase.checks.all);
}

TEST(GaitAnalysis, DistanceAndSpeedFromTrunkX) {
  SyntheticRun r;
  r.speed_mps = 0.12;
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  EXPECT_NEAR(s.motion.distance_m, 0.12 * 16, 1e-9);
  EXPECT_NEAR(s.motion.speed_mps, 0.12, 1e-9);
  EXPECT_NEAR(s.motion.speed_window_s, 5.0, 1e-9);
  EXPECT_TRUE(s.checks.speed_ok);
}

TEST(GaitAnalysis, AFallIsDetectedByPitchByHeightAndAcrossTheRollWrap) {
  SyntheticRun pitch_fall;
  pitch_fall.pitch = [](double t) { return t < 10 ? 0.0 : std::max(-1.2, -0.2 * (t - 10)); };  // -0.5 at 12.5 s
  const GaitSummary a = analyze(make_telemetry(pitch_fall), kOpt);
  EXPECT_TRUE(a.stability.fell);
  EXPECT_EQ(a.stability.fall_cause, "pitch");
  EXPECT_NEAR(a.stability.fall_time_s, 12.5, kTick + 1e-9);
  EXPECT_FALSE(a.checks.no_fall);
  EXPECT_NEAR(a.stability.max_abs_pitch, 1.2, 1e-9);

  SyntheticRun sink;
  sink.z = [](double t) { return t < 4 ? 0.5 : t < 15 ? 0.38 : 0.07; };
  const GaitSummary b = analyze(make_telemetry(sink), kOpt);
  EXPECT_TRUE(b.stability.fell);
  EXPECT_EQ(b.stability.fall_cause, "z");
  EXPECT_NEAR(b.stability.fall_time_s, 15.0, kTick + 1e-9);

  // Roll near 2 pi is a small roll; roll near +-pi (flipped) is a fall whichever sign it reads.
  SyntheticRun wrap;
  wrap.roll = [](double t) { return t < 10 ? 2 * M_PI - 0.01 : -0.02; };
  const GaitSummary c = analyze(make_telemetry(wrap), kOpt);
  EXPECT_FALSE(c.stability.fell);
  EXPECT_NEAR(c.stability.max_abs_roll, 0.02, 1e-9);

  SyntheticRun flip;
  flip.roll = [](double t) { return t < 10 ? 0.0 : (static_cast<int>(t * 60) % 2 ? 3.13 : -3.13); };
  const GaitSummary d = analyze(make_telemetry(flip), kOpt);
  EXPECT_TRUE(d.stability.fell);
  EXPECT_EQ(d.stability.fall_cause, "roll");
  EXPECT_NEAR(d.stability.fall_time_s, 10.0, kTick + 1e-9);

  // The other ZYX triple of an upright, turned robot (roll pi, pitch pi) is not a fall.
  double r = 0, p = 0;
  canonical_roll_pitch(M_PI - 0.01, M_PI - 0.02, r, p);
  EXPECT_NEAR(r, -0.01, 1e-12);
  EXPECT_NEAR(p, 0.02, 1e-12);
}

TEST(GaitAnalysis, GammaStatisticsOverTheFinalWindowAndTheWholeRun) {
  SyntheticRun r;
  r.gamma = [](double t, int leg) {
    if (t < 4) return 0.08;
    if (t < 10) return 0.08 + 0.01 * (t - 4);
    return 0.15 + 0.01 * leg + 0.02 * std::sin(2 * M_PI * t);  // oscillates in a band after 10 s
  };
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  for (std::size_t leg = 0; leg < 4; ++leg) {
    const GammaStats& w = s.learning.final_window[leg];
    EXPECT_NEAR(w.mean, 0.15 + 0.01 * static_cast<double>(leg), 2e-3);
    EXPECT_NEAR(w.min, 0.13 + 0.01 * static_cast<double>(leg), 1e-3);
    EXPECT_NEAR(w.max, 0.17 + 0.01 * static_cast<double>(leg), 1e-3);
    EXPECT_NEAR(s.learning.running[leg].min, 0.08, 1e-9);
    EXPECT_LT(s.learning.running[leg].mean, w.mean);
  }
}

TEST(GaitAnalysis, PhaseSeriesHasOneRowPerRFStrideForPlotting) {
  const GaitSummary s = analyze_gait(diagonal_sequence_walk());
  ASSERT_GE(s.phase_series.size(), 10u);
  for (const auto& row : s.phase_series) {
    EXPECT_NEAR(row.rf_stride_s, 1.2, 1e-9);
    EXPECT_EQ(row.onsets[0], 1);
    EXPECT_NEAR(row.phase[0], 0.25, 0.01);
    EXPECT_NEAR(row.phase[1], 0.5, 0.01);
    EXPECT_NEAR(row.phase[2], 0.75, 0.01);
  }
}

TEST(GaitAnalysis, NoRunningPhaseMeansNothingToAnalyse) {
  SyntheticRun r;
  r.duration_s = 3;
  r.drop_s = 10;  // never dropped
  const GaitSummary s = analyze(make_telemetry(r), kOpt);
  EXPECT_FALSE(s.has_drop);
  EXPECT_FALSE(s.convergence.converged);
  EXPECT_EQ(s.gait.name, GaitName::Irregular);
}

TEST(GaitAnalysis, OptionsAreDeclaredOnceAndValidated) {
  const auto& table = analysis_param_table();
  EXPECT_DOUBLE_EQ(kOpt.debounce_s, 0.05);
  EXPECT_DOUBLE_EQ(kOpt.window_s, 5.0);
  EXPECT_DOUBLE_EQ(kOpt.max_phase_std, 0.05);
  EXPECT_DOUBLE_EQ(kOpt.fall_angle_rad, 0.5);
  AnalysisOptions o = kOpt;
  EXPECT_THROW(table.set(o, "debounce_s", "-1", "--set"), ParamError);
  EXPECT_THROW(table.set(o, "no_such_option", "1", "--set"), ParamError);
  o.hind_lag_min = 0.6;
  EXPECT_THROW(analyze(make_telemetry(SyntheticRun{}), o), ParamError);
}

}  // namespace
}  // namespace neuroloco::analysis
