// The attitude reflex's parameters: the scenario's section `reflex` (declared once, in reflex_params.cpp).
// The network itself is body_reflex/attitude_reflex.hpp.
#pragma once

#include "common/params.hpp"

namespace neuroloco {

struct ReflexParams {
  bool enabled;
  double roll_gain;         // w2r: attitude input per rad of roll, into N2
  double pitch_gain;        // w2p: per rad of pitch, into N2
  double roll_rate_gain;    // w1r: per rad/s of roll rate, into N1
  double pitch_rate_gain;   // w1p: per rad/s of pitch rate, into N1
  double rate_retention;    // N1's recurrent weight: low-pass retention of the derivative
  double grf_gain;          // N3 = tanh(grf_gain * GRF / grf_norm)
  double grf_norm;          // N
  double hip2_weight;       // N4 = -hip2_weight * VRN: > 0 moves a downhill leg's hip2 back (extension)
  double knee_weight;       // N5 = -knee_weight * VRN: > 0 extends a downhill leg's knee
  double output_retention;  // N4, N5 as leaky integrators: y = r y + (1 - r) w g (0: plain linear)
};

const ParamTable<ReflexParams>& reflex_param_table();  // section "reflex"

}  // namespace neuroloco
