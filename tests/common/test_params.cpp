#include <gtest/gtest.h>

#include <cmath>

#include "common/params.hpp"

using neuroloco::Param;
using neuroloco::ParamError;
using neuroloco::ParamTable;

namespace {

struct Demo {
  double gain;
  double offset;
  int steps;
  bool enabled;
  std::string mode;
  std::string path;
};

const ParamTable<Demo>& table() {
  static const ParamTable<Demo> t{"demo",
                                  {
                                      {"gain", &Demo::gain, 0.5, 0.0, 1.0, "1", "a gain"},
                                      {"map.offset", &Demo::offset, -0.4, -1.0, 1.0, "rad", "an offset"},
                                      {"steps", &Demo::steps, 25, 1, 1000, "steps", "a count"},
                                      {"enabled", &Demo::enabled, 1, 0, 1, "bool", "a switch"},
                                      Param<Demo>::choice("mode", &Demo::mode, {"fast", "slow"}, "a mode"),
                                      Param<Demo>::text("path", &Demo::path, "a/b.urdf", "a file"),
                                  },
                                  [](const Demo& d) {
                                    if (d.gain > 0.9 && d.steps > 500) throw ParamError("demo: gain and steps too big together");
                                  }};
  return t;
}

std::string error_of(const std::string& yaml) {
  try {
    table().load(YAML::Load(yaml)["demo"], "test.yaml");
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Params, DefaultsAndMissingSection) {
  const Demo d = table().load(YAML::Load("other: 1")["demo"], "test.yaml");
  EXPECT_EQ(d.gain, 0.5);
  EXPECT_EQ(d.offset, -0.4);
  EXPECT_EQ(d.steps, 25);
  EXPECT_TRUE(d.enabled);
}

TEST(Params, LoadsNestedKeysAndEveryKind) {
  const Demo d = table().load(YAML::Load("demo: {gain: 0.25, map: {offset: 0.1}, steps: 7, enabled: false}")["demo"],
                              "test.yaml");
  EXPECT_EQ(d.gain, 0.25);
  EXPECT_EQ(d.offset, 0.1);
  EXPECT_EQ(d.steps, 7);
  EXPECT_FALSE(d.enabled);
}

TEST(Params, OutOfRangeNamesKeyValueAndRange) {
  const std::string e = error_of("demo: {gain: 1.5}");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("demo.gain"), std::string::npos) << e;
  EXPECT_NE(e.find("1.5"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1]"), std::string::npos) << e;
}

TEST(Params, RefusesNaNAndInfinity) {
  EXPECT_NE(error_of("demo: {gain: .nan}").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("demo: {gain: .inf}").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("demo: {gain: nan}").find("demo.gain"), std::string::npos);
}

TEST(Params, RefusesWrongTypes) {
  EXPECT_NE(error_of("demo: {gain: abc}").find("'abc' is not a number"), std::string::npos);
  EXPECT_NE(error_of("demo: {steps: 2.5}").find("not an integer"), std::string::npos);
  EXPECT_NE(error_of("demo: {enabled: maybe}").find("not a boolean"), std::string::npos);
  EXPECT_NE(error_of("demo: {gain: [1, 2]}").find("single value"), std::string::npos);
  EXPECT_NE(error_of("demo: 3").find("must be a map"), std::string::npos);
}

TEST(Params, UnknownKeyIsRefusedWithSuggestion) {
  const std::string e = error_of("demo: {gian: 0.3}");
  EXPECT_NE(e.find("unknown key 'demo.gian'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'demo.gain'"), std::string::npos) << e;
  EXPECT_NE(error_of("demo: {map: {ofset: 0.3}}").find("did you mean 'demo.map.offset'"), std::string::npos);
  EXPECT_EQ(error_of("demo: {zzzzzzzz: 1}").find("did you mean"), std::string::npos);
}

TEST(Params, CrossCheckRuns) {
  EXPECT_NE(error_of("demo: {gain: 0.95, steps: 600}").find("too big together"), std::string::npos);
}

TEST(Params, SetOverridesAndChecks) {
  Demo d = table().defaults();
  table().set(d, "map.offset", "0.3", "--set");
  EXPECT_EQ(d.offset, 0.3);
  EXPECT_THROW(table().set(d, "gain", "2", "--set"), ParamError);
  EXPECT_THROW(table().set(d, "nope", "2", "--set"), ParamError);
}

TEST(Params, ResolvedYamlRoundTrips) {
  Demo d = table().defaults();
  d.gain = 0.125;
  d.offset = 0.75;
  d.steps = 9;
  d.enabled = false;
  const YAML::Node y = table().to_yaml(d);
  EXPECT_EQ(y["map"]["offset"].as<double>(), 0.75);
  const Demo back = table().load(YAML::Load(YAML::Dump(y)), "roundtrip");
  EXPECT_EQ(back.gain, d.gain);
  EXPECT_EQ(back.offset, d.offset);
  EXPECT_EQ(back.steps, d.steps);
  EXPECT_EQ(back.enabled, d.enabled);
}

TEST(Params, DescribeListsEveryKey) {
  const std::string s = table().describe();
  for (const char* k : {"demo.gain", "demo.map.offset", "demo.steps", "demo.enabled", "rad"})
    EXPECT_NE(s.find(k), std::string::npos) << k;
}

TEST(Params, ChoiceAndTextParameters) {
  Demo d = table().defaults();
  EXPECT_EQ(d.mode, "fast");
  EXPECT_EQ(d.path, "a/b.urdf");
  d = table().load(YAML::Load("demo: {mode: slow, path: x.urdf}")["demo"], "test.yaml");
  EXPECT_EQ(d.mode, "slow");
  EXPECT_EQ(d.path, "x.urdf");
  const std::string e = error_of("demo: {mode: medium}");
  EXPECT_NE(e.find("demo.mode = 'medium' is not one of fast, slow"), std::string::npos) << e;
  EXPECT_EQ(YAML::Dump(table().to_yaml(d)).find("mode: slow") != std::string::npos, true);
  EXPECT_NE(table().describe().find("{fast, slow}"), std::string::npos);
}
