#include "leg_controller/leg_circuit.hpp"

#include <algorithm>
#include <cmath>

namespace neuroloco {

static const ControllerParams& checked(const ControllerParams& p) {
  controller_param_table().check(p);
  return p;
}
static const JointMap& checked(const JointMap& m) {
  joint_map_param_table().check(m);
  return m;
}

LegCircuit::LegCircuit(const ControllerParams& p, const JointMap& map)
    : LegCircuit(p, map, p.cpg_init_o1, p.cpg_init_o2) {}

LegCircuit::LegCircuit(const ControllerParams& p, const JointMap& map, double o1, double o2)
    : p_(checked(p)),
      map_(checked(map)),
      init_o1_(o1),
      init_o2_(o2),
      imposed_(p_.mode == "imposed"),
      cpg_(p_, o1, o2),
      pcpg_(p_),
      psn_(p_),
      mn_(p_),
      fm_(p_),
      learner_(p_) {}

void LegCircuit::reset() {
  cpg_ = Cpg(p_, init_o1_, init_o2_);
  pcpg_ = Pcpg(p_);
  psn_ = PhaseSwitchingNetwork(p_);
  vrn_hip2_.reset();
  vrn_knee_.reset();
  mn_ = MotorNeurons(p_);
  fm_ = ForwardModel(p_);
  learner_ = DualRateLearner(p_);
  F_ = 0;
  rejected_ = 0;
  running_steps_ = 0;
  ramp_steps_ = 0;
}

LegOutput LegCircuit::step(const LegInput& in) {
  // Sensory input: F(n) = low-pass of max(0, GRF) / grf_norm. A non-finite force keeps the previous F.
  if (std::isfinite(in.grf))
    F_ = (1.0 - p_.grf_lowpass) * std::max(0.0, in.grf) / p_.grf_norm + p_.grf_lowpass * F_;
  else
    ++rejected_;
  double rfx_hip2 = in.rfx_hip2, rfx_knee = in.rfx_knee;
  if (!std::isfinite(rfx_hip2) || !std::isfinite(rfx_knee)) {
    rfx_hip2 = rfx_knee = 0;
    ++rejected_;
  }

  // The feedback is on after the drop, in the paper's mode only, and after walk_in_steps ticks of open loop
  // (0 in the paper's experiment). The imposed mode stays open loop throughout.
  const bool running = in.phase == RunPhase::kRunning && !imposed_ && running_steps_ >= p_.walk_in_steps;
  if (in.phase == RunPhase::kRunning && running_steps_ < p_.walk_in_steps) ++running_steps_;
  // Feedback gains in force at step n: none while held; after the drop the learner's (Eq. 5) or a fixed one.
  double g1 = 0, g2 = 0;
  if (running) {
    g1 = p_.learning ? learner_.gamma1() : p_.fixed_gamma;
    g2 = g1 + p_.gamma2_offset;
  }

  // Discrete-time network: each layer's outputs at n+1 come from the outputs of the layer below at n, so the
  // layers are updated from the last one back to the first.
  mn_.step(vrn_hip2_.output(), vrn_knee_.output(), rfx_hip2, rfx_knee);  // Eq. 3
  // The imposed mode's start from standing: v held at 0 until the drop, then raised over start_ramp_steps.
  double v = p_.v;
  if (imposed_ && p_.start_ramp_steps > 0) {
    if (in.phase == RunPhase::kRunning && ramp_steps_ < p_.start_ramp_steps) ++ramp_steps_;
    v *= ramp_steps_ / p_.start_ramp_steps;
  }
  vrn_hip2_.step(psn_.hip2_signal(), v);
  vrn_knee_.step(psn_.knee_signal(), v);
  psn_.step(pcpg_.out1(), pcpg_.out2(), p_.d);
  pcpg_.step(cpg_.o1(), cpg_.o2());  // Eq. 2
  cpg_.step(g1, g2, F_);             // Eq. 1

  // Learning (Eq. 4 and 5): e(n) = F_r(n) - F_e(n), then the forward model predicts F_e(n+1) from the knee.
  const double fe = fm_.expected();
  if (running && p_.learning) learner_.step(F_ - fe);
  fm_.step(mn_.knee());

  LegOutput out;
  out.mn = mn_.outputs();
  out.q_cmd = map_to_joints(map_, out.mn, mn_.knee_cpg());
  out.o1 = cpg_.o1();
  out.o2 = cpg_.o2();
  out.pcpg1 = pcpg_.out1();
  out.pcpg2 = pcpg_.out2();
  out.F = F_;
  out.fe = fe;
  out.gamma1 = g1;
  out.gamma2 = g2;
  out.k_fast = learner_.fast();
  out.k_slow = learner_.slow();
  out.rejected = rejected_;
  return out;
}

}  // namespace neuroloco
