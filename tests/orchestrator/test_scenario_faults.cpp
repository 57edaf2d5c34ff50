// The scenario's `faults` list and `base:` key: parsed, checked against the run, written back out, and
// refused with a message that names what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenario/scenario.hpp"

namespace fs = std::filesystem;
using namespace neuroloco;

namespace {

const std::string kFlat = std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/flat.yaml";

// The message of the ParamError that loading with these overrides throws ("" if none).
std::string refusal(const std::vector<std::string>& sets) {
  try {
    Scenario::load(kFlat, sets);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ScenarioFaults, AreParsedSortedAndWrittenBack) {
  const Scenario s =
      Scenario::load(kFlat, {"faults=[{at: 12, kill: body_reflex}, {at: 6.5, kill: LH, restart_after: 1.5}]"});
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].kill, "LH");
  EXPECT_EQ(s.faults[0].process(), "leg_LH");
  EXPECT_DOUBLE_EQ(s.faults[0].restart_at(), 8.0);
  EXPECT_EQ(s.faults[1].process(), "body_reflex");
  EXPECT_FALSE(s.faults[1].restarts());
  const Scenario back = Scenario::from_yaml(s.to_yaml(), "round trip");
  ASSERT_EQ(back.faults.size(), 2u);
  EXPECT_EQ(back.faults[0].kill, "LH");
  EXPECT_DOUBLE_EQ(back.faults[0].at, 6.5);
  EXPECT_DOUBLE_EQ(back.faults[0].restart_after, 1.5);
  EXPECT_LT(back.faults[1].restart_after, 0);
}

TEST(ScenarioFaults, BadFaultsAreRefusedNamingTheProblem) {
  EXPECT_NE(refusal({"faults=[{at: 5, kil: RF}]"}).find("did you mean 'kill'"), std::string::npos);
  EXPECT_NE(refusal({"faults=[{at: 5, kill: RX}]"}).find("expected one of RF, RH, LF, LH, body_reflex"),
            std::string::npos);
  EXPECT_NE(refusal({"faults=[{kill: RF}]"}).find("needs both 'at' and 'kill'"), std::string::npos);
  EXPECT_NE(refusal({"faults=[{at: 25, kill: RF}]"}).find("within the run"), std::string::npos);
  EXPECT_NE(refusal({"faults=[{at: 19, kill: RF, restart_after: 2}]"}).find("after the run's end"),
            std::string::npos);
  EXPECT_NE(refusal({"faults=[{at: 5, kill: RF, restart_after: 0}]"}).find("must be > 0"), std::string::npos);
  EXPECT_NE(refusal({"faults=[{at: 5, kill: RF, restart_after: 3}, {at: 7, kill: RF}]"}).find("is not running then"),
            std::string::npos);
  EXPECT_NE(refusal({"faults={at: 5}"}).find("must be a list"), std::string::npos);
  EXPECT_NE(refusal({"faults=[{at: soon, kill: RF}]"}).find("expected a number"), std::string::npos);
  // A kill at the very tick of the same process's restart is allowed (it is restarted, then killed again).
  EXPECT_EQ(refusal({"faults=[{at: 5, kill: RF, restart_after: 1}, {at: 6, kill: RF}]"}), "");
}

TEST(ScenarioFaults, BaseScenarioIsInheritedAndOverridden) {
  const Scenario flat = Scenario::load(kFlat);
  const Scenario f = Scenario::load(std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/fault_leg.yaml");
  EXPECT_EQ(f.run.name, "fault_leg");
  EXPECT_DOUBLE_EQ(f.run.duration, 30.0);
  EXPECT_DOUBLE_EQ(f.controller.MI, flat.controller.MI);  // from flat.yaml
  EXPECT_DOUBLE_EQ(f.reflex.roll_gain, flat.reflex.roll_gain);
  ASSERT_EQ(f.faults.size(), 1u);
  EXPECT_EQ(f.faults[0].kill, "RF");
  // --set replaces the inherited list as a whole.
  const Scenario none = Scenario::load(std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/fault_leg.yaml", {"faults=[]"});
  EXPECT_TRUE(none.faults.empty());

  const fs::path dir = fs::path(::testing::TempDir()) / ("neuroloco_base_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "base: missing.yaml\n";
  try {
    Scenario::load((dir / "a.yaml").string());
    ADD_FAILURE() << "a missing base was accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "b.yaml") << "base: b.yaml\n";
  EXPECT_THROW(Scenario::load((dir / "b.yaml").string()), ParamError);  // a cycle
  fs::remove_all(dir);
}

// The imposed-rhythm scenarios run the circuits open loop from their gait; a start that names no gait is refused.
TEST(ScenarioModes, ImposedScenariosNameTheirGaitAndRefuseAStartWithout) {
  for (const auto& [file, gait] : {std::pair<const char*, const char*>{"trot_imposed.yaml", "trot"},
                                   std::pair<const char*, const char*>{"walk_imposed.yaml", "ds_walk"}}) {
    const std::string path = std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/" + file;
    const Scenario s = Scenario::load(path);
    EXPECT_EQ(s.controller.mode, "imposed") << file;
    EXPECT_EQ(s.run.cpg_start, gait) << file;
    EXPECT_THROW(Scenario::load(path, {"cpg_start=in_phase"}), ParamError) << file;
    EXPECT_THROW(Scenario::load(path, {"cpg_start=random"}), ParamError) << file;
  }
  EXPECT_EQ(Scenario::load(kFlat).controller.mode, "paper");
  EXPECT_THROW(Scenario::load(kFlat, {"controller.mode=fixed"}), ParamError);
}

// The stumble reflex's box scenario is the imposed walk's box scenario with the stumble reflex on, and nothing else.
TEST(ScenarioModes, TheStumbleBoxScenarioDiffersFromTheWalksOnlyByTheStumbleReflex) {
  const std::string dir = std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/";
  const Scenario base = Scenario::load(dir + "obstacle_imposed.yaml");
  Scenario st = Scenario::load(dir + "obstacle_imposed_stumble.yaml");
  EXPECT_EQ(base.controller.stumble_knee, 0.0);
  EXPECT_EQ(base.controller.stumble_hip2, 0.0);
  EXPECT_GT(st.controller.stumble_knee, 0.0);
  ASSERT_NE(st.to_yaml(), base.to_yaml());
  st.run.name = base.run.name;
  st.controller.stumble_knee = base.controller.stumble_knee;
  st.controller.stumble_hip2 = base.controller.stumble_hip2;
  st.controller.stumble_force = base.controller.stumble_force;
  st.controller.stumble_swing_margin = base.controller.stumble_swing_margin;
  st.controller.stumble_retention = base.controller.stumble_retention;
  EXPECT_EQ(st.to_yaml(), base.to_yaml());
}


// The `analysis:` section is the analysis's: the scenario keeps it (a file's section under `--set analysis.KEY`)
// and writes it back to scenario.yaml, where the analysis reads it.
TEST(ScenarioAnalysis, SectionIsKeptOverriddenAndWrittenBack) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("neuroloco_analysis_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "s.yaml";
  std::ofstream(file) << "base: " << kFlat << "\nanalysis: {window_s: 4, debounce_s: 0.05}\n";
  const Scenario s = Scenario::load(file.string(), {"analysis.window_s=3"});
  const Scenario back = Scenario::from_yaml(s.to_yaml(), "round trip");
  EXPECT_NE(back.analysis.find("window_s: 3"), std::string::npos) << back.analysis;
  EXPECT_NE(back.analysis.find("debounce_s: 0.05"), std::string::npos) << back.analysis;
  EXPECT_TRUE(Scenario::load(kFlat).analysis.empty());
  std::ofstream(file) << "base: " << kFlat << "\nanalysis: [1, 2]\n";
  EXPECT_THROW(Scenario::load(file.string()), ParamError);
  fs::remove_all(dir);
}
