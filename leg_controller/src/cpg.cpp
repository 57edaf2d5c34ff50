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

void Cpg::step(double gamma1, double gamma2, double F, Terms terms, bool reset, double reset_phase) {
  // Eq. 1; the paper's feedback terms use the activities a_i(n).
  const bool outputs = terms == Terms::kOutputs;
  const double f1 = gamma1 * F * std::cos(outputs ? o1_ : a1_);
  const double f2 = gamma2 * F * std::sin(outputs ? o2_ : a2_);
  const double a1 = reset ? std::cos(reset_phase) : w11_ * o1_ + w12_ * o2_ + b1_;
  const double a2 = reset ? -std::sin(reset_phase) : w22_ * o2_ + w21_ * o1_ + b2_;
  a1_ = a1 - f1;
  a2_ = a2 - f2;
  o1_ = std::tanh(a1_);
  o2_ = std::tanh(a2_);
}

void Cpg::advance(double dphi) {
  // The free oscillator turns (o1, o2) clockwise (w12 > 0 > w21): a step forward on its cycle is a rotation by -dphi.
  const double c = std::cos(dphi), s = std::sin(dphi);
  const double a1 = c * a1_ + s * a2_, a2 = -s * a1_ + c * a2_;
  a1_ = a1;
  a2_ = a2;
  o1_ = std::tanh(a1_);
  o2_ = std::tanh(a2_);
}

double Cpg::phase() const { return std::atan2(-o2_, o1_); }

}  // namespace neuroloco
