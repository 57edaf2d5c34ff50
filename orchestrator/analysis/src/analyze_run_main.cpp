// analyze_run RUN_DIR: reads RUN_DIR/telemetry.csv, writes the gait analysis into RUN_DIR/summary.json (keeping
// the top-level keys it does not own, such as "timing"), RUN_DIR/gait_phases.csv and RUN_DIR/stance.csv, and
// prints a short summary. Options: RUN_DIR/scenario.yaml's "analysis" section if present, then --set overrides.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "analysis/gait_analysis.hpp"
#include "analysis/fault_analysis.hpp"
#include "analysis/summary_json.hpp"
#include "analysis/telemetry.hpp"

namespace fs = std::filesystem;
using namespace neuroloco;
using namespace neuroloco::analysis;

namespace {

// Writes via a temporary file and a rename, so a reader never sees half a file.
void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
    out << text;
    if (!out.flush()) throw std::runtime_error(tmp.string() + ": write failed");
  }
  fs::rename(tmp, path);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Gait analysis of a run directory: telemetry.csv -> summary.json (see docs/analysis.md)"};
  std::string run_dir;
  std::vector<std::string> sets;
  bool check = false, quiet = false, list = false;
  app.add_option("RUN_DIR", run_dir, "run directory holding telemetry.csv");
  app.add_option("--set", sets, "override an analysis option: KEY=VALUE (e.g. debounce_s=0.1); see --list-options");
  app.add_flag("--check", check, "exit with status 2 unless every issue-5 requirement check passes");
  app.add_flag("--quiet", quiet, "print nothing on success");
  app.add_flag("--list-options", list, "print the analysis options with defaults, ranges and meaning, and exit");
  CLI11_PARSE(app, argc, argv);

  const auto& table = analysis_param_table();
  if (list) {
    std::cout << table.describe();
    return 0;
  }
  if (run_dir.empty()) {
    std::cerr << "analyze_run: RUN_DIR is required (see --help)\n";
    return 1;
  }
  try {
    const fs::path dir(run_dir);
    AnalysisOptions opt = table.defaults();
    const fs::path scenario = dir / "scenario.yaml";
    if (fs::exists(scenario)) {
      YAML::Node root;
      try {
        root = YAML::LoadFile(scenario.string());
      } catch (const YAML::Exception& e) {
        throw ParamError(scenario.string() + ": " + e.what());
      }
      if (root.IsMap() && root[table.section()]) opt = table.load(root[table.section()], scenario.string());
    }
    for (const auto& kv : sets) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw ParamError("--set " + kv + ": expected KEY=VALUE");
      std::string key = kv.substr(0, eq);
      if (key.rfind(table.section() + ".", 0) == 0) key = key.substr(table.section().size() + 1);
      table.set(opt, key, kv.substr(eq + 1), "--set");
    }

    const GaitSummary s = analyze_run_dir(dir.string(), opt);

    const fs::path summary = dir / "summary.json";
    const std::string existing = fs::exists(summary) ? read_file(summary) : std::string();
    std::string merged;
    try {
      merged = merge_summary_json(existing, s);
    } catch (const JsonError& e) {
      throw std::runtime_error(summary.string() + ": cannot merge into it (" + e.what() + ")");
    }
    write_file(summary, merged);
    std::ostringstream phases, stance;
    write_phase_series_csv(phases, s);
    write_stance_csv(stance, s);
    write_file(dir / "gait_phases.csv", phases.str());
    write_file(dir / "stance.csv", stance.str());

    if (!quiet) std::cout << human_summary(s) << "wrote " << summary.string() << ", gait_phases.csv, stance.csv\n";
    if (check && !s.checks.all) return 2;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "analyze_run: " << e.what() << "\n";
    return 1;
  }
}
