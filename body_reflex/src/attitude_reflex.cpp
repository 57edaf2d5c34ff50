#include "body_reflex/attitude_reflex.hpp"

#include <cmath>
#include <stdexcept>

namespace neuroloco {

LegReflex::LegReflex(const ReflexParams& p, int leg, double dt)
    : p_(p), roll_sign_(kRollSign.at(static_cast<std::size_t>(leg))),
      pitch_sign_(kPitchSign.at(static_cast<std::size_t>(leg))), dt_(dt) {}

ReflexCommand LegReflex::step(double roll, double pitch, double grf) {
  // VRN(N2, N3) ~ c N2 N3 from the input layer of step n-1. N4 and N5 are linear readouts of the VRN's linear
  // output neuron, so they are one layer with it (no extra step). A positive gate means this leg's corner is
  // low and the leg is loaded: extend it (hip2 back, knee extended).
  gate_.step(n2_, n3_);
  const double r = p_.output_retention;
  out_.hip2 = r * out_.hip2 + (1.0 - r) * (-p_.hip2_weight * gate_.output());
  out_.knee = r * out_.knee + (1.0 - r) * (-p_.knee_weight * gate_.output());
  // Input layer, from the sensors of step n and N1 of step n-1.
  const double u = roll_sign_ * p_.roll_gain * roll + pitch_sign_ * p_.pitch_gain * pitch;
  n2_ = std::tanh(u + n1_);
  double du = 0;
  if (has_prev_)
    du = (roll_sign_ * p_.roll_rate_gain * (roll - prev_roll_) + pitch_sign_ * p_.pitch_rate_gain * (pitch - prev_pitch_)) / dt_;
  a1_ = p_.rate_retention * a1_ + (1.0 - p_.rate_retention) * du;  // N1: recurrent leaky differencer
  n1_ = std::tanh(a1_);
  n3_ = std::tanh(p_.grf_gain * std::max(0.0, grf) / p_.grf_norm);
  prev_roll_ = roll;
  prev_pitch_ = pitch;
  has_prev_ = true;
  return out_;
}

static const ReflexParams& checked(const ReflexParams& p) {
  reflex_param_table().check(p);
  return p;
}
static double checked_dt(double dt) {
  if (!(dt > 0 && dt <= 1.0))
    throw ParamError("reflex: control period " + format_number(dt) + " s must lie in (0, 1] s");
  return dt;
}

AttitudeReflex::AttitudeReflex(const ReflexParams& p, double dt)
    : p_(checked(p)),
      dt_(checked_dt(dt)),
      legs_{LegReflex(p_, 0, dt_), LegReflex(p_, 1, dt_), LegReflex(p_, 2, dt_), LegReflex(p_, 3, dt_)} {}

void AttitudeReflex::reset() {
  legs_ = {LegReflex(p_, 0, dt_), LegReflex(p_, 1, dt_), LegReflex(p_, 2, dt_), LegReflex(p_, 3, dt_)};
  rejected_ = 0;
}

std::array<ReflexCommand, 4> AttitudeReflex::step(const ReflexInput& in) {
  std::array<ReflexCommand, 4> out{};
  if (!p_.enabled) return out;
  bool finite = std::isfinite(in.roll) && std::isfinite(in.pitch);
  for (double f : in.grf) finite = finite && std::isfinite(f);
  if (!finite) {
    ++rejected_;
    return out;
  }
  for (std::size_t i = 0; i < 4; ++i) out[i] = legs_[i].step(in.roll, in.pitch, in.grf[i]);
  return out;
}

}  // namespace neuroloco
