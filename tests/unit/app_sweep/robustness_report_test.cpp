#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "vehicle/app/sweep/estimation_report.h"
#include "vehicle/app/sweep/flight_artefacts.h"
#include "vehicle/app/sweep/robustness_report.h"

namespace tunnelfly::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SweepFlight flight(const std::string& outcome, double clearance, const std::string& reason = "") {
  SweepFlight f;
  f.world = "gen_1_0";
  f.section = "square";
  f.size_m = 0.6;
  f.speed_mps = 1.0;
  f.seed = 3;
  f.result.outcome = outcome;
  f.result.min_clearance_m = clearance;
  f.mission.flight = f.result;
  f.mission.failure_reason = reason;
  return f;
}

TEST(RobustnessReport, CsvQuoting) {
  EXPECT_EQ(csv_quote("plain"), "plain");
  EXPECT_EQ(csv_quote("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_quote("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_quote("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_quote(""), "");
}

TEST(RobustnessReport, PercentileInterpolatesAndSkipsNaN) {
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0}, 50.0), 2.0);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(percentile({0.0, 10.0}, 5.0), 0.5);
  EXPECT_DOUBLE_EQ(percentile({5.0, kNaN}, 0.0), 5.0);
  EXPECT_TRUE(std::isnan(percentile({}, 50.0)));
  EXPECT_TRUE(std::isnan(percentile({kNaN}, 50.0)));
}

TEST(RobustnessReport, HistogramHasContiguousTwoCentimetreBins) {
  const auto bins = histogram({0.061, 0.06, 0.119, 0.10, kNaN}, 0.02);
  ASSERT_EQ(bins.size(), 3u);  // 0.06, 0.08 (empty), 0.10
  EXPECT_NEAR(bins[0].lower, 0.06, 1e-12);
  EXPECT_EQ(bins[0].count, 2);
  EXPECT_EQ(bins[1].count, 0);
  EXPECT_NEAR(bins[2].lower, 0.10, 1e-12);
  EXPECT_EQ(bins[2].count, 2);
  EXPECT_TRUE(histogram({}, 0.02).empty());
  EXPECT_EQ(histogram({-0.01}, 0.02).at(0).lower, -0.02);  // a penetration sits below zero
}

TEST(RobustnessReport, CsvRowPrintsMissingFiguresEmpty) {
  SweepFlight f = flight("aborted", 0.1, "horizon 0.2 m, below 0.5 m");
  f.mission.min_tunnel_speed_mps = kNaN;
  f.mission.entrance_error_m = -1.0;
  std::ostringstream out;
  write_robustness_csv(out, {f});
  const std::string text = out.str();
  const std::string row = text.substr(text.find('\n') + 1);
  EXPECT_EQ(row.rfind("gen_1_0,square,0.60,1.000,3,aborted,", 0), 0u) << row;
  EXPECT_NE(row.find(",\"horizon 0.2 m, below 0.5 m\"\n"), std::string::npos) << row;
  EXPECT_EQ(row.find("nan"), std::string::npos) << row;
  EXPECT_EQ(row.find("-1"), std::string::npos) << row;
}

TEST(RobustnessReport, MarkdownCountsOutcomesAndGroupsReasons) {
  const std::vector<SweepFlight> flights = {
      flight("success", 0.12), flight("aborted", 0.08, "horizon 0.21 m below 0.50 m"),
      flight("aborted", 0.09, "horizon 0.33 m below 0.50 m"), flight("stuck", 0.05)};
  std::ostringstream out;
  write_robustness_md(out, flights, "tunnelfly-sweep --mode mission", true);
  const std::string md = out.str();
  EXPECT_NE(md.find("`tunnelfly-sweep --mode mission`"), std::string::npos);
  EXPECT_NE(md.find("success (reached HOVER after the exit, no wall contact): 1 (25.0 %)"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| 2 | aborted: horizon # m below # m | aborted: horizon 0.21 m below 0.50 m |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("stuck: (no reason given)"), std::string::npos) << md;
  EXPECT_NE(md.find("failures/gen_1_0_v1_s3"), std::string::npos) << md;
  EXPECT_NE(md.find("| aborted | 2 |"), std::string::npos) << md;
}

// One row per desired speed, the minimum tracked features' spread and the estimate's RMSE and
// drift (end error / path); flights without a figure are left out of its column, not counted as 0.
TEST(EstimationReport, OneRowPerSpeedWithFeatureSpreadRmseAndDrift) {
  auto at = [](double speed, int features, double rmse_m, double end_m) {
    SweepFlight f = flight("success", 0.1);
    f.speed_mps = speed;
    f.mission.min_tracked_features = features;
    f.mission.estimate_rmse_m = rmse_m;
    f.mission.estimate_end_error_m = end_m;
    f.mission.estimate_path_m = 10.0;
    return f;
  };
  std::vector<SweepFlight> flights = {at(0.5, 40, 0.05, 0.10), at(0.5, 20, 0.03, 0.05),
                                      at(0.5, 30, 0.04, 0.20), at(1.5, 7, 0.06, 0.08),
                                      at(1.5, 9, kNaN, kNaN)};
  flights.back().result.outcome = "aborted";
  flights.back().result.wall_contacts = 1;
  std::ostringstream md;
  write_estimation_by_speed(md, flights);
  const std::string s = md.str();
  EXPECT_NE(s.find("| 0.50 | 3 | 3 | 0 | 20 / 30 / 40 | 3.0 / 4.0 / 5.0 | 0.50 / 1.00 / 2.00 |"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("| 1.50 | 2 | 1 | 1 | 7 / 8 / 9 | 6.0 / 6.0 / 6.0 | 0.80 / 0.80 / 0.80 |"),
            std::string::npos)
      << s;
  std::ostringstream none;
  flights = {flight("success", 0.1)};  // no feature tracking: no section
  write_estimation_by_speed(none, flights);
  EXPECT_EQ(none.str(), "");
}

TEST(RobustnessReport, ReplayScriptReFliesTheFlight) {
  SweepFlight f = flight("contact", -0.01);
  f.speed_mps = 0.35;
  const std::string script =
      replay_script(f, {"/b/tunnelfly-vehicle", {"--param", "mission.x=it's"}});
  EXPECT_NE(script.find("'/b/tunnelfly-vehicle' --world world.yaml --speed 0.35 --seed 3 "
                        "--auto-confirm --no-dds --log-dir . '--param' 'mission.x=it'\\''s'"),
            std::string::npos)
      << script;
  EXPECT_EQ(failure_folder(f), "failures/gen_1_0_v0.35_s3");
}

}  // namespace
}  // namespace tunnelfly::app
