#include "common/vrn.hpp"

#include <cmath>

namespace neuroloco {

// H1 = tanh( w X + w Y + b);  H2 = tanh(-w X - w Y + b);  H3 = tanh( w X - w Y + b);  H4 = tanh(-w X + w Y + b)
// out = 0.5 H1 + 0.5 H2 - 0.5 H3 - 0.5 H4  (linear output neuron)
double Vrn::hidden_sum(double X, double Y) {
  const double h1 = std::tanh(kW * X + kW * Y + kBias);
  const double h2 = std::tanh(-kW * X - kW * Y + kBias);
  const double h3 = std::tanh(kW * X - kW * Y + kBias);
  const double h4 = std::tanh(-kW * X + kW * Y + kBias);
  return 0.5 * h1 + 0.5 * h2 - 0.5 * h3 - 0.5 * h4;
}

double Vrn::step(double x, double y) {
  out_ = h_;                   // output layer from the hidden layer of step n
  h_ = hidden_sum(X_, Y_);     // hidden layer from the input layer of step n
  X_ = std::tanh(kInX * x);    // input layer from the inputs of step n
  Y_ = std::tanh(kInY * y);
  return out_;
}

double Vrn::map(double x, double y) { return hidden_sum(std::tanh(kInX * x), std::tanh(kInY * y)); }

double Vrn::small_signal_gain() {
  // map = 0.5 (f(X+Y) - f(X-Y)) with f(u) = tanh(w u + b) + tanh(-w u + b), even in u, so
  // map ~= f''(0) X Y, f''(0) = 2 w^2 tanh''(b), tanh''(z) = -2 tanh(z) (1 - tanh(z)^2); X ~= 1.75 x, Y ~= 5 y.
  const double t = std::tanh(kBias);
  const double f2 = 2.0 * kW * kW * (-2.0 * t * (1.0 - t * t));
  return f2 * kInX * kInY;
}

}  // namespace neuroloco
