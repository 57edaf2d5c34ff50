#include "leg_controller/pcpg.hpp"

#include <algorithm>

namespace neuroloco {

PcpgChannel::PcpgChannel(double beta, int initial_steps)
    : beta_(beta), n_rise_(std::max(1, initial_steps)), n_fall_(std::max(1, initial_steps)) {}

double PcpgChannel::step(double o) {
  // Eq. 2: a^P(n) = +1 if o(n) >= beta, else -1.
  const int a = o >= beta_ ? 1 : -1;
  if (a != activity_) {
    // A phase of the other kind ended at step n_ (its N = max(n)); never below 1, so never a division by 0.
    if (activity_ == 1) n_rise_ = std::max(1, n_);
    if (activity_ == -1) n_fall_ = std::max(1, n_);
    activity_ = a;
    n_ = 0;
  } else {
    ++n_;
  }
  // o^P(n) = k n + b: k = 2/N, b = -1 while rising; k = -2/N, b = 1 while falling. A phase that lasts longer
  // than the last one holds the end value.
  if (a == 1)
    out_ = std::min(1.0, -1.0 + 2.0 * n_ / n_rise_);
  else
    out_ = std::max(-1.0, 1.0 - 2.0 * n_ / n_fall_);
  return out_;
}

Pcpg::Pcpg(const ControllerParams& p) : c1_(p.beta, p.pcpg_initial_steps), c2_(p.beta, p.pcpg_initial_steps) {}

}  // namespace neuroloco
