#include "scenario/reflex_params.hpp"

namespace neuroloco {

const ParamTable<ReflexParams>& reflex_param_table() {
  using R = ReflexParams;
  // The paper's weights (its Fig. 3c) are not in its text; these are ours, for the Laikago-like robot, and
  // are documented in docs/neural-control.md.
  static const ParamTable<R> table{
      "reflex",
      {
          {"enabled", &R::enabled, 1, 0, 1, "bool", "attitude reflexes on"},
          {"roll_gain", &R::roll_gain, 20.0, 0.0, 500.0, "1/rad", "w2r: roll into N2"},
          {"pitch_gain", &R::pitch_gain, 20.0, 0.0, 500.0, "1/rad", "w2p: pitch into N2"},
          {"roll_rate_gain", &R::roll_rate_gain, 0.5, 0.0, 50.0, "s/rad", "w1r: roll rate into N1"},
          {"pitch_rate_gain", &R::pitch_rate_gain, 0.5, 0.0, 50.0, "s/rad", "w1p: pitch rate into N1"},
          {"rate_retention", &R::rate_retention, 0.72, 0.0, 0.999, "1",
           "N1 self-connection: low-pass of the derivative (0.72 = 50 ms at 60 Hz)"},
          {"grf_gain", &R::grf_gain, 2.0, 0.0, 100.0, "1", "N3 = tanh(grf_gain GRF / grf_norm)"},
          {"grf_norm", &R::grf_norm, 138.3, 1.0, 2000.0, "N", "GRF scale of N3 (half the robot's weight)"},
          {"hip2_weight", &R::hip2_weight, 0.3, -5.0, 5.0, "1", "N4 output weight into hip2 (> 0: downhill leg back)"},
          {"knee_weight", &R::knee_weight, 0.5, -5.0, 5.0, "1", "N5 output weight into the knee (> 0: downhill leg extends)"},
          {"output_retention", &R::output_retention, 0.0, 0.0, 0.9999, "1",
           "N4/N5 leaky integration y = r y + (1-r) w g (the lab's reflex: 0.999); 0 = linear"},
      }};
  return table;
}

}  // namespace neuroloco
