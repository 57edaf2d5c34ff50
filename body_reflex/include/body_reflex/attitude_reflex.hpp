// The neural attitude reflex (paper section III.C, Fig. 3): when the body rolls or pitches, a leg whose corner
// of the body is inclined downward extends and a leg whose corner is inclined upward flexes; only legs in
// stance respond. One small network per leg:
//   N1: derivative of the leg's attitude signal (a recurrent, leaky differencer), tanh
//   N2: attitude signal + N1, tanh
//   N3: the leg's own ground force, tanh
//   VRN: N2 gated by N3 (approximately their product), so a leg in swing (N3 = 0) does not respond
//   N4 -> hip2 motor neuron, N5 -> knee motor neuron: linear (optionally leaky integrators, as the lab's
//   vestibular reflex had)
// The body_reflex process runs the four networks from the body attitude and the four feet's forces.
#pragma once

#include <array>

#include "scenario/reflex_params.hpp"
#include "common/vrn.hpp"

namespace neuroloco {

// Leg order RF, RH, LF, LH. The signs of a leg's attitude input, from where the leg sits on the body: with x
// forward, y left, z up, a positive roll lowers the right side and a positive pitch lowers the front.
//   roll:  right legs +1, left legs -1 (ipsilateral legs share a sign, contralateral legs have opposite signs)
//   pitch: fore legs +1, hind legs -1 (the same weight magnitude for fore and hind legs)
constexpr std::array<double, 4> kRollSign{+1, +1, -1, -1};
constexpr std::array<double, 4> kPitchSign{+1, -1, +1, -1};

struct ReflexCommand {
  double hip2 = 0;  // into the hip2 motor neuron
  double knee = 0;  // into the knee motor neuron (negative = extension, as knee + is flexion)
};

class LegReflex {
 public:
  LegReflex(const ReflexParams& p, int leg, double dt);
  // One step from roll, pitch (rad) and this leg's vertical GRF (N); returns N4, N5.
  ReflexCommand step(double roll, double pitch, double grf);
  double n1() const { return n1_; }
  double n2() const { return n2_; }
  double n3() const { return n3_; }

 private:
  ReflexParams p_;
  double roll_sign_, pitch_sign_, dt_;
  double prev_roll_ = 0, prev_pitch_ = 0;
  bool has_prev_ = false;
  double a1_ = 0;  // N1 activity (recurrent)
  double n1_ = 0, n2_ = 0, n3_ = 0;
  Vrn gate_;
  ReflexCommand out_;
};

struct ReflexInput {
  double roll = 0, pitch = 0;   // rad
  std::array<double, 4> grf{};  // N, legs RF, RH, LF, LH
};

class AttitudeReflex {
 public:
  // dt: the control period (s) the reflex runs at. Validates the parameters (throws ParamError).
  AttitudeReflex(const ReflexParams& p, double dt);
  // One tick; never throws. Non-finite inputs give zero commands for this tick and are counted.
  std::array<ReflexCommand, 4> step(const ReflexInput& in);
  void reset();
  unsigned rejected() const { return rejected_; }

 private:
  ReflexParams p_;
  double dt_;
  std::array<LegReflex, 4> legs_;
  unsigned rejected_ = 0;
};

}  // namespace neuroloco
