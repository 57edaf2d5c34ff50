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

namespace {
LegCircuit::Feedback feedback_of(const std::string& name) {
  if (name == "lab_code") return LegCircuit::Feedback::kLabCode;
  if (name == "phase_reset") return LegCircuit::Feedback::kPhaseReset;
  if (name == "tegotae") return LegCircuit::Feedback::kTegotae;
  return LegCircuit::Feedback::kPaper;
}
}  // namespace

LegCircuit::LegCircuit(const ControllerParams& p, const JointMap& map, double o1, double o2, double dt)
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
      learner_(p_),
      feedback_(feedback_of(p_.feedback)),
      dt_(dt) {}

void LegCircuit::reset() {
  cpg_ = Cpg(p_, init_o1_, init_o2_);
  pcpg_ = Pcpg(p_);
  psn_ = PhaseSwitchingNetwork(p_);
  vrn_hip2_.reset();
  vrn_knee_.reset();
  mn_ = MotorNeurons(p_);
  fm_ = ForwardModel(p_);
  learner_ = DualRateLearner(p_);
  F_ = lab_lp_ = lab_np_ = 0;
  rejected_ = 0;
  running_steps_ = 0;
  ramp_steps_ = 0;
  in_contact_ = holding_ = false;
  knee_hold_ = -1.0;
  stumble_ = 0;
  stumbles_ = 0;
}

// The lab's pre-processing neuron (sunzhon/dfrl, neuralpreprocessing.cpp: NP, setUp(20.0, 7.2, -6.0)): a logistic
// neuron with a self-connection, o(n+1) = 1 / (1 + exp(-(20 x(n) + 7.2 o(n) - 6))). Its hysteresis makes it close
// to a contact switch: it turns on above x of about 0.16 and off below about 0.08.
static double preprocessing_neuron(double x, double o) { return 1.0 / (1.0 + std::exp(-(20.0 * x + 7.2 * o - 6.0))); }

double LegCircuit::sense(const LegInput& in) {
  if (feedback_ == Feedback::kLabCode) {
    // The lab's: the 3-D foot force over lab_force_norm, low-passed with the weight on the new sample, then its
    // pre-processing neuron. A non-finite force keeps the previous values.
    if (std::isfinite(in.force)) {
      lab_lp_ = p_.lab_force_lowpass * std::max(0.0, in.force) / p_.lab_force_norm + (1.0 - p_.lab_force_lowpass) * lab_lp_;
      lab_np_ = preprocessing_neuron(lab_lp_, lab_np_);
    } else {
      ++rejected_;
    }
    return lab_np_;
  }
  // The paper's: F(n) = low-pass of max(0, GRF) / grf_norm. A non-finite force keeps the previous F.
  if (std::isfinite(in.grf))
    F_ = (1.0 - p_.grf_lowpass) * std::max(0.0, in.grf) / p_.grf_norm + p_.grf_lowpass * F_;
  else
    ++rejected_;
  return F_;
}

LegOutput LegCircuit::step(const LegInput& in) {
  const double F_before = F_;
  const double F = sense(in);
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
  // The start from standing (either mode): v held at 0 until the drop, then raised over start_ramp_steps.
  double v = p_.v;
  if (p_.start_ramp_steps > 0) {
    if (in.phase == RunPhase::kRunning && ramp_steps_ < p_.start_ramp_steps) ++ramp_steps_;
    v *= ramp_steps_ / p_.start_ramp_steps;
  }
  vrn_hip2_.step(psn_.hip2_signal(), v);
  vrn_knee_.step(psn_.knee_signal(), v);
  psn_.step(pcpg_.out1(), pcpg_.out2(), p_.d);
  pcpg_.step(cpg_.o1(), cpg_.o2());  // Eq. 2
  switch (feedback_) {  // Eq. 1, or the variant's form of it
    case Feedback::kPaper:
      cpg_.step(g1, g2, F);
      break;
    case Feedback::kLabCode:
      cpg_.step(g1, g2, F, Cpg::Terms::kOutputs);
      break;
    case Feedback::kPhaseReset: {
      // A touchdown: the low-passed vertical force rises through reset_force (no reset while held).
      const double threshold = p_.reset_force / p_.grf_norm;
      cpg_.step(g1, g2, F, Cpg::Terms::kActivities, running && F_before <= threshold && F > threshold, p_.reset_phase);
      break;
    }
    case Feedback::kTegotae: {
      // Owaki's rule, dphi/dt = omega - sigma F cos(phi): the free oscillator gives omega, and the load turns
      // it back by sigma F cos(phi) dt, phi measured from tegotae_offset (the lift-off), sigma scaled by gamma1.
      cpg_.step(0, 0, 0);
      const double sigma = p_.tegotae_sigma * g1 / p_.fixed_gamma;
      if (running) cpg_.advance(-sigma * F * std::cos(cpg_.phase() - p_.tegotae_offset) * dt_);
      break;
    }
  }

  // Learning (Eq. 4 and 5): e(n) = F_r(n) - F_e(n), then the forward model predicts F_e(n+1) from the knee. The
  // lab's code learns from the excess of the force only: e(n) = max(F_r(n) - F_e(n), 0).
  const double fe = fm_.expected();
  if (running && p_.learning) learner_.step(feedback_ == Feedback::kLabCode ? std::max(F - fe, 0.0) : F - fe);
  fm_.step(mn_.knee());

  LegOutput out;
  out.mn = mn_.outputs();
  // touchdown_hold: from a touchdown (F rising through reset_force; contact ends when F falls below half of it)
  // the knee's CPG part is kept at least at its value at the touchdown, until the CPG's next flexion passes it;
  // a foot that lands on a step while its knee is still extending then does not finish the extension under the
  // load, and a foot that bounces on the step's edge keeps the hold. Only touchdowns after the drop hold.
  const double on = p_.reset_force / p_.grf_norm;
  const bool touchdown = !in_contact_ && F > on;
  if (touchdown) in_contact_ = true;
  if (in_contact_ && F < 0.5 * on) in_contact_ = false;
  if (holding_ && mn_.knee_cpg() > knee_hold_) holding_ = false;
  if (touchdown && p_.touchdown_hold && in.phase == RunPhase::kRunning && !holding_) {
    holding_ = true;
    knee_hold_ = mn_.knee_cpg();
  }
  out.q_cmd = map_to_joints(map_, out.mn, mn_.knee_cpg(), holding_ ? knee_hold_ : -1.0);
  // The stumble reflex (not in the paper): a contact while the leg swings sets the stumble neuron to 1, which
  // then decays; it flexes the knee and swings hip2 in proportion, lifting the foot over what it met.
  if (p_.stumble_knee != 0 || p_.stumble_hip2 != 0) {
    const bool swinging = mn_.knee_cpg() > map_.knee_floor + p_.stumble_swing_margin;
    const bool stumble =
        in.phase == RunPhase::kRunning && swinging && std::isfinite(in.force) && in.force > p_.stumble_force;
    stumble_ = stumble ? 1.0 : p_.stumble_retention * stumble_;
    if (stumble) ++stumbles_;
    out.q_cmd[1] += p_.stumble_hip2 * stumble_;
    out.q_cmd[2] += p_.stumble_knee * stumble_;
  }
  out.o1 = cpg_.o1();
  out.o2 = cpg_.o2();
  out.pcpg1 = pcpg_.out1();
  out.pcpg2 = pcpg_.out2();
  out.F = F;
  out.fe = fe;
  out.gamma1 = g1;
  out.gamma2 = g2;
  out.k_fast = learner_.fast();
  out.k_slow = learner_.slow();
  out.rejected = rejected_;
  return out;
}

}  // namespace neuroloco
