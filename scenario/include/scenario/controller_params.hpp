// The parameters of one leg's neural circuit (identical for the four legs) and of the mapping from motor
// neurons to joint angles (a property of the robot). Defaults are the paper's values (Table 1, Eqs. 1-5)
// and, where the paper cites earlier work, the lab's published controllers
// (see docs/neural-control.md). Declared once, in controller_params.cpp.
#pragma once

#include <string>

#include "common/params.hpp"

namespace neuroloco {

struct ControllerParams {
  // The controller's mode (docs/neural-control.md, Modes):
  //  paper:   the paper's controller. The CPGs run free while the robot is held; from the drop each CPG's phase
  //           is modulated by its own leg's ground force (Eq. 1) with the gain adapted by the learner (Eq. 5).
  //  imposed: the fixed-phase baseline. Every circuit runs open loop throughout (no feedback, no learning) from
  //           the start of the gait that `cpg_start` names; each leg is given only its own lag in that gait.
  std::string mode;
  // CPG (Eq. 1)
  double MI;           // modulatory input: w12 = MI + 0.18, w21 = -(MI + 0.18)
  double w_self;       // w11 = w22
  double w_cross;      // the 0.18 in w12 = MI + 0.18
  double cpg_bias;     // B1 = B2
  double cpg_init_o1;  // initial outputs (the in-phase start sets the same values on every leg)
  double cpg_init_o2;
  // PCPG (Eq. 2)
  double beta;               // threshold on the CPG output
  int pcpg_initial_steps;    // ramp length before the first phase of each kind has completed
  // PSN and VRN (cited by the paper: ref. [16])
  double d;       // PSN input: 0 or 1 swaps which CPG signal drives hip2 and which the knee
  double psn_wp;  // PSN input weight from the PCPG outputs
  double v;       // VRN speed input (amplitude of hip2 and knee signals)
  // Motor neurons (Eq. 3)
  double mn_bias_hip1, mn_bias_hip2, mn_bias_knee;
  double w_mn_hip2, w_mn_knee;  // weights VRN -> hip2 and knee motor neurons (the paper's unit weights: 1)
  // Sensory feedback: F(n) = normalised, low-passed GRF
  double grf_norm;     // force that counts as F = 1
  double grf_lowpass;  // y(n) = (1 - grf_lowpass) x(n) + grf_lowpass y(n-1)
  // The form of the feedback, each within one leg (docs/neural-control.md, "Feedback variants"):
  //  paper:       Eq. 1 as written: cos(a1), sin(a2) of the activities; F the low-passed vertical force / grf_norm.
  //  lab_code:    as the lab's public code: cos(o1), sin(o2) of the outputs; F the lab's pre-processing neuron of
  //               the low-passed 3-D foot force / lab_force_norm; the learner's error max(F - F_e, 0).
  //  phase_reset: paper, plus the touchdown reset of the lab's 2023 follow-up: when the low-passed vertical force
  //               rises through reset_force, a1 = 1 and a2 = 0.
  //  tegotae:     no Eq. 1 term; Owaki's rule dphi/dt = omega - sigma F cos(phi) turns the CPG on its cycle.
  std::string feedback;
  double lab_force_norm;     // lab_code: foot force that counts as 1 before the neuron (N)
  double lab_force_lowpass;  // lab_code: y(n) = w x(n) + (1 - w) y(n-1), the weight on the new sample
  double reset_force;        // phase_reset: the touchdown threshold on the low-passed vertical force (N)
  double reset_phase;        // phase_reset: the phase atan2(-o2, o1) the CPG is set to (0: the lab's a1 = 1, a2 = 0)
  double tegotae_sigma;      // tegotae: sigma (rad/s per unit of F) at gamma1 = fixed_gamma; it scales with gamma1
  double tegotae_offset;     // tegotae: the CPG phase atan2(-o2, o1) taken as Owaki's phi = 0 (the lift-off)
  // Forward model (Eq. 4)
  double alpha, rho;
  // Dual-rate learner (Eq. 5)
  double A_s, A_f, B_s, B_f, K, M;
  double gamma2_offset;  // gamma2 = gamma1 + 0.005
  double gamma_min;      // lower clamp on gamma1 (our addition: a negative gain reverses the feedback)
  bool learning;         // false: use fixed_gamma instead of the learner (for comparison runs)
  double walk_in_steps;  // control ticks after the drop with the feedback and the learner off (experiments)
  double start_ramp_steps;  // ticks after the drop over which v rises from 0 (0: v throughout)
  // Not in the paper: a leg whose foot lands while its knee is still extending keeps the knee's CPG part at its
  // value at the touchdown (the low-passed vertical force rising through reset_force) until the CPG's next
  // flexion passes it. Within one leg, from its own sensor.
  bool touchdown_hold;
  // Not in the paper: a stumble (elevator) reflex. A leg whose foot meets something while it swings (its 3-D foot
  // force above stumble_force while the knee neuron's CPG part is above the knee floor by stumble_swing_margin)
  // flexes its knee by stumble_knee and swings its hip2 by stumble_hip2 (rad), scaled by a stumble neuron s that
  // is set to 1 by the stumble and otherwise decays, s <- stumble_retention s. Within one leg, from its own
  // sensor. stumble_knee = stumble_hip2 = 0: off (the default).
  double stumble_knee, stumble_hip2, stumble_force, stumble_swing_margin, stumble_retention;
  double fixed_gamma;
};

// Maps each motor neuron output mn in [-1, 1] to a joint set point (rad, the paper's joint signs:
// hip1 + elevates, hip2 + forward, knee + flexion). The knee may have a floor, so that the part of the cycle
// below it is a flat stance (floor -1 = off): q = offset + gain max(mn, floor); or, with
// reflex_below_floor, the floor applies to the knee neuron's CPG part only and the reflex's part comes on top.
// The hind legs (RH, LH) may have their own map: the hind_* values are added to the shared ones for those legs
// only (all 0: the four legs share one map). A leg's own map is joint_map_for_leg(); it is a constant of the
// robot, not a signal: no leg sees another's.
struct JointMap {
  double hip1_offset, hip1_gain;
  double hip2_offset, hip2_gain;
  double knee_offset, knee_gain, knee_floor;
  bool reflex_below_floor;
  double hind_hip1_shift;       // added to hip1_offset on the hind legs
  double hind_hip2_shift;       // added to hip2_offset on the hind legs
  double hind_hip2_gain_delta;  // added to hip2_gain on the hind legs
  double hind_knee_shift;       // added to knee_offset on the hind legs
  double hind_knee_gain_delta;  // added to knee_gain on the hind legs
  double hind_knee_floor_delta; // added to knee_floor on the hind legs (a floor of -1, off, stays off)
};

// The map one leg uses: for a hind leg the hind_* values added, for a fore leg the shared values; the hind_*
// fields of the result are 0.
JointMap joint_map_for_leg(const JointMap& m, int leg);

const ParamTable<ControllerParams>& controller_param_table();  // section "controller"
const ParamTable<JointMap>& joint_map_param_table();           // section "joint_map"

// Refuses a CPG start the controller's mode cannot use: the imposed mode needs cpg_start to name a gait.
void check_cpg_start(const ControllerParams& p, const std::string& cpg_start);

}  // namespace neuroloco
