#include "leg_controller/cpg.hpp"

#include <cmath>

namespace neuroloco {

Cpg::Cpg(const ControllerParams& p) : Cpg(p, p.cpg_init_o1, p.cpg_init_o2) {}

Cpg::Cpg(const ControllerParams& p, double o1, double o2)
    : w11_(p.w_self),
      w12_(p.MI + p.w_cross),     // w12 = MI + 0.18
      w21_(-(p.MI + p.w_cross)),  // w21 = -(MI + 0.18)
      w22_(p.w_self),
      b1_(p.cpg_bias),
      b2_(p.cpg_bias),
      a1_(std::atanh(o1)),
      a2_(std::atanh(o2)),
      o1_(o1),
      o2_(o2) {}

void Cpg::step(double gamma1, double gamma2, double F) {
  // Eq. 1 (the feedback terms use the activities a_i(n), as the paper writes them).
  const double a1 = w11_ * o1_ + w12_ * o2_ + b1_ - gamma1 * F * std::cos(a1_);
  const double a2 = w22_ * o2_ + w21_ * o1_ + b2_ - gamma2 * F * std::sin(a2_);
  a1_ = a1;
  a2_ = a2;
  o1_ = std::tanh(a1_);
  o2_ = std::tanh(a2_);
}

}  // namespace neuroloco
