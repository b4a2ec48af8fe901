// Reading a sweep's CSV back (what merges of shards and every report rely on), the shard manifest
// and the merge's refusals, and the speed-selection rule.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vehicle/app/sweep/csv_rows.h"
#include "vehicle/app/sweep/speed_range.h"
#include "vehicle/app/sweep/sweep_records.h"
#include "vehicle/app/sweep/sweep_report.h"
#include "vehicle/app/sweep/sweep_shards.h"

namespace tunnelfly::app {
namespace {

namespace fs = std::filesystem;

void expect_refused(const std::function<void()>& f, const std::string& expected) {
  try {
    f();
    ADD_FAILURE() << "no error, expected one with: " << expected;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

SweepFlight mission_flight(uint64_t seed, const std::string& outcome) {
  SweepFlight f;
  f.world = "straight";
  f.section = "square";
  f.size_m = 0.6;
  f.speed_mps = 1.5;
  f.seed = seed;
  f.result.outcome = outcome;
  f.result.wall_contacts = outcome == "contact" ? 2 : 0;
  f.result.rmse = {0.012345, 0.023456, 0.034567, 1200};
  f.result.max_lateral_error_m = 0.05;
  f.result.min_clearance_m = outcome == "contact" ? -0.003 : 0.081;
  f.result.duration_s = 14.5;
  f.mission.state_reached = "HOVER";
  f.mission.replans = 40;
  f.mission.min_tracked_features = seed == 1 ? -1 : 37;
  f.mission.entrance_error_m = -1.0;
  f.mission.estimate_rmse_m = 0.021;
  f.mission.failure_reason = outcome == "success" ? "" : "touched, the wall, at \"s = 5 m\"\nx";
  return f;
}

TEST(CsvRows, ReadsQuotedFieldsAndKeepsTheRecordText) {
  const auto rows = read_csv("a,b\n\"x,1\",\"say \"\"hi\"\"\nthere\"\n2,\n", "t.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].fields[0], "x,1");
  EXPECT_EQ(rows[1].fields[1], "say \"hi\"\nthere");
  EXPECT_EQ(rows[1].text, "\"x,1\",\"say \"\"hi\"\"\nthere\"");
  EXPECT_EQ(rows[2].line, 4);  // the quoted line break counts
  EXPECT_EQ(rows[2].fields[1], "");
}

TEST(CsvRows, RefusesMalformedRecordsNamingTheLine) {
  expect_refused([] { read_csv("a,b\n1,\"open\n", "t.csv"); }, "t.csv line 2: unterminated");
  expect_refused([] { read_csv("a,b\n1,2,3\n", "t.csv"); },
                 "t.csv line 2: 3 fields, the header has 2");
  expect_refused([] { read_csv("a,b\n1,x\"y\n", "t.csv"); }, "quote inside an unquoted field");
  expect_refused([] { read_csv("", "t.csv"); }, "empty");
  expect_refused(
      [] {
        read_csv("a,b\n123456789,1\n", "t.csv", CsvLimits{10, 8, 4});
      },
      "longer than 8 bytes");
}

TEST(SweepRecords, MissionFlightsSurviveTheRoundTrip) {
  SweepFlight failed = mission_flight(2, "contact");
  SweepFlight crashed = mission_flight(3, "error");
  crashed.error = "World: bad mesh, 0 triangles";
  const std::vector<SweepFlight> flights = {mission_flight(1, "success"), failed, crashed};
  const SweepCsv csv = to_csv(flights, true);
  const std::vector<SweepFlight> back = from_csv(csv, "dir");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].result.outcome, "contact");
  EXPECT_EQ(back[1].result.wall_contacts, 2);
  EXPECT_NEAR(back[1].result.rmse.vertical, 0.034567, 1e-9);
  EXPECT_EQ(back[1].mission.failure_reason, failed.mission.failure_reason);
  EXPECT_EQ(back[0].mission.min_tracked_features, -1);
  EXPECT_EQ(back[1].mission.min_tracked_features, 37);
  EXPECT_EQ(back[0].mission.entrance_error_m, -1.0);
  EXPECT_EQ(back[2].error, "World: bad mesh, 0 triangles");
  // Written again from what was read, the text is the same.
  EXPECT_EQ(to_csv(back, true).flights, csv.flights);
}

TEST(SweepRecords, LabelsWithCommasAndErrorRowsSurviveTheRoundTrip) {
  SweepFlight odd = mission_flight(1, "success");
  odd.world = "tunnel, \"the long one\"";
  SweepFlight crashed = mission_flight(2, "error");
  crashed.world = odd.world;
  crashed.error = "boom";
  crashed.result.rmse = {NAN, NAN, NAN, 0};
  crashed.result.min_clearance_m = crashed.result.max_lateral_error_m = NAN;
  const SweepCsv csv = to_csv({odd, crashed}, true);
  const std::vector<SweepFlight> back = from_csv(csv, "dir");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].world, odd.world);
  EXPECT_TRUE(std::isnan(back[1].result.rmse.lateral));  // written empty, read back as none
  EXPECT_EQ(to_csv(back, true).robustness, csv.robustness);
  // The error counts as a failure of its speed; its missing figures do not enter the medians.
  const std::vector<SpeedSummary> rows = summarise_all(back);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].failures, 1);
  EXPECT_NEAR(rows[0].tunnel_median_rmse.lateral, 0.023456, 1e-9);
  EXPECT_NEAR(rows[0].tunnel_min_clearance_m, 0.081, 1e-9);
  // A speed whose every flight errored shows no figures rather than "nan".
  std::ostringstream table;
  write_summary_table(table, summarise_all({back[1]}));
  EXPECT_EQ(table.str().find("nan"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("| 1.5 | 1 | 100 |"), std::string::npos) << table.str();
}

TEST(SweepRecords, RefusesForeignOrTamperedFiles) {
  SweepCsv csv = to_csv({mission_flight(1, "success")}, true);
  SweepCsv foreign = csv;
  foreign.flights = "world,speed\nstraight,1\n";
  expect_refused([&] { from_csv(foreign, "d"); }, "d/flights.csv line 1: not the header");
  SweepCsv tampered = csv;
  tampered.flights.replace(tampered.flights.find("1.500"), 5, "1.5e9x");
  expect_refused([&] { from_csv(tampered, "d"); }, "d/flights.csv line 2: speed_mps '1.5e9x'");
  SweepCsv mismatched = csv;
  mismatched.robustness = to_csv({mission_flight(9, "success")}, true).robustness;
  expect_refused([&] { from_csv(mismatched, "d"); }, "describe different flights");
}

TEST(SweepShards, ParsesKOfN) {
  const ShardSpec s = parse_shard("3/8");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 8);
  expect_refused([] { parse_shard("0/8"); }, "must be a whole number in 1..8");
  expect_refused([] { parse_shard("9/8"); }, "must be a whole number in 1..8");
  expect_refused([] { parse_shard("1/0"); }, "in 1..100000");
  expect_refused([] { parse_shard("2"); }, "must be k/N");
  expect_refused([] { parse_shard("1/2x"); }, "must be a whole number");
}

class MergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("tunnelfly_merge_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Shard k of 2 of a 3-flight plan: shard 1 has plan flights 0 and 2, shard 2 flight 1.
  std::string write_shard(int k, const std::string& plan = "p") {
    const fs::path dir = root_ / ("shard-" + std::to_string(k));
    fs::create_directories(dir);
    std::vector<SweepFlight> flights;
    ShardManifest m;
    m.shard = {k, 2};
    m.plan_flights = 3;
    m.plan = plan;
    m.mission = true;
    for (std::size_t i = static_cast<std::size_t>(k - 1); i < 3; i += 2) {
      flights.push_back(mission_flight(i + 1, "success"));
      m.indices.push_back(i);
    }
    const SweepCsv csv = to_csv(flights, true);
    std::ofstream(dir / "flights.csv") << csv.flights;
    std::ofstream(dir / "robustness.csv") << csv.robustness;
    std::ofstream(dir / "shard.json") << manifest_json(m);
    return dir.string();
  }
  fs::path root_;
};

TEST_F(MergeTest, PutsTheRowsBackInPlanOrder) {
  const MergedSweep merged = merge_shards({write_shard(2), write_shard(1)});
  const auto flights = from_csv(merged.csv, "merged");
  ASSERT_EQ(flights.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(flights[i].seed, i + 1);
  EXPECT_EQ(merged.csv.flights, to_csv({mission_flight(1, "success"), mission_flight(2, "success"),
                                        mission_flight(3, "success")},
                                       true)
                                    .flights);
}

TEST_F(MergeTest, RefusesMissingDuplicateOrForeignShards) {
  const std::string one = write_shard(1), two = write_shard(2);
  expect_refused([&] { merge_shards({one}); }, "shard 2 of 2 is missing");
  expect_refused([&] { merge_shards({one, one, two}); }, "shard 1 is given twice");
  const std::string other = write_shard(2, "another plan");
  expect_refused([&] { merge_shards({one, other}); }, "is a shard of another sweep");
  std::ofstream(fs::path(one) / "shard.json") << "{\"format\": \"something else\"}";
  expect_refused([&] { merge_shards({one, other}); }, "not a tunnelfly-sweep shard manifest");
  std::ofstream(fs::path(one) / "shard.json")
      << "{\"format\": \"tunnelfly-sweep shard 1\", \"shard\": 1, \"shards\": 2, "
         "\"plan_flights\": -3, \"plan\": \"p\", \"mission\": true, \"tunnel_world\": \"\", "
         "\"open_world\": \"\", \"command\": \"\", \"indices\": []}";
  expect_refused([&] { merge_shards({one, two}); }, "plan_flights = -3 is not a whole number in");
  std::ofstream(fs::path(one) / "shard.json") << "{\"format\": 7}";
  expect_refused([&] { merge_shards({one, two}); }, "not a tunnelfly-sweep shard manifest");
  fs::remove(fs::path(two) / "flights.csv");
  expect_refused([&] { merge_shards({two}); }, "flights.csv: cannot read");
}

SpeedSummary row(double v, int failures, double lat, double ver) {
  SpeedSummary r;
  r.speed_mps = v;
  r.flights = 10;
  r.failures = failures;
  r.tunnel_median_rmse = {0.02, lat, ver};
  r.open_median_rmse = AxisFigures{0.01, 0.002, 0.002};
  return r;
}

TEST(SpeedRange, LongestRunOfPracticalSpeeds) {
  // 0.5: too much vertical error; 1.0-1.5 practical; 2.0 lateral error; 2.5 failures.
  const std::vector<SpeedSummary> rows = {row(0.5, 0, 0.010, 0.030), row(1.0, 0, 0.010, 0.006),
                                          row(1.5, 0, 0.012, 0.005), row(2.0, 0, 0.030, 0.005),
                                          row(2.5, 2, 0.010, 0.005)};
  const SpeedRange r = select_speed_range(rows, {});
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.low_mps, 1.0);
  EXPECT_DOUBLE_EQ(r.high_mps, 1.5);
  // Too few features at 1.5 m/s cut the range to 1.0 alone.
  const SpeedRange f = select_speed_range(rows, {NAN, 30, 12, 40, 40});
  ASSERT_TRUE(f.found);
  EXPECT_DOUBLE_EQ(f.low_mps, 1.0);
  EXPECT_DOUBLE_EQ(f.high_mps, 1.0);
  EXPECT_FALSE(select_speed_range({row(1.0, 1, 0.01, 0.01)}, {}).found);
}

}  // namespace
}  // namespace tunnelfly::app
