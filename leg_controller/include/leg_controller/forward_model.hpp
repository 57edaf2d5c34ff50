// The forward model (paper Eq. 4): the ground force a leg expects from its own knee command.
#pragma once

#include "scenario/controller_params.hpp"

namespace neuroloco {

class ForwardModel {
 public:
  explicit ForwardModel(const ControllerParams& p) : alpha_(p.alpha), rho_(p.rho) {}

  // Eq. 4, one step from the knee motor neuron output theta2(n):
  //   G(n) = 1 if theta2(n) <= theta2(n-1) else 0      (the knee extends or holds: stance expected)
  //   F_e(n+1) = alpha (rho G(n) + (1 - rho) F_e(n))
  // The first call has no theta2(n-1) and takes G = 1.
  void step(double theta2);

  double expected() const { return fe_; }  // F_e(n+1) after step n
  int stance_expected() const { return g_; }

  // The value F_e settles at under a constant G: F = alpha rho G / (1 - alpha (1 - rho)).
  static double fixed_point(double alpha, double rho, int G) { return alpha * rho * G / (1.0 - alpha * (1.0 - rho)); }

 private:
  double alpha_, rho_;
  double fe_ = 0;
  double prev_ = 0;
  bool has_prev_ = false;
  int g_ = 0;
};

}  // namespace neuroloco
