// The orchestrator's run directory: a short in-process run written through RunDirectory holds what
// docs/architecture.md ("A run on disk") promises, with the scenario's own analysis options; a directory that
// holds a run is refused, and so is an analysis option the analysis does not have.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analysis/json.hpp"
#include "orchestrator/run_dir.hpp"
#include "run/inprocess.hpp"

namespace fs = std::filesystem;
using namespace neuroloco;

namespace {

const std::string kFlat = std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/flat.yaml";

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("neuroloco_rundir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(RunDirectory, AnInProcessRunWritesEveryFileWithTheScenariosAnalysisOptions) {
  const Scenario s = Scenario::load(kFlat, {"duration=3", "hold_until=1", "analysis.window_s=1.5"});
  const fs::path dir = fresh("run");
  RunOutcome o;
  {
    RunDirectory rd(dir.string(), s, "inprocess");
    RunSinks sinks;
    sinks.row = [&](const TelemetryRecord& r) { rd.add_row(r); };
    sinks.event = [&](double t, const std::string& kind, const std::string& detail) { rd.add_event(t, kind, detail, 0); };
    o.timing = run_inprocess(s, sinks);
    o.completed = true;
    rd.finish(o);
    EXPECT_EQ(rd.rows(), s.ticks());
    EXPECT_EQ(rd.analysis_error(), "");
  }
  EXPECT_EQ(o.timing.ticks, s.ticks());
  const std::string tel = slurp(dir / "telemetry.csv");
  EXPECT_EQ(static_cast<long>(std::count(tel.begin(), tel.end(), '\n')), s.ticks() + 1);  // the header and a row a tick
  EXPECT_EQ(tel.substr(0, tel.find('\n')), telemetry_header());
  EXPECT_NE(slurp(dir / "events.csv").find(",drop,"), std::string::npos);
  EXPECT_NE(slurp(dir / "scenario.yaml").find("window_s: 1.5"), std::string::npos);
  const analysis::Json summary = analysis::Json::parse(slurp(dir / "summary.json"));
  EXPECT_DOUBLE_EQ(summary.at("analysis").at("options").at("window_s").as_number(), 1.5);
  EXPECT_NE(summary.at("timing").find("rtf"), nullptr);
  for (const char* f : {"gait_phases.csv", "stance.csv"}) EXPECT_TRUE(fs::exists(dir / f)) << f;

  EXPECT_THROW(RunDirectory(dir.string(), s, "inprocess"), std::runtime_error);  // it holds a run now
  fs::remove_all(dir);
}

TEST(RunDirectory, AnAnalysisOptionTheAnalysisDoesNotHaveIsRefused) {
  EXPECT_THROW(analysis_options(Scenario::load(kFlat, {"analysis.window=3"})), ParamError);
  EXPECT_THROW(analysis_options(Scenario::load(kFlat, {"analysis.window_s=-1"})), ParamError);
  EXPECT_DOUBLE_EQ(analysis_options(Scenario::load(kFlat, {"analysis.window_s=4"})).window_s, 4.0);
}
