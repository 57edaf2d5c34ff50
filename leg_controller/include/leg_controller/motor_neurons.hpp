// The three motor neurons of one leg (paper Eq. 3) and the map from their outputs to joint set points.
#pragma once

#include <array>

#include "scenario/controller_params.hpp"

namespace neuroloco {

enum Joint : int { kHip1 = 0, kHip2 = 1, kKnee = 2 };

class MotorNeurons {
 public:
  explicit MotorNeurons(const ControllerParams& p)
      : bias_{p.mn_bias_hip1, p.mn_bias_hip2, p.mn_bias_knee}, w_hip2_(p.w_mn_hip2), w_knee_(p.w_mn_knee) {}

  // Eq. 3, o_i(n+1) = tanh(sum_j w_ij o_j(n) + B_i), with unit weights from the reflex and weights w_mn_hip2,
  // w_mn_knee (the paper's: 1) from the VRNs:
  //   hip1 = tanh(B1);  hip2 = tanh(w_h vrn_hip2 + rfx_hip2 + B2);  knee = tanh(w_k vrn_knee + rfx_knee + B3)
  void step(double vrn_hip2, double vrn_knee, double rfx_hip2, double rfx_knee);

  const std::array<double, 3>& outputs() const { return o_; }
  double knee() const { return o_[kKnee]; }
  // What the knee neuron would output from the CPG path alone, tanh(w_k vrn_knee + B3): the knee floor applies to it.
  double knee_cpg() const { return knee_cpg_; }

 private:
  std::array<double, 3> bias_;
  double w_hip2_ = 1, w_knee_ = 1;
  std::array<double, 3> o_{};
  double knee_cpg_ = 0;
};

// Joint set points (rad) from motor neuron outputs; see JointMap. knee = offset + gain max(mn_knee, floor); with
// reflex_below_floor the floor flattens the CPG's part of the knee neuron's output (`knee_cpg`) and the reflex's
// part (mn_knee - knee_cpg) comes on top, so that a reflex can extend a leg in stance too:
// knee = offset + gain (max(knee_cpg, floor) + mn_knee - knee_cpg).
// knee_min, if given, is a further floor on the knee neuron's CPG part (controller.touchdown_hold's held value).
std::array<double, 3> map_to_joints(const JointMap& m, const std::array<double, 3>& mn, double knee_cpg,
                                    double knee_min = -1.0);

}  // namespace neuroloco
