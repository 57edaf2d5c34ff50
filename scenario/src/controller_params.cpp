#include "scenario/controller_params.hpp"

#include "common/legs.hpp"

namespace neuroloco {

const ParamTable<ControllerParams>& controller_param_table() {
  using P = ControllerParams;
  static const ParamTable<P> table{
      "controller",
      {
          Param<P>::choice("mode", &P::mode, {"paper", "imposed"},
                           "paper: ground-force feedback adapted by the dual-rate learner from the drop (Eq. 1-5); "
                           "imposed: every circuit open loop from the start of the gait cpg_start names (the "
                           "fixed-phase baseline)"),
          // CPG, Eq. 1
          {"MI", &P::MI, 0.075, 0.02, 0.2, "1", "modulatory input; sets the CPG frequency (paper: 0.04-0.12)"},
          {"w_self", &P::w_self, 1.4, 1.0, 2.0, "1", "CPG self-connection w11 = w22"},
          {"w_cross", &P::w_cross, 0.18, 0.0, 1.0, "1", "CPG cross-connection offset: w12 = MI + w_cross = -w21"},
          {"cpg_bias", &P::cpg_bias, 0.01, -0.5, 0.5, "1", "CPG biases B1 = B2"},
          {"cpg_init_o1", &P::cpg_init_o1, 0.01, -1.0, 1.0, "1", "initial CPG output o1"},
          {"cpg_init_o2", &P::cpg_init_o2, 0.01, -1.0, 1.0, "1", "initial CPG output o2"},
          // PCPG, Eq. 2
          {"beta", &P::beta, 0.64, -0.95, 0.95, "1", "PCPG threshold; sets the share of flexion vs extension"},
          {"pcpg_initial_steps", &P::pcpg_initial_steps, 25, 1, 10000, "steps",
           "PCPG ramp length until a phase of that kind has been measured"},
          // PSN and VRN
          {"d", &P::d, 1.0, 0.0, 1.0, "1", "PSN switch: 0 or 1 swaps the CPG signals of hip2 and knee"},
          {"psn_wp", &P::psn_wp, 1.0, 0.0, 5.0, "1", "PSN weight from the PCPG outputs (AMOS 0.5, Lilibot 1.0)"},
          {"v", &P::v, 0.08, 0.0, 0.5, "1", "VRN input; scales the hip2 and knee amplitude"},
          // Motor neurons, Eq. 3
          {"mn_bias_hip1", &P::mn_bias_hip1, 0.0, -2.0, 2.0, "1", "hip1 motor neuron bias B1"},
          {"mn_bias_hip2", &P::mn_bias_hip2, -0.2, -2.0, 2.0, "1", "hip2 motor neuron bias B2"},
          {"mn_bias_knee", &P::mn_bias_knee, -0.2, -2.0, 2.0, "1", "knee motor neuron bias B3"},
          // Eq. 3 has unit weights from the VRNs. A negative weight inverts that joint's CPG-driven signal: with
          // d = 1 and w_mn_knee = -1 the hip2/knee pattern is the d = 0 pattern turned a quarter cycle earlier
          // against the CPG, so that the stance stall of a loaded CPG falls at the end of the push instead of at
          // its start (docs/tuning.md, "The rotated motor pattern").
          {"w_mn_hip2", &P::w_mn_hip2, 1.0, -2.0, 2.0, "1", "weight from the hip2 VRN to the hip2 motor neuron"},
          {"w_mn_knee", &P::w_mn_knee, 1.0, -2.0, 2.0, "1", "weight from the knee VRN to the knee motor neuron"},
          // Sensory feedback
          {"grf_norm", &P::grf_norm, 138.3, 1.0, 2000.0, "N",
           "GRF that counts as F = 1 (default: half the weight of the 28.2 kg robot)"},
          {"grf_lowpass", &P::grf_lowpass, 0.4, 0.0, 0.99, "1", "low-pass retention of F: y = (1-r) x + r y_prev"},
          Param<P>::choice("feedback", &P::feedback, {"paper", "lab_code", "phase_reset", "tegotae"},
                           "the form of the ground-force feedback, each within one leg: paper (Eq. 1 as written), "
                           "lab_code (the lab's public code), phase_reset (paper + touchdown reset), tegotae "
                           "(Owaki's rule); docs/neural-control.md, Feedback variants"),
          {"lab_force_norm", &P::lab_force_norm, 130.0, 1.0, 2000.0, "N",
           "lab_code: the 3-D foot force that counts as 1 (sunzhon/dfrl laikago-V2.lua: 130)"},
          {"lab_force_lowpass", &P::lab_force_lowpass, 0.6, 0.01, 1.0, "1",
           "lab_code: low-pass weight on the new sample, y = w x + (1-w) y_prev (the lab's lowPass_filter(0.6))"},
          {"reset_force", &P::reset_force, 13.83, 0.0, 1000.0, "N",
           "phase_reset and touchdown_hold: touchdown when the low-passed vertical force rises through this (0.2 "
           "mg/4 of 28.2 kg)"},
          {"reset_phase", &P::reset_phase, 1.5708, -3.1416, 3.1416, "rad",
           "phase_reset: the CPG phase atan2(-o2, o1) the touchdown sets, the activities (cos, -sin) of it: the "
           "lab's a1 = 1, a2 = 0 is 0, which in this robot's map is the lift-off; its touchdown is at about pi/2"},
          {"tegotae_sigma", &P::tegotae_sigma, 30.0, 0.0, 1000.0, "rad/s",
           "tegotae: Owaki's sigma per unit of F, at gamma1 = fixed_gamma (the learner scales it with gamma1)"},
          {"tegotae_offset", &P::tegotae_offset, 0.0, -3.1416, 3.1416, "rad",
           "tegotae: the CPG phase atan2(-o2, o1) taken as phi = 0, the lift-off"},
          // Forward model, Eq. 4
          {"alpha", &P::alpha, 0.55, 0.0, 2.0, "1", "forward model amplitude of the expected GRF"},
          {"rho", &P::rho, 0.99, 0.0, 1.0, "1", "forward model shaping factor"},
          // Dual-rate learner, Eq. 5
          {"A_s", &P::A_s, 0.993, 0.0, 0.99999, "1", "retention of the slow learner (needs A_s > A_f)"},
          {"A_f", &P::A_f, 0.57, 0.0, 0.99999, "1", "retention of the fast learner"},
          {"B_s", &P::B_s, 0.0002, 0.0, 0.1, "1", "learning rate of the slow learner (needs B_s < B_f)"},
          {"B_f", &P::B_f, 0.002, 0.0, 0.1, "1", "learning rate of the fast learner"},
          {"K", &P::K, 10.0, 0.0, 1000.0, "1", "global scale of the learned gain"},
          {"M", &P::M, 0.08, 0.0, 2.0, "1", "baseline of the learned gain"},
          {"gamma2_offset", &P::gamma2_offset, 0.005, 0.0, 0.5, "1", "gamma2 = gamma1 + gamma2_offset"},
          {"gamma_min", &P::gamma_min, 0.0, 0.0, 2.0, "1",
           "lower clamp on gamma1 (not in the paper: a negative gain would reverse the feedback)"},
          {"learning", &P::learning, 1, 0, 1, "bool", "adapt gamma with the dual-rate learner (false: fixed_gamma)"},
          {"walk_in_steps", &P::walk_in_steps, 0, 0, 1e6, "ticks",
           "after the drop the CPGs first run this many ticks open loop (no feedback, no learning): a start pattern "
           "(cpg_start) is then walked, not scrambled by the landing, when the feedback comes on (0: the paper's)"},
          {"fixed_gamma", &P::fixed_gamma, 0.15, 0.0, 2.0, "1", "gamma1 when learning is off"},
          {"start_ramp_steps", &P::start_ramp_steps, 0, 0, 1e6, "ticks",
           "the robot stands while held (v = 0) and after the drop the VRN input rises linearly from 0 to v over "
           "this many ticks, so the gait starts from standing (0: v throughout, legs swinging in the air while "
           "held: the paper's)"},
          {"touchdown_hold", &P::touchdown_hold, 0, 0, 1, "bool",
           "not in the paper: a foot that lands while its knee is still extending holds the knee's CPG part at its "
           "value at the touchdown (F rising through reset_force) until the CPG's next flexion passes it, so an "
           "early landing, on a step, does not push the trunk up; each leg from its own force"},
          {"stumble_knee", &P::stumble_knee, 0.0, 0.0, 1.5, "rad",
           "not in the paper: the stumble reflex's knee flexion when it fires (0 with stumble_hip2 0: no stumble "
           "reflex); a foot that meets something while it swings is lifted over it"},
          {"stumble_hip2", &P::stumble_hip2, 0.0, -1.0, 1.0, "rad", "the stumble reflex's hip2 swing (+ forward) when it fires"},
          {"stumble_force", &P::stumble_force, 20.0, 0.0, 1000.0, "N",
           "the stumble reflex fires when the foot's 3-D contact force exceeds this while the leg swings"},
          {"stumble_swing_margin", &P::stumble_swing_margin, 0.1, 0.0, 2.0, "1",
           "the leg swings, for the stumble reflex, while the knee neuron's CPG part is above the knee floor by this "
           "(without a knee floor, -1, while it is above -1 + this)"},
          {"stumble_retention", &P::stumble_retention, 0.85, 0.0, 0.999, "1",
           "the stumble neuron's retention per tick after it fired (0.85: 1/e in 0.1 s at 60 Hz)"},
      },
      [](const P& p) {
        // Eq. 5 requires a slow learner that retains more and learns less than the fast one.
        if (!(p.A_s > p.A_f))
          throw ParamError("controller.A_s = " + format_number(p.A_s) + " must be greater than controller.A_f = " +
                           format_number(p.A_f) + " (the slow learner retains more)");
        if (!(p.B_s < p.B_f))
          throw ParamError("controller.B_s = " + format_number(p.B_s) + " must be less than controller.B_f = " +
                           format_number(p.B_f) + " (the slow learner learns less)");
        if (!(std::abs(p.beta) < 1.0))
          throw ParamError("controller.beta = " + format_number(p.beta) + " must lie inside (-1, 1)");
      }};
  return table;
}

const ParamTable<JointMap>& joint_map_param_table() {
  using J = JointMap;
  // Defaults as the lab mapped the motor neurons on Laikago in V-REP (hip2 - 0.4 rad, knee + 0.5 rad, unit
  // gains); a robot's parameter file overrides them.
  static const ParamTable<J> table{
      "joint_map",
      {
          {"hip1_offset", &J::hip1_offset, 0.0, -1.5, 1.5, "rad", "hip1 set point at motor neuron output 0"},
          {"hip1_gain", &J::hip1_gain, 1.0, -3.0, 3.0, "rad", "hip1 set point per unit motor neuron output"},
          {"hip2_offset", &J::hip2_offset, -0.4, -1.5, 1.5, "rad", "hip2 set point at motor neuron output 0"},
          {"hip2_gain", &J::hip2_gain, 1.0, -3.0, 3.0, "rad", "hip2 set point per unit motor neuron output"},
          {"knee_offset", &J::knee_offset, 0.5, -1.0, 3.0, "rad", "knee set point at motor neuron output 0"},
          {"knee_gain", &J::knee_gain, 1.0, -6.0, 6.0, "rad", "knee set point per unit motor neuron output"},
          {"knee_floor", &J::knee_floor, -1.0, -1.0, 1.0, "1",
           "knee neuron outputs below this map to the same set point (flat stance); -1 = off"},
          {"reflex_below_floor", &J::reflex_below_floor, 0, 0, 1, "bool",
           "the floor flattens the knee's CPG part only, so a reflex can extend a leg in stance"},
          // Fore and hind legs of a quadruped carry different loads and meet the ground at different angles
          // (measured: the hind legs shuffled or locked in phase with the fore legs when all four shared one
          // map). These shift the hind legs' (RH, LH) map from the shared one; 0 = one map for all legs.
          {"hind_hip1_shift", &J::hind_hip1_shift, 0.0, -1.0, 1.0, "rad", "added to hip1_offset on the hind legs"},
          {"hind_hip2_shift", &J::hind_hip2_shift, 0.0, -1.0, 1.0, "rad", "added to hip2_offset on the hind legs"},
          {"hind_hip2_gain_delta", &J::hind_hip2_gain_delta, 0.0, -2.0, 2.0, "rad",
           "added to hip2_gain on the hind legs"},
          {"hind_knee_shift", &J::hind_knee_shift, 0.0, -1.0, 1.0, "rad", "added to knee_offset on the hind legs"},
          {"hind_knee_gain_delta", &J::hind_knee_gain_delta, 0.0, -2.0, 2.0, "rad",
           "added to knee_gain on the hind legs"},
          {"hind_knee_floor_delta", &J::hind_knee_floor_delta, 0.0, -1.0, 1.0, "1",
           "added to knee_floor on the hind legs (a floor of -1, off, stays off)"},
      },
      [](const J& m) {
        // The hind legs' resulting values must lie in the shared values' ranges too.
        const JointMap h = joint_map_for_leg(m, 1);
        auto in = [](double v, double lo, double hi, const char* what) {
          if (!(v >= lo && v <= hi))
            throw ParamError(std::string("joint_map: the hind legs' ") + what + " = " + format_number(v) +
                             " (shared value + hind_* change) must lie in [" + format_number(lo) + ", " +
                             format_number(hi) + "]");
        };
        in(h.hip1_offset, -1.5, 1.5, "hip1_offset");
        in(h.hip2_offset, -1.5, 1.5, "hip2_offset");
        in(h.hip2_gain, -3.0, 3.0, "hip2_gain");
        in(h.knee_offset, -1.0, 3.0, "knee_offset");
        in(h.knee_gain, -6.0, 6.0, "knee_gain");
        in(h.knee_floor, -1.0, 1.0, "knee_floor");
      }};
  return table;
}

JointMap joint_map_for_leg(const JointMap& m, int leg) {
  JointMap r = m;
  if (is_hind(leg)) {
    r.hip1_offset += m.hind_hip1_shift;
    r.hip2_offset += m.hind_hip2_shift;
    r.hip2_gain += m.hind_hip2_gain_delta;
    r.knee_offset += m.hind_knee_shift;
    r.knee_gain += m.hind_knee_gain_delta;
    if (m.knee_floor > -1.0) r.knee_floor = m.knee_floor + m.hind_knee_floor_delta;
  }
  r.hind_hip1_shift = r.hind_hip2_shift = r.hind_hip2_gain_delta = 0;
  r.hind_knee_shift = r.hind_knee_gain_delta = r.hind_knee_floor_delta = 0;
  return r;
}

void check_cpg_start(const ControllerParams& p, const std::string& cpg_start) {
  if (p.mode == "imposed" && (cpg_start == "in_phase" || cpg_start == "random"))
    throw ParamError("controller.mode = imposed needs cpg_start to name the gait it imposes (trot, pace, bound, "
                     "ds_walk or ls_walk), not '" + cpg_start + "'");
}


}  // namespace neuroloco
