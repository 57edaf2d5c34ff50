// Velocity regulating network (VRN): seven tanh neurons that approximately multiply two signals.
// Used by each leg's circuit (CPG amplitude times the speed input v) and by the reflex network (the attitude
// term gated by the leg's own ground force, so that only stance legs respond).
#pragma once

namespace neuroloco {

class Vrn {
 public:
  // Weights of the lab's VRN (AMOS II, Lilibot): input neurons X, Y, four hidden neurons, linear output.
  static constexpr double kInX = 1.75;      // X = tanh(1.75 x)
  static constexpr double kInY = 5.0;       // Y = tanh(5 y)
  static constexpr double kW = 1.7246;      // hidden weights
  static constexpr double kBias = -2.48285; // hidden bias

  // One discrete step: every layer is computed from the previous step's outputs of the layer below, so the
  // output lags the inputs by three steps (input, hidden, output layer).
  double step(double x, double y);
  double output() const { return out_; }
  void reset() { *this = Vrn{}; }

  // The settled input-output map (all three layers at rest for constant inputs).
  static double map(double x, double y);
  // d^2 map / dx dy at the origin: for small inputs map(x, y) ~= small_signal_gain() * x * y.
  static double small_signal_gain();

 private:
  static double hidden_sum(double X, double Y);
  double X_ = 0, Y_ = 0;  // input layer outputs
  double h_ = 0;          // output of the hidden layer, already summed with the output weights
  double out_ = 0;
};

}  // namespace neuroloco
