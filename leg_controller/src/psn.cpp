#include "leg_controller/psn.hpp"

#include <cmath>

namespace neuroloco {

void PhaseSwitchingNetwork::step(double p0, double p1, double I) {
  const std::array<double, 12> o = n_;  // outputs of step n
  n_[0] = std::tanh(-1.0 * I + 1.0);
  n_[1] = std::tanh(1.0 * I);
  n_[2] = std::tanh(wp_ * p0 - 5.0 * o[0]);
  n_[3] = std::tanh(wp_ * p1 - 5.0 * o[1]);
  n_[4] = std::tanh(wp_ * p1 - 5.0 * o[0]);
  n_[5] = std::tanh(wp_ * p0 - 5.0 * o[1]);
  for (int i = 6; i <= 9; ++i) n_[i] = std::tanh(0.5 * o[i - 4] + 0.5);
  n_[10] = std::tanh(3.0 * o[6] + 3.0 * o[7] - 1.35);
  n_[11] = std::tanh(3.0 * o[8] + 3.0 * o[9] - 1.35);
}

}  // namespace neuroloco
