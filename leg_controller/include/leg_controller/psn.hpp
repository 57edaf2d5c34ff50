// Phase switching network (PSN, cited by the paper from ref. [16]): twelve tanh neurons in four layers that
// route the two PCPG signals to hip2 and knee, swapping them with the input d.
#pragma once

#include <array>

#include "scenario/controller_params.hpp"

namespace neuroloco {

class PhaseSwitchingNetwork {
 public:
  explicit PhaseSwitchingNetwork(const ControllerParams& p) : wp_(p.psn_wp) {}

  // One step; every layer is computed from the previous step's outputs of the layer below:
  //   N0 = tanh(-I + 1);  N1 = tanh(I)
  //   N2 = tanh(wp p0 - 5 N0);  N3 = tanh(wp p1 - 5 N1);  N4 = tanh(wp p1 - 5 N0);  N5 = tanh(wp p0 - 5 N1)
  //   N6..N9 = tanh(0.5 N2..N5 + 0.5)
  //   N10 = tanh(3 N6 + 3 N7 - 1.35);  N11 = tanh(3 N8 + 3 N9 - 1.35)
  // p0, p1: PCPG outputs of o1 and o2; I: the switch d. I = 0: N11 follows p0, N10 follows p1; I = 1 swaps.
  void step(double p0, double p1, double I);

  double hip2_signal() const { return n_[11]; }  // N11 drives the hip2 VRN
  double knee_signal() const { return n_[10]; }  // N10 drives the knee VRN
  const std::array<double, 12>& neurons() const { return n_; }

 private:
  double wp_;
  std::array<double, 12> n_{};
};

}  // namespace neuroloco
