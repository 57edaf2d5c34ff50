// Bad scenario files as a user writes them (docs/bad_inputs.md): each is refused with a ParamError whose message
// names the file, the key or line, the value and what is allowed. The parameter machinery's own cases are in
// tests/common/test_params.cpp; these go through Scenario::load, the path `orchestrator run` takes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenario/scenario.hpp"

namespace fs = std::filesystem;
using namespace neuroloco;

namespace {

const std::string kFlat = std::string(NEUROLOCO_SOURCE_DIR) + "/scenarios/flat.yaml";

// The message of the ParamError that loading a scenario file of this text (over flat.yaml) throws ("" if none).
std::string refusal_of_file(const std::string& text) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("neuroloco_inputs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "bad.yaml";
  std::ofstream(file) << "base: " << kFlat << "\n" << text;
  std::string message;
  try {
    Scenario::load(file.string());
  } catch (const ParamError& e) {
    message = e.what();
  }
  fs::remove_all(dir);
  return message;
}

}  // namespace

TEST(ScenarioInputs, ASyntaxErrorNamesTheFileAndLine) {
  const std::string e = refusal_of_file("duration: 5\ncontroller: {MI: 0.1\nreflex:\n  enabled: true\n");
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("line "), std::string::npos) << e;
  const std::string tab = refusal_of_file("controller:\n\tMI: 0.1\n");
  EXPECT_NE(tab.find("bad.yaml"), std::string::npos) << tab;
}

TEST(ScenarioInputs, AnUnknownKeyIsRefusedWithTheNearestKnownOne) {
  const std::string top = refusal_of_file("durration: 5\n");
  EXPECT_NE(top.find("bad.yaml: unknown key 'durration' (did you mean 'duration'?)"), std::string::npos) << top;
  const std::string section = refusal_of_file("reflex: {enabeld: false}\n");
  EXPECT_NE(section.find("bad.yaml"), std::string::npos) << section;
  EXPECT_NE(section.find("unknown key 'reflex.enabeld'"), std::string::npos) << section;
  EXPECT_NE(section.find("did you mean 'reflex.enabled'"), std::string::npos) << section;
  const std::string sect = refusal_of_file("controler: {MI: 0.1}\n");
  EXPECT_NE(sect.find("did you mean 'controller'"), std::string::npos) << sect;
}

TEST(ScenarioInputs, AnOutOfRangeValueNamesKeyValueAndRange) {
  const std::string e = refusal_of_file("controller: {MI: 0.5}\n");
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.MI = 0.5 is out of range [0.02, 0.2]"), std::string::npos) << e;
  const std::string rate = refusal_of_file("control_rate: 0\n");
  EXPECT_NE(rate.find("control_rate = 0 is out of range"), std::string::npos) << rate;
}

TEST(ScenarioInputs, NaNAndInfinityAreRefusedByName) {
  for (const char* v : {".nan", ".inf", "-.inf", "nan"}) {
    const std::string e = refusal_of_file(std::string("duration: ") + v + "\n");
    EXPECT_NE(e.find("bad.yaml"), std::string::npos) << v << ": " << e;
    EXPECT_NE(e.find("duration"), std::string::npos) << v << ": " << e;
    EXPECT_NE(e.find("not a finite number"), std::string::npos) << v << ": " << e;
  }
  const std::string nested = refusal_of_file("controller: {MI: .inf}\n");
  EXPECT_NE(nested.find("controller.MI = .inf is not a finite number"), std::string::npos) << nested;
}

TEST(ScenarioInputs, AWrongTypeNamesTheKeyAndTheKindWanted) {
  const std::string word = refusal_of_file("duration: long\n");
  EXPECT_NE(word.find("duration = 'long' is not a number"), std::string::npos) << word;
  const std::string list = refusal_of_file("controller: {MI: [0.1, 0.2]}\n");
  EXPECT_NE(list.find("controller.MI must be a single value"), std::string::npos) << list;
  const std::string flag = refusal_of_file("reflex: {enabled: perhaps}\n");
  EXPECT_NE(flag.find("reflex.enabled = 'perhaps' is not a boolean"), std::string::npos) << flag;
  const std::string section = refusal_of_file("controller: 3\n");
  EXPECT_NE(section.find("'controller' must be a map"), std::string::npos) << section;
  const std::string choice = refusal_of_file("timing: fast\n");
  EXPECT_NE(choice.find("timing = 'fast' is not one of lockstep, realtime"), std::string::npos) << choice;
}

TEST(ScenarioInputs, AFaultNamingAnUnknownProcessIsRefused) {
  const std::string e = refusal_of_file("faults: [{at: 5, kill: simulator}]\n");
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("kill = 'simulator': expected one of RF, RH, LF, LH, body_reflex"), std::string::npos) << e;
  const std::string list = refusal_of_file("faults: [{at: 5, kill: [RF, LH]}]\n");
  EXPECT_NE(list.find("bad.yaml: faults[0].kill must name one process (RF, RH, LF, LH or body_reflex), not a list"),
            std::string::npos)
      << list;
}

TEST(ScenarioInputs, AMissingScenarioFileIsNamed) {
  try {
    Scenario::load("/nonexistent/scenario.yaml");
    ADD_FAILURE() << "a missing scenario file was accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml: no such scenario file"), std::string::npos)
        << e.what();
  }
}
