#include "leg_controller/dual_rate_learner.hpp"

#include <algorithm>

namespace neuroloco {

DualRateLearner::DualRateLearner(const ControllerParams& p)
    : A_s_(p.A_s), A_f_(p.A_f), B_s_(p.B_s), B_f_(p.B_f), K_(p.K), M_(p.M), gamma2_offset_(p.gamma2_offset),
      gamma_min_(p.gamma_min) {
  if (!(A_s_ > A_f_) || !(B_s_ < B_f_))
    throw ParamError("dual-rate learner needs A_s > A_f and B_s < B_f; got A_s = " + format_number(A_s_) +
                     ", A_f = " + format_number(A_f_) + ", B_s = " + format_number(B_s_) +
                     ", B_f = " + format_number(B_f_));
}

void DualRateLearner::step(double error) {
  kf_ = A_f_ * kf_ + B_f_ * error;
  ks_ = A_s_ * ks_ + B_s_ * error;
}

double DualRateLearner::gamma1() const { return std::max(gamma_min_, K_ * (kf_ + ks_) + M_); }

}  // namespace neuroloco
