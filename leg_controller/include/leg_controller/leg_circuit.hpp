// The whole neural circuit of one leg (paper Fig. 2): CPG -> PCPG -> PSN -> two VRNs -> motor neurons,
// with the forward model and the dual-rate learner adapting the CPG's ground-force feedback. It sees only its
// own leg's signals and the reflex command meant for it; four of these, one per leg, never share state.
#pragma once

#include <array>
#include <cstdint>

#include "common/vrn.hpp"
#include "scenario/controller_params.hpp"
#include "leg_controller/cpg.hpp"
#include "leg_controller/dual_rate_learner.hpp"
#include "leg_controller/forward_model.hpp"
#include "leg_controller/motor_neurons.hpp"
#include "leg_controller/pcpg.hpp"
#include "leg_controller/psn.hpp"

namespace neuroloco {

enum class RunPhase : std::uint8_t {
  kHeld,     // the trunk is held in the air: the CPG runs freely, no feedback, no learning
  kRunning,  // after the drop: ground-force feedback and adaptation are on (controller.mode paper)
};

struct LegInput {
  std::array<double, 3> q{};  // measured hip1, hip2, knee (rad). The paper's circuit is open-loop in the
                              // joints; the angles are carried for telemetry and for extensions.
  double grf = 0;             // vertical ground reaction force on this leg's foot (N)
  double force = 0;           // magnitude of the foot's whole contact force (N): controller.feedback lab_code
  RunPhase phase = RunPhase::kHeld;
  double rfx_hip2 = 0;     // reflex commands into the hip2 and knee motor neurons (from body_reflex)
  double rfx_knee = 0;
};

struct LegOutput {
  std::array<double, 3> q_cmd{};  // joint set points hip1, hip2, knee (rad)
  std::array<double, 3> mn{};     // motor neuron outputs
  double o1 = 0, o2 = 0;          // CPG outputs
  double pcpg1 = 0, pcpg2 = 0;    // PCPG outputs
  double F = 0;                   // normalised, low-passed GRF fed to the CPG and the learner (F_r)
  double fe = 0;                  // expected GRF of the forward model, F_e(n)
  double gamma1 = 0, gamma2 = 0;  // feedback gains applied this step (0 while held)
  double k_fast = 0, k_slow = 0;  // learner states
  std::uint32_t rejected = 0;     // inputs rejected so far (non-finite values replaced)
};

class LegCircuit {
 public:
  // Validates both parameter sets (throws ParamError). The CPG starts from the parameters' initial outputs.
  LegCircuit(const ControllerParams& p, const JointMap& map);
  // A chosen CPG start; dt is the control period (s), which Owaki's rule (controller.feedback tegotae) integrates over.
  LegCircuit(const ControllerParams& p, const JointMap& map, double o1, double o2, double dt = 1.0 / 60);

  // One control tick. Never throws: a non-finite GRF holds the previous F, a non-finite reflex command is
  // taken as 0, and both are counted in LegOutput::rejected.
  LegOutput step(const LegInput& in);

  // Back to the initial CPG, PCPG, network and learner state (a restarted leg controller).
  void reset();

  const ControllerParams& params() const { return p_; }
  std::uint32_t stumbles() const { return stumbles_; }  // ticks on which the stumble reflex fired

  enum class Feedback { kPaper, kLabCode, kPhaseReset, kTegotae };  // controller.feedback

 private:
  ControllerParams p_;
  JointMap map_;
  double init_o1_, init_o2_;
  bool imposed_;  // controller.mode imposed: open loop throughout
  Cpg cpg_;
  Pcpg pcpg_;
  PhaseSwitchingNetwork psn_;
  Vrn vrn_hip2_, vrn_knee_;
  MotorNeurons mn_;
  ForwardModel fm_;
  DualRateLearner learner_;
  // The force fed back, per the feedback variant: F_ the paper's (low-passed vertical force / grf_norm), which
  // phase_reset also thresholds; lab_lp_ the lab's low-passed 3-D force and lab_np_ its pre-processing neuron.
  double sense(const LegInput& in);
  Feedback feedback_;
  double dt_;
  double F_ = 0, lab_lp_ = 0, lab_np_ = 0;
  std::uint32_t rejected_ = 0;
  double running_steps_ = 0;  // ticks since the drop, counted up to walk_in_steps
  double ramp_steps_ = 0;     // ticks since the drop, counted up to start_ramp_steps
  bool in_contact_ = false;   // the foot is down (F above reset_force since it rose through it)
  bool holding_ = false;      // touchdown_hold: the knee's CPG part is held at knee_hold_ until it flexes past it
  double knee_hold_ = -1.0;
  double stumble_ = 0;         // the stumble neuron: 1 on a stumble, then decaying by stumble_retention per tick
  std::uint32_t stumbles_ = 0; // ticks on which the stumble reflex fired
};

}  // namespace neuroloco
