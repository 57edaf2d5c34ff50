// make_synthetic_run DIR [--gait NAME] [--duration S] [--drop S] [--fall] [--timing]: writes DIR/telemetry.csv
// (every contract column) from the synthetic generator of the analysis tests, for trying analyze_run and
// tools/report.py without a simulator. --timing also writes a summary.json holding only a "timing" section, as the
// orchestrator would, to show that analyze_run keeps it.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include <CLI/CLI.hpp>

#include "synthetic_telemetry.hpp"

using namespace neuroloco::analysis;
using namespace neuroloco::analysis::testing;

int main(int argc, char** argv) {
  CLI::App app{"Write a synthetic run directory (telemetry.csv) for the analysis tools"};
  std::string dir, gait = "ds_walk";
  double duration = 20, drop = 4;
  bool fall = false, timing = false, flicker = false;
  app.add_option("DIR", dir, "run directory to create")->required();
  app.add_option("--gait", gait, "trot|pace|bound|pronk|ls_walk|ds_walk|switch (in phase, then a walk from 12 s)|irregular");
  app.add_option("--duration", duration, "simulated seconds");
  app.add_option("--drop", drop, "time of the drop (s)");
  app.add_flag("--fall", fall, "pitch the trunk over from 14 s");
  app.add_flag("--flicker", flicker, "add 1-2 tick contact flickers");
  app.add_flag("--timing", timing, "also write a summary.json with a timing section");
  CLI11_PARSE(app, argc, argv);

  SyntheticRun r;
  r.duration_s = duration;
  r.drop_s = drop;
  const auto pick = [](const std::string& g) -> SyntheticGait {
    if (g == "trot") return trot();
    if (g == "pace") return pace();
    if (g == "bound") return bound();
    if (g == "pronk") return pronk();
    if (g == "ls_walk") return lateral_sequence_walk();
    SyntheticGait d = diagonal_sequence_walk();
    d.stride_s = 1.4;
    d.clearance_m = {0.06, 0.04, 0.06, 0.04};
    return d;
  };
  if (gait == "switch") {
    r.gait = [pick, drop](double t) { return t < drop + 8 ? pronk() : pick("ds_walk"); };
  } else if (gait == "irregular") {
    r.gait = [drop](double t) {
      SyntheticGait g = trot();
      std::mt19937 rng(static_cast<unsigned>(std::floor((t - drop) / 1.2)) + 7u);
      std::uniform_real_distribution<double> u(0, 1);
      g.offset = {0, u(rng), u(rng), u(rng)};
      return g;
    };
  } else {
    const SyntheticGait g = pick(gait);
    r.gait = [g](double) { return g; };
  }
  r.gamma = [drop](double t, int leg) {
    if (t < drop) return 0.08;
    return 0.08 + (0.08 + 0.01 * leg) * (1 - std::exp(-(t - drop) / 2.5)) + 0.01 * std::sin(7 * t + leg);
  };
  if (fall) r.pitch = [](double t) { return t < 14 ? 0.02 * std::sin(2 * t) : std::max(-1.2, -0.3 * (t - 14)); };
  if (flicker)
    for (int k = 0; k < 40; ++k) r.overrides.push_back({k % 4, drop + 0.37 * k + 0.5, 1 + k % 2, k % 3 == 0});

  std::filesystem::create_directories(dir);
  std::ofstream(std::filesystem::path(dir) / "telemetry.csv") << to_csv(make_telemetry(r));
  if (timing)
    std::ofstream(std::filesystem::path(dir) / "summary.json")
        << "{\n  \"timing\": {\"wall_s\": 1.5, \"rtf\": 13.3, \"loop_us_p50\": 420, \"loop_us_p99\": 900}\n}\n";
  std::cout << "wrote " << (std::filesystem::path(dir) / "telemetry.csv").string() << "\n";
  return 0;
}
