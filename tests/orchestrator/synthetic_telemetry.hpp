// A generator of synthetic telemetry for the analysis tests: each leg steps with a prescribed phase offset, duty
// factor, stride period and swing clearance, so the truth is known. Leg L is in stance while
//   frac((t - drop) / stride - offset_L(t)) < duty,
// so its stance onsets fall at t = drop + (k + offset_L) * stride and its phase relative to RF is
// offset_L - offset_RF. The gait may change with time (a function of t). Before the drop the robot is held in
// the air (phase "held", feet up, no contact).
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/telemetry.hpp"

namespace neuroloco::analysis::testing {

struct SyntheticGait {
  std::array<double, 4> offset{0, 0, 0, 0};  // RF, RH, LF, LH (cycles)
  double duty = 0.6;
  double stride_s = 1.2;
  std::array<double, 4> clearance_m{0.05, 0.05, 0.05, 0.05};
};

inline SyntheticGait gait_with_offsets(double rh, double lf, double lh, double duty = 0.6) {
  SyntheticGait g;
  g.offset = {0, rh, lf, lh};
  g.duty = duty;
  return g;
}
inline SyntheticGait trot() { return gait_with_offsets(0.5, 0.5, 0.0); }
inline SyntheticGait pace() { return gait_with_offsets(0.0, 0.5, 0.5); }
inline SyntheticGait bound() { return gait_with_offsets(0.5, 0.0, 0.5); }
inline SyntheticGait pronk() { return gait_with_offsets(0.0, 0.0, 0.0); }
inline SyntheticGait lateral_sequence_walk() { return gait_with_offsets(0.75, 0.5, 0.25, 0.75); }
inline SyntheticGait diagonal_sequence_walk() { return gait_with_offsets(0.25, 0.5, 0.75, 0.7); }

// A contact flag forced to `stance` for `ticks` ticks from time t (a flicker or a broken stance).
struct ContactOverride {
  int leg;
  double t;
  int ticks;
  bool stance;
};

struct SyntheticRun {
  double rate_hz = 60;
  double duration_s = 20;
  double drop_s = 4;
  std::function<SyntheticGait(double t)> gait = [](double) { return trot(); };
  double speed_mps = 0.12;
  double stand_z_m = 0.38;
  std::function<double(double t)> roll = [](double t) { return 0.01 * std::sin(3 * t); };
  std::function<double(double t)> pitch = [](double t) { return 0.02 * std::sin(2 * t); };
  std::function<double(double t)> z;  // default: stand_z_m after the drop, 0.5 held
  std::function<double(double t, int leg)> gamma = [](double t, int) { return t < 4 ? 0.08 : 0.15; };
  std::vector<ContactOverride> overrides;
};

inline Telemetry make_telemetry(const SyntheticRun& run) {
  constexpr double kTwoPi = 6.283185307179586;
  Telemetry tel;
  const int n = static_cast<int>(std::lround(run.duration_s * run.rate_hz)) + 1;
  tel.reserve(static_cast<std::size_t>(n));
  std::array<std::vector<double>, 4> cpg1, cpg2;
  for (int i = 0; i < n; ++i) {
    const double t = i / run.rate_hz;
    const bool running = t >= run.drop_s - 1e-9;
    tel.tick.push_back(i);
    tel.t.push_back(t);
    tel.running.push_back(running);
    tel.x.push_back(running ? run.speed_mps * (t - run.drop_s) : 0.0);
    tel.y.push_back(0);
    tel.z.push_back(run.z ? run.z(t) : running ? run.stand_z_m : 0.5);
    tel.roll.push_back(running ? run.roll(t) : 0.0);
    tel.pitch.push_back(running ? run.pitch(t) : 0.0);
    tel.yaw.push_back(0);
    tel.vx.push_back(running ? run.speed_mps : 0.0);
    const SyntheticGait g = run.gait(t);
    for (std::size_t leg = 0; leg < 4; ++leg) {
      auto& L = tel.legs[leg];
      // 1e-7 cycle keeps onsets that fall exactly on a tick on that tick despite rounding.
      const double s = (t - run.drop_s) / g.stride_s - g.offset[leg] + 1e-7;
      const double u = s - std::floor(s);
      const bool stance = running && u < g.duty;
      L.contact.push_back(stance ? 1 : 0);
      L.grf.push_back(stance ? 60.0 + 20.0 * std::sin(3.14159265358979 * u / g.duty) : 0.0);
      double fz = 0.10;  // held in the air
      if (running) fz = stance ? -0.004 : g.clearance_m[leg] * std::sin(3.14159265358979 * (u - g.duty) / (1 - g.duty));
      L.foot_height.push_back(fz);
      L.gamma1.push_back(run.gamma(t, static_cast<int>(leg)));
      L.alive.push_back(1);
      cpg1[leg].push_back(0.88 * std::sin(kTwoPi * s));
      cpg2[leg].push_back(0.88 * std::cos(kTwoPi * s));
    }
  }
  for (const auto& o : run.overrides) {
    const auto i0 = static_cast<std::size_t>(std::lround(o.t * run.rate_hz));
    auto& L = tel.legs[static_cast<std::size_t>(o.leg)];
    for (std::size_t i = i0; i < i0 + static_cast<std::size_t>(o.ticks) && i < L.contact.size(); ++i) {
      L.contact[i] = o.stance ? 1 : 0;
      L.grf[i] = o.stance ? 50.0 : 0.0;
      if (!o.stance) L.foot_height[i] = 0.002;
    }
  }
  for (std::size_t leg = 0; leg < 4; ++leg) {
    tel.extra[leg_column(static_cast<int>(leg), "o1")] = cpg1[leg];
    tel.extra[leg_column(static_cast<int>(leg), "o2")] = cpg2[leg];
  }
  tel.extra["loop_us"] = std::vector<double>(static_cast<std::size_t>(n), 450.0);
  return tel;
}

// The telemetry as CSV text in the columns' declared order (scenario/telemetry.hpp); columns the Telemetry does not
// hold are 0.
// `omit` drops columns by name; `extra_columns` appends columns of zeros (to test tolerance).
inline std::string to_csv(const Telemetry& tel, const std::vector<std::string>& omit = {},
                          const std::vector<std::string>& extra_columns = {}) {
  std::vector<std::string> cols(kTrunkColumns.begin(), kTrunkColumns.end());
  for (int leg = 0; leg < 4; ++leg)
    for (const char* c : kLegColumns) cols.push_back(leg_column(leg, c));
  cols.push_back(kLoopColumn);
  for (const auto& e : extra_columns) cols.push_back(e);
  std::vector<std::string> kept;
  for (const auto& c : cols) {
    bool drop = false;
    for (const auto& o : omit) drop = drop || o == c;
    if (!drop) kept.push_back(c);
  }
  auto value = [&](const std::string& c, std::size_t i) -> std::string {
    std::ostringstream v;
    v.precision(10);
    auto pose = [&](const std::vector<double>& col) { v << col[i]; };
    if (c == "phase") return tel.running[i] ? "running" : "held";
    if (c == "tick") pose(tel.tick);
    else if (c == "t") pose(tel.t);
    else if (c == "x") pose(tel.x);
    else if (c == "y") pose(tel.y);
    else if (c == "z") pose(tel.z);
    else if (c == "roll") pose(tel.roll);
    else if (c == "pitch") pose(tel.pitch);
    else if (c == "yaw") pose(tel.yaw);
    else if (c == "vx") pose(tel.vx);
    else {
      bool done = false;
      for (std::size_t leg = 0; leg < 4 && !done; ++leg) {
        const auto& L = tel.legs[leg];
        const std::string p = std::string(kLegNames[leg]) + "_";
        if (c == p + "contact") pose(L.contact), done = true;
        else if (c == p + "grf") pose(L.grf), done = true;
        else if (c == p + "foot_height") pose(L.foot_height), done = true;
        else if (c == p + "gamma1") pose(L.gamma1), done = true;
        else if (c == p + "alive") pose(L.alive), done = true;
      }
      if (!done) {
        const auto it = tel.extra.find(c);
        if (it != tel.extra.end()) v << it->second[i];
        else v << 0;
      }
    }
    return v.str();
  };
  std::ostringstream out;
  for (std::size_t k = 0; k < kept.size(); ++k) out << (k ? "," : "") << kept[k];
  out << "\n";
  for (std::size_t i = 0; i < tel.size(); ++i) {
    for (std::size_t k = 0; k < kept.size(); ++k) out << (k ? "," : "") << value(kept[k], i);
    out << "\n";
  }
  return out.str();
}

}  // namespace neuroloco::analysis::testing
