#include "leg_controller/motor_neurons.hpp"

#include <algorithm>
#include <cmath>

namespace neuroloco {

void MotorNeurons::step(double vrn_hip2, double vrn_knee, double rfx_hip2, double rfx_knee) {
  o_[kHip1] = std::tanh(bias_[kHip1]);
  o_[kHip2] = std::tanh(w_hip2_ * vrn_hip2 + rfx_hip2 + bias_[kHip2]);
  o_[kKnee] = std::tanh(w_knee_ * vrn_knee + rfx_knee + bias_[kKnee]);
  knee_cpg_ = std::tanh(w_knee_ * vrn_knee + bias_[kKnee]);
}

std::array<double, 3> map_to_joints(const JointMap& m, const std::array<double, 3>& mn, double knee_cpg,
                                    double knee_min) {
  const double floor = std::max(m.knee_floor, knee_min);
  return {m.hip1_offset + m.hip1_gain * mn[kHip1],  //
          m.hip2_offset + m.hip2_gain * mn[kHip2],
          m.reflex_below_floor ? m.knee_offset + m.knee_gain * (std::max(knee_cpg, floor) + mn[kKnee] - knee_cpg)
                               : m.knee_offset + m.knee_gain * std::max(mn[kKnee], floor)};
}

}  // namespace neuroloco
