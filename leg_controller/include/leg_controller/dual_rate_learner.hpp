// Dual-rate learning of the sensory feedback gain (paper Eq. 5, after Smith et al.'s two-state model of
// motor adaptation): a fast and a slow linear learner in parallel, driven by the error between the real and
// the expected ground force.
#pragma once

#include "scenario/controller_params.hpp"

namespace neuroloco {

class DualRateLearner {
 public:
  // Throws ParamError unless A_s > A_f and B_s < B_f (the slow learner retains more and learns less).
  explicit DualRateLearner(const ControllerParams& p);

  // Eq. 5 with e(n) = F_r(n) - F_e(n):
  //   K_f(n+1) = A_f K_f(n) + B_f e(n);   K_s(n+1) = A_s K_s(n) + B_s e(n)
  void step(double error);

  double fast() const { return kf_; }
  double slow() const { return ks_; }
  // gamma1(n) = K (K_f(n) + K_s(n)) + M, clamped below at gamma_min; gamma2 = gamma1 + 0.005.
  double gamma1() const;
  double gamma2() const { return gamma1() + gamma2_offset_; }

  // The value a learner settles at under a constant error: K = B e / (1 - A).
  static double fixed_point(double A, double B, double e) { return B * e / (1.0 - A); }

 private:
  double A_s_, A_f_, B_s_, B_f_, K_, M_, gamma2_offset_, gamma_min_;
  double kf_ = 0, ks_ = 0;
};

}  // namespace neuroloco
