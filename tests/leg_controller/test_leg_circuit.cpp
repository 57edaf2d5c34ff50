#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "leg_controller/cpg.hpp"
#include "leg_controller/leg_circuit.hpp"
#include "signal_tools.hpp"

namespace neuroloco {
namespace {

const ControllerParams kP = controller_param_table().defaults();
const JointMap kMap = joint_map_param_table().defaults();

// 600 steps in the air (no load): joint set points stay bounded and repeat at the CPG's own period.
TEST(LegCircuit, UnloadedSetPointsAreBoundedAndPeriodicAtTheCpgPeriod) {
  for (double mi : {0.05, 0.075, 0.10}) {
    ControllerParams p = kP;
    p.MI = mi;
    Cpg reference(p);
    std::vector<double> ref_o1;
    LegCircuit leg(p, kMap);
    std::vector<double> hip2, knee;
    for (int n = 0; n < 600; ++n) {
      reference.step(0, 0, 0);
      ref_o1.push_back(reference.o1());
      const LegOutput out = leg.step({});
      for (double q : out.q_cmd) ASSERT_TRUE(std::isfinite(q));
      // Bounded by the motor neurons' range mapped through the joint map.
      EXPECT_LE(std::abs(out.q_cmd[kHip2] - kMap.hip2_offset), std::abs(kMap.hip2_gain));
      EXPECT_LE(std::abs(out.q_cmd[kKnee] - kMap.knee_offset), std::abs(kMap.knee_gain));
      hip2.push_back(out.q_cmd[kHip2]);
      knee.push_back(out.q_cmd[kKnee]);
    }
    const double cpg_period = test::mean_period(ref_o1, 2);
    for (const auto* q : {&hip2, &knee}) {
      // Crossings of the signal's own mid level, past the start-up transient.
      const std::vector<double> tail(q->begin() + 150, q->end());
      double lo = tail[0], hi = tail[0];
      for (double x : tail) lo = std::min(lo, x), hi = std::max(hi, x);
      EXPECT_GT(hi - lo, 0.1) << "the joint moves";
      EXPECT_NEAR(test::mean_period(tail, 1, 0.5 * (lo + hi)), cpg_period, 0.02 * cpg_period) << "MI " << mi;
    }
  }
}

// With a walk-in the first walk_in_steps ticks after the drop run open loop (no feedback gain, nothing
// learned: the CPG runs as if unloaded); from then on the learner's gain acts, as with no walk-in.
TEST(LegCircuit, WalkInRunsOpenLoopForItsTicksThenTheLearnerActs) {
  ControllerParams p = kP;
  p.walk_in_steps = 30;
  LegCircuit walk_in(p, kMap), free(kP, kMap), paper(kP, kMap);
  LegInput loaded;
  loaded.grf = 150;
  loaded.phase = RunPhase::kRunning;
  std::vector<double> paper_gamma;
  for (int n = 0; n < 30; ++n) {
    const LegOutput a = walk_in.step(loaded), b = free.step({});
    paper_gamma.push_back(paper.step(loaded).gamma1);
    EXPECT_EQ(a.o1, b.o1) << n;
    EXPECT_EQ(a.gamma1, 0.0) << n;
    EXPECT_EQ(a.k_fast, 0.0) << n;
  }
  EXPECT_EQ(paper_gamma[0], kP.M);  // without a walk-in the gain acts from the first tick after the drop
  const LegOutput first = walk_in.step(loaded);
  EXPECT_EQ(first.gamma1, kP.M);  // the learner starts where it would have at the drop
  EXPECT_NE(walk_in.step(loaded).k_fast, 0.0);
}

// The imposed mode runs open loop after the drop too: whatever the foot feels, the circuit's outputs are those
// of an unloaded circuit, with no gain and nothing learned; the paper's mode, given the same load, departs.
TEST(LegCircuit, ImposedModeIgnoresTheGroundForceAfterTheDrop) {
  ControllerParams p = kP;
  p.mode = "imposed";
  LegCircuit imposed(p, kMap), free(p, kMap), paper(kP, kMap);
  LegInput loaded;
  loaded.grf = 150;
  loaded.phase = RunPhase::kRunning;
  bool paper_departs = false;
  for (int n = 0; n < 300; ++n) {
    const LegOutput a = imposed.step(loaded), b = free.step({}), c = paper.step(loaded);
    ASSERT_EQ(a.o1, b.o1) << n;
    ASSERT_EQ(a.q_cmd, b.q_cmd) << n;
    EXPECT_EQ(a.gamma1, 0.0) << n;
    EXPECT_EQ(a.k_fast, 0.0) << n;
    EXPECT_EQ(a.k_slow, 0.0) << n;
    paper_departs = paper_departs || c.o1 != a.o1;
  }
  EXPECT_TRUE(paper_departs);
}

// The imposed mode's start ramp: while held the legs stand still (v = 0), and after the drop the joint swing
// grows over start_ramp_steps ticks to the full stride of a circuit without the ramp.
// In either mode (the paper's too: its feedback is nothing without a load).
TEST(LegCircuit, StartRampStandsWhileHeldThenGrowsToTheFullStride) {
  for (const char* mode : {"imposed", "paper"}) {
  SCOPED_TRACE(mode);
  ControllerParams p = kP;
  p.mode = mode;
  ControllerParams ramped = p;
  ramped.start_ramp_steps = 60;
  LegCircuit full(p, kMap), ramp(ramped, kMap);
  LegInput held, running;
  running.phase = RunPhase::kRunning;
  std::array<double, 3> first{};
  double held_motion = 0;
  for (int n = 0; n < 120; ++n) {
    const LegOutput a = ramp.step(held);
    full.step(held);
    if (n == 20) first = a.q_cmd;
    if (n > 20) held_motion = std::max(held_motion, std::abs(a.q_cmd[1] - first[1]) + std::abs(a.q_cmd[2] - first[2]));
  }
  EXPECT_LT(held_motion, 1e-9);  // standing
  // The hip2 swing, peak to peak, over a window of the ramp and after it.
  auto swing = [&](int ticks, LegCircuit& c) {
    double lo = 1e9, hi = -1e9;
    for (int n = 0; n < ticks; ++n) {
      const double q = c.step(running).q_cmd[1];
      lo = std::min(lo, q);
      hi = std::max(hi, q);
    }
    return hi - lo;
  };
  const double early = swing(20, ramp);  // ticks 1-20 of the ramp: a third of v at most
  swing(180, ramp);                      // the rest of the ramp, and beyond
  swing(200, full);                      // as many running ticks
  const double after = swing(120, ramp), reference = swing(120, full);
  EXPECT_GT(after, 0.1);
  EXPECT_NEAR(after, reference, 1e-6);
  EXPECT_LT(early, 0.5 * after);
  }
}

// While held, no feedback reaches the CPG and nothing is learned, whatever the foot feels.
TEST(LegCircuit, HeldPhaseHasNoFeedbackAndNoLearning) {
  LegCircuit loaded(kP, kMap), free(kP, kMap);
  for (int n = 0; n < 200; ++n) {
    LegInput in;
    in.grf = 150;
    const LegOutput a = loaded.step(in), b = free.step({});
    EXPECT_EQ(a.o1, b.o1);
    EXPECT_EQ(a.gamma1, 0.0);
    EXPECT_EQ(a.k_fast, 0.0);
    EXPECT_EQ(a.k_slow, 0.0);
  }
}

// After the drop the learned gain starts at M, and the ground force feeds the CPG (Eq. 1).
TEST(LegCircuit, RunningPhaseFeedsBackAndLearns) {
  LegCircuit leg(kP, kMap);
  LegInput in;
  in.phase = RunPhase::kRunning;
  in.grf = kP.grf_norm;
  LegOutput first = leg.step(in);
  EXPECT_DOUBLE_EQ(first.gamma1, kP.M);
  EXPECT_DOUBLE_EQ(first.gamma2, kP.M + 0.005);
  LegOutput out;
  for (int n = 0; n < 100; ++n) out = leg.step(in);
  EXPECT_NE(out.k_fast, 0.0);
  EXPECT_GT(out.F, 0.99);  // the low-pass has settled on GRF / grf_norm = 1
  // e = F_r - F_e > 0: a foot loaded more than the forward model expects (F_e <= 0.547) raises the gain.
  EXPECT_GT(out.gamma1, kP.M + 0.05);
  // A leg that feels nothing where stance is expected lowers it.
  LegCircuit air(kP, kMap);
  LegInput none;
  none.phase = RunPhase::kRunning;
  for (int n = 0; n < 100; ++n) out = air.step(none);
  EXPECT_LT(out.gamma1, kP.M - 0.01);

  ControllerParams fixed = kP;
  fixed.learning = false;
  LegCircuit f(fixed, kMap);
  for (int n = 0; n < 100; ++n) out = f.step(in);
  EXPECT_DOUBLE_EQ(out.gamma1, kP.fixed_gamma);
  EXPECT_EQ(out.k_fast, 0.0);
}

// The mechanism of self-organisation (Eq. 1 with the learner): a leg whose foot is loaded in a rhythm slower
// than its own CPG locks onto that rhythm; the legs of the robot couple this way, through the body.
TEST(LegCircuit, CpgEntrainsToAPeriodicGroundLoad) {
  for (int load_period : {57, 60, 66}) {  // steps; the free CPG period is 53.4 at MI 0.075
    LegCircuit leg(kP, kMap);
    std::vector<double> o1;
    for (int n = 0; n < 1800; ++n) {
      LegInput in;
      in.phase = RunPhase::kRunning;
      const double ph = static_cast<double>(n % load_period) / load_period;
      in.grf = ph < 0.6 ? kP.grf_norm * std::sin(M_PI * ph / 0.6) : 0.0;
      o1.push_back(leg.step(in).o1);
    }
    const std::vector<double> tail(o1.begin() + 900, o1.end());
    EXPECT_NEAR(test::mean_period(tail, 1), load_period, 0.5) << "load period " << load_period;
  }
}

// The reflex command enters the hip2 and knee motor neurons (Eq. 3) in the same step (they are its layer).
TEST(LegCircuit, ReflexShiftsHip2AndKneeMotorNeurons) {
  LegCircuit plain(kP, kMap), reflexed(kP, kMap);
  LegInput in;
  in.rfx_hip2 = -0.3;
  in.rfx_knee = 0.4;
  for (int n = 0; n < 50; ++n) {
    const LegOutput a = plain.step({}), b = reflexed.step(in);
    EXPECT_EQ(a.mn[kHip1], b.mn[kHip1]);
    EXPECT_LT(b.mn[kHip2], a.mn[kHip2]);
    EXPECT_GT(b.mn[kKnee], a.mn[kKnee]);
  }
}

TEST(LegCircuit, RejectsNonFiniteInputsWithoutThrowing) {
  LegCircuit leg(kP, kMap);
  LegInput in;
  in.phase = RunPhase::kRunning;
  in.grf = 100;
  leg.step(in);
  in.grf = std::numeric_limits<double>::quiet_NaN();
  in.rfx_knee = std::numeric_limits<double>::infinity();
  LegOutput out;
  EXPECT_NO_THROW(out = leg.step(in));
  EXPECT_EQ(out.rejected, 2u);
  for (double q : out.q_cmd) EXPECT_TRUE(std::isfinite(q));
  EXPECT_TRUE(std::isfinite(out.F));
}

TEST(LegCircuit, ResetReturnsToTheInitialState) {
  LegCircuit leg(kP, kMap), fresh(kP, kMap);
  LegInput in;
  in.phase = RunPhase::kRunning;
  in.grf = 120;
  for (int n = 0; n < 333; ++n) leg.step(in);
  leg.reset();
  for (int n = 0; n < 100; ++n) {
    const LegOutput a = leg.step(in), b = fresh.step(in);
    EXPECT_EQ(a.q_cmd, b.q_cmd);
    EXPECT_EQ(a.gamma1, b.gamma1);
  }
}

TEST(LegCircuit, RefusesInvalidParameters) {
  ControllerParams p = kP;
  p.MI = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(LegCircuit(p, kMap), ParamError);
  JointMap m = kMap;
  m.knee_floor = 2;
  EXPECT_THROW(LegCircuit(kP, m), ParamError);
}

// The knee floor makes the lower part of the knee's cycle one flat set point.
TEST(JointMap, KneeFloorFlattensTheStancePart) {
  JointMap m = kMap;
  m.knee_floor = 0.0;
  // No reflex (knee_cpg = mn_knee): outputs below the floor give one set point.
  EXPECT_EQ(map_to_joints(m, {0, 0, -0.7}, -0.7)[kKnee], map_to_joints(m, {0, 0, -0.1}, -0.1)[kKnee]);
  EXPECT_LT(map_to_joints(m, {0, 0, 0.0}, 0.0)[kKnee], map_to_joints(m, {0, 0, 0.5}, 0.5)[kKnee]);
  EXPECT_EQ(map_to_joints(kMap, {0.1, 0.2, 0.3}, 0.3), (std::array<double, 3>{0.1, -0.2, 0.8}));
}

// Under the floor (stance) a reflex still moves the knee: its share of the neuron's output comes on top of the
// floored CPG part, so an extension command (negative) extends a leg in stance.
TEST(JointMap, ReflexActsBelowTheKneeFloor) {
  JointMap m = kMap;
  m.knee_floor = 0.0;
  m.reflex_below_floor = true;
  const double stance = map_to_joints(m, {0, 0, -0.5}, -0.5)[kKnee];
  const double extended = map_to_joints(m, {0, 0, -0.7}, -0.5)[kKnee];  // the reflex lowered the neuron by 0.2
  const double flexed = map_to_joints(m, {0, 0, -0.3}, -0.5)[kKnee];
  EXPECT_NEAR(extended, stance - 0.2 * m.knee_gain, 1e-12);
  EXPECT_NEAR(flexed, stance + 0.2 * m.knee_gain, 1e-12);

  // Through the whole circuit: a leg with a floor, held in stance, extends under an extension reflex.
  JointMap floored = kMap;
  floored.reflex_below_floor = true;
  floored.knee_floor = 0.5;  // above the knee neuron's range: the CPG part is always floored
  LegCircuit plain(kP, floored), reflexed(kP, floored);
  LegInput in;
  in.rfx_knee = -0.3;
  for (int n = 0; n < 60; ++n) {
    const double a = plain.step({}).q_cmd[kKnee], b = reflexed.step(in).q_cmd[kKnee];
    if (n > 2) {
      EXPECT_LT(b, a - 0.05) << "step " << n;
    }
  }
  // The plain floor clips the reflex's extension away in stance.
  floored.reflex_below_floor = false;
  LegCircuit plain2(kP, floored), reflexed2(kP, floored);
  for (int n = 0; n < 60; ++n) EXPECT_EQ(plain2.step({}).q_cmd[kKnee], reflexed2.step(in).q_cmd[kKnee]);
}

TEST(JointMap, HindLegsTakeTheirOwnShiftsAndForeLegsTheSharedMap) {
  JointMap m = kMap;
  m.knee_floor = -0.05;
  m.hind_hip2_shift = -0.1;
  m.hind_hip2_gain_delta = 0.05;
  m.hind_knee_floor_delta = 0.02;
  joint_map_param_table().check(m);
  for (int leg : {0, 2}) {  // RF, LF
    const JointMap f = joint_map_for_leg(m, leg);
    EXPECT_DOUBLE_EQ(f.hip2_offset, m.hip2_offset);
    EXPECT_DOUBLE_EQ(f.hip2_gain, m.hip2_gain);
    EXPECT_DOUBLE_EQ(f.knee_floor, m.knee_floor);
    EXPECT_EQ(f.hind_hip2_shift, 0.0);
  }
  for (int leg : {1, 3}) {  // RH, LH
    const JointMap h = joint_map_for_leg(m, leg);
    EXPECT_DOUBLE_EQ(h.hip2_offset, m.hip2_offset - 0.1);
    EXPECT_DOUBLE_EQ(h.hip2_gain, m.hip2_gain + 0.05);
    EXPECT_DOUBLE_EQ(h.knee_floor, -0.03);
    EXPECT_DOUBLE_EQ(h.knee_offset, m.knee_offset);
    EXPECT_EQ(h.hind_knee_floor_delta, 0.0);
  }
  m.hind_knee_floor_delta = 1.0;  // the hind floor would be 0.95: allowed; 1.5 past the range is refused
  EXPECT_NO_THROW(joint_map_param_table().check(m));
  m.knee_floor = 0.5;
  EXPECT_THROW(joint_map_param_table().check(m), ParamError);
}

}  // namespace
}  // namespace neuroloco

namespace neuroloco {
namespace {

ControllerParams with_feedback(const std::string& name) {
  ControllerParams p = kP;
  p.feedback = name;
  return p;
}

LegInput loaded(double grf, double force) {
  LegInput in;
  in.grf = grf;
  in.force = force;
  in.phase = RunPhase::kRunning;
  return in;
}

// lab_code's Eq. 1 takes cos and sin of the outputs: one step from a known state, computed by hand.
TEST(FeedbackVariants, LabCodeTakesTheCosineAndSineOfTheOutputs) {
  Cpg a(kP, 0.3, -0.6), b(kP, 0.3, -0.6);
  a.step(0.2, 0.25, 0.8, Cpg::Terms::kOutputs);
  b.step(0.2, 0.25, 0.8);
  const double w12 = kP.MI + kP.w_cross;
  EXPECT_DOUBLE_EQ(a.a1(), kP.w_self * 0.3 + w12 * -0.6 + kP.cpg_bias - 0.2 * 0.8 * std::cos(0.3));
  EXPECT_DOUBLE_EQ(a.a2(), kP.w_self * -0.6 - w12 * 0.3 + kP.cpg_bias - 0.25 * 0.8 * std::sin(-0.6));
  EXPECT_DOUBLE_EQ(b.a1(), kP.w_self * 0.3 + w12 * -0.6 + kP.cpg_bias - 0.2 * 0.8 * std::cos(std::atanh(0.3)));
}

// lab_code's F is the pre-processing neuron of the low-passed 3-D force: near 0 or near 1, with hysteresis (on
// above about 0.16 of lab_force_norm, off below about 0.08), and blind to the vertical force it is not given.
TEST(FeedbackVariants, LabCodeForceIsAContactSwitchWithHysteresis) {
  const ControllerParams p = with_feedback("lab_code");
  auto settle = [&](LegCircuit& leg, double force) {
    LegOutput out;
    for (int n = 0; n < 60; ++n) out = leg.step(loaded(500, force));  // the vertical force is not used
    return out.F;
  };
  LegCircuit leg(p, kMap);
  EXPECT_LT(settle(leg, 0.0), 0.01);
  EXPECT_LT(settle(leg, 0.12 * p.lab_force_norm), 0.05) << "off stays off between the thresholds";
  EXPECT_GT(settle(leg, 0.5 * p.lab_force_norm), 0.99);
  EXPECT_GT(settle(leg, 0.12 * p.lab_force_norm), 0.95) << "on stays on between the thresholds";
  EXPECT_LT(settle(leg, 0.05 * p.lab_force_norm), 0.01);
}

// lab_code learns from the excess of the force only, e = max(F - F_e, 0) >= 0: its gain never falls below the
// learner's baseline M, where the paper's learner, with the force below the expected one in the air, lowers it.
TEST(FeedbackVariants, LabCodeLearnsOnlyFromTheExcessOfTheForce) {
  LegCircuit lab(with_feedback("lab_code"), kMap), paper(kP, kMap);
  double lab_min = 1e9, paper_min = 1e9;
  for (int n = 0; n < 300; ++n) {
    const double force = n % 40 < 20 ? 0.0 : 150.0;  // in the air half of the time
    lab_min = std::min(lab_min, lab.step(loaded(force, force)).gamma1);
    paper_min = std::min(paper_min, paper.step(loaded(force, force)).gamma1);
  }
  EXPECT_GE(lab_min, kP.M);
  EXPECT_LT(paper_min, kP.M);
}

// The reset of phase_reset: the activities set to the point of the reset phase, (1, 0) at phase 0 as in the lab's
// code, under the feedback terms.
TEST(FeedbackVariants, PhaseResetSetsTheActivitiesUnderTheFeedbackTerms) {
  Cpg c(kP, 0.3, -0.6), d(kP, 0.3, -0.6);
  c.step(0.2, 0.25, 0.8, Cpg::Terms::kActivities, true);
  EXPECT_DOUBLE_EQ(c.a1(), 1.0 - 0.2 * 0.8 * std::cos(std::atanh(0.3)));
  EXPECT_DOUBLE_EQ(c.a2(), 0.0 - 0.25 * 0.8 * std::sin(std::atanh(-0.6)));
  d.step(0, 0, 0, Cpg::Terms::kActivities, true, 1.2);
  EXPECT_NEAR(std::atan2(-d.a2(), d.a1()), 1.2, 1e-12);
  EXPECT_NEAR(std::hypot(d.a1(), d.a2()), 1.0, 1e-12);
}

// phase_reset resets the CPG at the tick the low-passed vertical force rises through reset_force, and only then:
// before it the leg is the paper's, and while the force stays up the CPG cycles on; a held leg is never reset.
TEST(FeedbackVariants, PhaseResetActsAtTheTouchdownOnly) {
  const ControllerParams p = with_feedback("phase_reset");
  LegCircuit held_leg(p, kMap), held_paper(kP, kMap);
  LegInput held = loaded(400, 400);
  held.phase = RunPhase::kHeld;
  for (int n = 0; n < 40; ++n) ASSERT_DOUBLE_EQ(held_leg.step(held).o1, held_paper.step(held).o1) << n;

  LegCircuit leg(p, kMap), paper(kP, kMap);
  LegOutput before;
  for (int n = 0; n < 37; ++n) {
    const LegOutput a = leg.step(loaded(0, 0));
    before = paper.step(loaded(0, 0));
    ASSERT_DOUBLE_EQ(a.o1, before.o1) << n;
  }
  // The touchdown: (1 - grf_lowpass) 50 N / grf_norm = 0.22 is above reset_force / grf_norm = 0.10.
  const LegOutput touch = leg.step(loaded(50, 50));
  ASSERT_GT(touch.F * p.grf_norm, p.reset_force);
  const double r = p.reset_phase;
  EXPECT_NEAR(touch.o1, std::tanh(std::cos(r) - touch.gamma1 * touch.F * std::cos(std::atanh(before.o1))), 1e-9);
  EXPECT_NEAR(touch.o2, std::tanh(-std::sin(r) - touch.gamma2 * touch.F * std::sin(std::atanh(before.o2))), 1e-9);
  double lo = 1, hi = -1;
  for (int n = 0; n < 120; ++n) {
    const double o1 = leg.step(loaded(50, 50)).o1;
    lo = std::min(lo, o1), hi = std::max(hi, o1);
  }
  EXPECT_GT(hi - lo, 1.0) << "the CPG cycles on under a steady load: it is not reset again";
}

// tegotae: unloaded, the CPG runs as the free oscillator; under a strong steady load Owaki's rule stops it where
// the load's slowing balances its own rotation, on the side of the lift-off where cos(phi) > 0; and the rule
// does not act while held.
TEST(FeedbackVariants, TegotaeHoldsALoadedLegBeforeItsLiftOff) {
  ControllerParams p = with_feedback("tegotae");
  p.learning = false;  // sigma = tegotae_sigma
  LegCircuit teg(p, kMap), free(kP, kMap);
  for (int n = 0; n < 200; ++n) EXPECT_DOUBLE_EQ(teg.step(loaded(0, 0)).o1, free.step({}).o1) << n;
  LegCircuit held_leg(p, kMap), held_free(kP, kMap);
  LegInput held = loaded(1000, 1000);
  held.phase = RunPhase::kHeld;
  for (int n = 0; n < 50; ++n) EXPECT_DOUBLE_EQ(held_leg.step(held).o1, held_free.step({}).o1) << n;
  LegCircuit leg(p, kMap);
  LegOutput out;
  for (int n = 0; n < 600; ++n) out = leg.step(loaded(p.grf_norm, 0));
  std::vector<double> phase;
  for (int n = 0; n < 60; ++n) {
    out = leg.step(loaded(p.grf_norm, 0));
    phase.push_back(std::atan2(-out.o2, out.o1));
  }
  for (double ph : phase) {
    EXPECT_NEAR(ph, phase.front(), 1e-3) << "stopped on its cycle";
    EXPECT_GT(std::cos(ph - p.tegotae_offset), 0.0);
  }
}

// touchdown_hold (not in the paper): a foot that lands while the knee is extending keeps the knee's set point at
// its value at the touchdown, through a bounce, until the CPG flexes the knee past it again; nothing else of the
// leg changes, and a held leg, or one that has not landed, is the plain one, set point for set point.
TEST(TouchdownHold, AnEarlyLandingKeepsTheKneeUntilTheCpgFlexesItAgain) {
  ControllerParams p = kP;
  p.touchdown_hold = true;
  LegCircuit hold(p, kMap), plain(kP, kMap);
  LegInput held = loaded(400, 400);
  held.phase = RunPhase::kHeld;
  for (int n = 0; n < 60; ++n) ASSERT_EQ(hold.step(held).q_cmd, plain.step(held).q_cmd) << "held, tick " << n;

  LegInput in;
  in.phase = RunPhase::kRunning;  // unloaded: F = 0
  double lo = 1e9, hi = -1e9, prev = 0;
  LegOutput a, b;
  for (int n = 0; n < 300; ++n) {
    a = hold.step(in), b = plain.step(in);
    ASSERT_EQ(a.q_cmd, b.q_cmd) << "unloaded, tick " << n;
    if (n >= 150) lo = std::min(lo, b.q_cmd[kKnee]), hi = std::max(hi, b.q_cmd[kKnee]);
  }
  ASSERT_GT(hi - lo, 0.2) << "the knee swings";
  // On to a tick in the middle of the knee's extension (its set point falling, above the middle of its range).
  for (int n = 0; n < 200; ++n) {
    prev = b.q_cmd[kKnee];
    a = hold.step(in), b = plain.step(in);
    ASSERT_EQ(a.q_cmd, b.q_cmd);
    if (b.q_cmd[kKnee] < prev - 1e-3 && b.q_cmd[kKnee] > 0.5 * (lo + hi)) break;
  }
  ASSERT_GT(b.q_cmd[kKnee], 0.5 * (lo + hi));

  // The touchdown: (1 - grf_lowpass) 50 N / grf_norm = 0.22 is above reset_force / grf_norm = 0.10.
  in.grf = in.force = 50;
  a = hold.step(in), b = plain.step(in);
  ASSERT_EQ(a.q_cmd, b.q_cmd) << "the touchdown's own tick";
  const double touch = a.q_cmd[kKnee];
  bool plain_went_below = false;
  for (int n = 0; n < 8; ++n) {
    a = hold.step(in), b = plain.step(in);
    EXPECT_GE(a.q_cmd[kKnee], touch - 1e-12) << "held at the touchdown's value, tick " << n;
    EXPECT_EQ(a.q_cmd[kHip1], b.q_cmd[kHip1]);
    EXPECT_EQ(a.q_cmd[kHip2], b.q_cmd[kHip2]);
    EXPECT_EQ(a.o1, b.o1) << "the circuit itself is unchanged";
    plain_went_below = plain_went_below || b.q_cmd[kKnee] < touch - 0.01;
  }
  EXPECT_TRUE(plain_went_below) << "without the hold the knee goes on extending";

  // A bounce on the step's edge, the force gone for three ticks and back: the hold keeps the first touchdown's value.
  for (const double grf : {0.0, 0.0, 0.0, 50.0, 50.0, 50.0}) {
    in.grf = in.force = grf;
    a = hold.step(in), b = plain.step(in);
    EXPECT_GE(a.q_cmd[kKnee], touch - 1e-12) << "a bounce, grf " << grf;
  }
  // The CPG's next flexion passes the held value: from then on the leg is the plain one again.
  in.grf = in.force = 0;
  int n = 0;
  for (; n < 400; ++n) {
    a = hold.step(in), b = plain.step(in);
    if (b.q_cmd[kKnee] > touch) break;
    EXPECT_GE(a.q_cmd[kKnee], touch - 1e-12) << "still held, tick " << n;
  }
  ASSERT_LT(n, 400) << "the knee flexes again";
  EXPECT_EQ(a.q_cmd, b.q_cmd);
  for (n = 0; n < 60; ++n) ASSERT_EQ(hold.step(in).q_cmd, plain.step(in).q_cmd) << "after the hold, tick " << n;
}

// The stumble reflex (not in the paper): a contact while the leg swings (the knee neuron's CPG part above the knee
// floor by the margin) adds stumble_knee of knee flexion and stumble_hip2 of hip2 at once, which then decay by the
// retention per tick; the circuit itself is unchanged. A contact in stance, a held leg and an unloaded one are the
// plain leg, set point for set point.
TEST(StumbleReflex, AContactInSwingLiftsTheFootAndThenDecays) {
  JointMap map = kMap;
  map.knee_floor = 0.0;  // the knee's lower half of its cycle is the stance
  ControllerParams p = kP;
  p.stumble_knee = 0.5;
  p.stumble_hip2 = 0.1;
  p.stumble_force = 20;
  p.stumble_swing_margin = 0.01;
  p.stumble_retention = 0.8;
  LegCircuit st(p, map), plain(kP, map), ref(kP, map);
  LegInput held = loaded(400, 400);
  held.phase = RunPhase::kHeld;
  for (int n = 0; n < 60; ++n) {
    ASSERT_EQ(st.step(held).q_cmd, plain.step(held).q_cmd) << "held, tick " << n;
    ref.step(held);
  }
  // The plain leg's knee, tick by tick (the 3-D force does not enter the paper's circuit).
  const double floor_q = map.knee_offset + map.knee_gain * map.knee_floor;
  LegInput in = loaded(0, 0);
  std::vector<double> knee;
  for (int n = 0; n < 300; ++n) knee.push_back(ref.step(in).q_cmd[kKnee]);
  LegOutput a, b;
  int stance_contacts = 0;
  double hi = floor_q;
  for (int n = 0; n < 300; ++n) {
    // A foot force of 200 N while the knee is at its floor (stance) does not fire the reflex.
    const bool stance = knee[n] <= floor_q + 1e-12;
    in.force = stance ? 200 : 0;
    stance_contacts += stance;
    a = st.step(in), b = plain.step(in);
    ASSERT_EQ(a.q_cmd, b.q_cmd) << "tick " << n;
    hi = std::max(hi, b.q_cmd[kKnee]);
  }
  ASSERT_GT(stance_contacts, 50);
  EXPECT_EQ(st.stumbles(), 0u);
  // On to the middle of a swing's flexion, beyond the margin above the floor.
  const double swing_q = 0.5 * (floor_q + hi);
  ASSERT_GT(swing_q, floor_q + map.knee_gain * p.stumble_swing_margin);
  in.force = 0;
  for (int n = 0; n < 200 && b.q_cmd[kKnee] < swing_q; ++n) a = st.step(in), b = plain.step(in);
  ASSERT_GE(b.q_cmd[kKnee], swing_q);
  ASSERT_EQ(a.q_cmd, b.q_cmd);

  // The stumble: 30 N of foot force (above stumble_force) for one tick, then none.
  in.force = 30;
  a = st.step(in), b = plain.step(in);
  EXPECT_EQ(st.stumbles(), 1u);
  EXPECT_NEAR(a.q_cmd[kKnee] - b.q_cmd[kKnee], 0.5, 1e-12);
  EXPECT_NEAR(a.q_cmd[kHip2] - b.q_cmd[kHip2], 0.1, 1e-12);
  EXPECT_EQ(a.q_cmd[kHip1], b.q_cmd[kHip1]);
  in.force = 0;
  double s = 1.0;
  for (int n = 0; n < 20; ++n) {
    a = st.step(in), b = plain.step(in);
    s *= 0.8;
    EXPECT_NEAR(a.q_cmd[kKnee] - b.q_cmd[kKnee], 0.5 * s, 1e-12) << "decaying, tick " << n;
    EXPECT_NEAR(a.q_cmd[kHip2] - b.q_cmd[kHip2], 0.1 * s, 1e-12);
    EXPECT_EQ(a.o1, b.o1) << "the circuit itself is unchanged";
  }
  EXPECT_EQ(st.stumbles(), 1u);
}

}  // namespace
}  // namespace neuroloco
