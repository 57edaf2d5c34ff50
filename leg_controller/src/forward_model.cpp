#include "leg_controller/forward_model.hpp"

namespace neuroloco {

void ForwardModel::step(double theta2) {
  g_ = (!has_prev_ || theta2 <= prev_) ? 1 : 0;
  fe_ = alpha_ * (rho_ * g_ + (1.0 - rho_) * fe_);
  prev_ = theta2;
  has_prev_ = true;
}

}  // namespace neuroloco
