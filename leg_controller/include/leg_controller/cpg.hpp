// The central pattern generator of one leg: an SO(2)-type oscillator of two tanh neurons with local
// ground-force feedback (paper Eq. 1, after Owaki et al.'s phase modulation).
#pragma once

#include "scenario/controller_params.hpp"

namespace neuroloco {

class Cpg {
 public:
  explicit Cpg(const ControllerParams& p);
  Cpg(const ControllerParams& p, double o1, double o2);  // start from given outputs

  // Of what the feedback terms take their cosine and sine: the activities a_i(n), as the paper writes Eq. 1, or
  // the outputs o_i(n), as the lab's code does (controller.feedback lab_code).
  enum class Terms { kActivities, kOutputs };

  // Eq. 1, one step:
  //   a1(n+1) = w11 o1(n) + w12 o2(n) + B1 - gamma1 F(n) cos(a1(n))
  //   a2(n+1) = w22 o2(n) + w21 o1(n) + B2 - gamma2 F(n) sin(a2(n))
  //   o_i(n+1) = tanh(a_i(n+1))
  // With `reset` (a touchdown, controller.feedback phase_reset) the activities are set to the point of phase
  // `reset_phase` on the unit circle, (cos, -sin) of it, before the feedback terms are added, as in the lab's
  // PhaseReset (sunzhon/apnc), whose a1 = 1, a2 = 0 is phase 0: a1(n+1) = cos(p) - gamma1 F(n) cos(.),
  // a2(n+1) = -sin(p) - gamma2 F(n) sin(.).
  void step(double gamma1, double gamma2, double F, Terms terms = Terms::kActivities, bool reset = false,
            double reset_phase = 0);
  // Turns the state on the cycle by `dphi` (rad) in the direction of its own rotation (negative: back), the
  // activities rotated about the origin and the outputs taken again (controller.feedback tegotae).
  void advance(double dphi);
  // The phase on the cycle, atan2(-o2, o1) (rad, in (-pi, pi]): it increases as the oscillator runs.
  double phase() const;

  double o1() const { return o1_; }
  double o2() const { return o2_; }
  double a1() const { return a1_; }
  double a2() const { return a2_; }

 private:
  double w11_, w12_, w21_, w22_, b1_, b2_;
  double a1_, a2_, o1_, o2_;
};

}  // namespace neuroloco
