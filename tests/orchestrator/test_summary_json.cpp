// summary.json: the layout other tools read, nulls for unknown figures, and a merge that keeps other owners' keys.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "analysis/summary_json.hpp"
#include "synthetic_telemetry.hpp"

namespace neuroloco::analysis {
namespace {

using namespace testing;

GaitSummary trot_summary() {
  SyntheticRun r;
  return analyze(make_telemetry(r), default_analysis_options());
}

TEST(Json, ParsesAndPrintsRoundTrip) {
  const std::string text = R"({"a": 1.5, "b": [1, 2, {"c": null}], "s": "x\"y\n\u00e9", "t": true, "e": {}})";
  const Json j = Json::parse(text);
  EXPECT_DOUBLE_EQ(j.at("a").as_number(), 1.5);
  EXPECT_TRUE(j.at("b").at(2).at("c").is_null());
  EXPECT_EQ(j.at("s").as_string(), "x\"y\n\xc3\xa9");
  EXPECT_TRUE(j.at("t").as_bool());
  const Json k = Json::parse(j.dump(2));
  EXPECT_EQ(k.dump(0), j.dump(0));
  EXPECT_EQ(j.members().front().first, "a");  // key order kept
  EXPECT_THROW(Json::parse("{\"a\": }"), JsonError);
  EXPECT_THROW(Json::parse("[1, 2"), JsonError);
  EXPECT_THROW(Json::parse("{} x"), JsonError);
}

TEST(Json, NonFiniteNumbersPrintAsNull) {
  Json o = Json::object();
  o.set("nan", std::nan(""));
  o.set("inf", HUGE_VAL);
  o.set("n", 3);
  EXPECT_EQ(o.dump(0), R"({"nan":null,"inf":null,"n":3})");
}

TEST(SummaryJson, HasTheDocumentedLayout) {
  const Json j = Json::parse(summary_json_text(trot_summary()));
  const Json& gait = j.at("gait");
  for (const char* leg : {"RH", "LF", "LH"}) {
    EXPECT_EQ(gait.at("relative_phase").at(leg).at("mean").type(), Json::Type::Number);
    EXPECT_EQ(gait.at("relative_phase").at(leg).at("std").type(), Json::Type::Number);
  }
  EXPECT_TRUE(gait.at("converged").as_bool());
  EXPECT_NEAR(gait.at("convergence_time_s").as_number(), 5.0, 0.02);
  EXPECT_EQ(gait.at("name").as_string(), "trot");
  for (const char* key : {"stride_s", "duty_factor", "swing_clearance_m", "stance_pieces_per_stride",
                          "contact_flickers_ignored"})
    for (const char* leg : {"RF", "RH", "LF", "LH"})
      EXPECT_EQ(gait.at(key).at(leg).type(), Json::Type::Number) << key << " " << leg;
  for (const char* check : {"lf_rf_alternate", "lh_rh_alternate", "rh_follows_rf", "lh_follows_lf",
                            "duty_factor_ok", "swing_clearance_ok", "speed_ok", "no_fall", "all"})
    EXPECT_EQ(gait.at("checks").at(check).type(), Json::Type::Bool) << check;
  EXPECT_NEAR(j.at("motion").at("distance_m").as_number(), 0.12 * 16, 1e-6);
  EXPECT_NEAR(j.at("motion").at("speed_last5_mps").as_number(), 0.12, 1e-6);
  EXPECT_FALSE(j.at("stability").at("fell").as_bool());
  EXPECT_TRUE(j.at("stability").at("fall_time_s").is_null());
  EXPECT_EQ(j.at("stability").at("max_abs_roll").type(), Json::Type::Number);
  EXPECT_EQ(j.at("stability").at("max_abs_pitch").type(), Json::Type::Number);
  for (const char* key : {"gamma_mean", "gamma_min", "gamma_max"})
    EXPECT_NEAR(j.at("learning").at(key).at("RF").as_number(), 0.15, 1e-9);
  EXPECT_DOUBLE_EQ(j.at("analysis").at("options").at("debounce_s").as_number(), 0.05);
}

TEST(SummaryJson, MergeKeepsOtherTopLevelKeysAndReplacesItsOwn) {
  const std::string existing =
      R"({"run_id": "r1", "timing": {"wall_s": 3.2, "rtf": 12.5}, "gait": {"stale": true}, "extra": [1]})";
  const Json j = Json::parse(merge_summary_json(existing, trot_summary()));
  EXPECT_EQ(j.members()[0].first, "run_id");
  EXPECT_DOUBLE_EQ(j.at("timing").at("rtf").as_number(), 12.5);
  EXPECT_EQ(j.at("extra").size(), 1u);
  EXPECT_EQ(j.at("gait").find("stale"), nullptr);
  EXPECT_EQ(j.at("gait").at("name").as_string(), "trot");
  // From nothing, and refusing what is not an object.
  EXPECT_EQ(Json::parse(merge_summary_json("", trot_summary())).at("gait").at("name").as_string(), "trot");
  EXPECT_THROW(merge_summary_json("[1]", trot_summary()), JsonError);
}

TEST(SummaryJson, TablesForTheFigures) {
  const GaitSummary s = trot_summary();
  std::ostringstream phases, stance;
  write_phase_series_csv(phases, s);
  write_stance_csv(stance, s);
  std::istringstream p(phases.str());
  std::string line;
  std::getline(p, line);
  EXPECT_EQ(line, "t_rf_onset,rf_stride_s,RH,LF,LH,RH_onsets,LF_onsets,LH_onsets");
  int rows = 0;
  while (std::getline(p, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(s.phase_series.size()));
  EXPECT_EQ(stance.str().rfind("leg,start_s,end_s,step_onset\n", 0), 0u);
  EXPECT_NE(human_summary(s).find("trot"), std::string::npos);
}

}  // namespace
}  // namespace neuroloco::analysis
