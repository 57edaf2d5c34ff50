// Post-processing of the CPG (PCPG, paper Eq. 2): turns each CPG output into a linear ramp.
#pragma once

#include "scenario/controller_params.hpp"

namespace neuroloco {

// One channel: activity +1 while o >= beta, else -1. During a +1 phase the output rises linearly from -1 to
// +1, during a -1 phase it falls from +1 to -1. Each ramp spans N steps, N being the length of the last
// completed phase of the same kind (Eq. 2: o^P(n) = k n + b, k = +-2/N, b = -+1, n = 0..N, N = max(n)).
class PcpgChannel {
 public:
  PcpgChannel(double beta, int initial_steps);
  double step(double o);  // one step; returns the output for this step
  double output() const { return out_; }
  int activity() const { return activity_; }
  int rise_steps() const { return n_rise_; }  // N of the last completed +1 phase (or the initial guess)
  int fall_steps() const { return n_fall_; }

 private:
  double beta_;
  int activity_ = 0;  // 0 until the first step
  int n_ = 0;         // steps since the current phase began (0 on its first step)
  int n_rise_, n_fall_;
  double out_ = 0;
};

class Pcpg {
 public:
  explicit Pcpg(const ControllerParams& p);
  void step(double o1, double o2) {
    c1_.step(o1);
    c2_.step(o2);
  }
  double out1() const { return c1_.output(); }
  double out2() const { return c2_.output(); }

 private:
  PcpgChannel c1_, c2_;
};

}  // namespace neuroloco
