// The vehicle executable's contract as a separate process: the JSON summary line, the log files and
// the exit status (0 success, 1 failed flight, 2 bad input).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct ProcessResult {
  int status = -1;
  std::string out;  // stdout + stderr
};

ProcessResult run(const std::string& args) {
  const char* bin = std::getenv("TUNNELFLY_VEHICLE_BIN");
  EXPECT_NE(bin, nullptr) << "TUNNELFLY_VEHICLE_BIN is set by ctest";
  const std::string cmd = std::string(bin) + " " + args + " 2>&1";
  ProcessResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("tunnelfly_cli_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(VehicleCli, ReferenceFlightPrintsSummaryAndWritesLogs) {
  const auto dir = scratch("ok");
  const ProcessResult r =
      run("--world straight --reference --speed 1.0 --seed 1 --log-level warn --log-dir " +
          dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key :
       {"\"world\":\"straight\"", "\"seed\":1", "\"speed_mps\":1.0", "\"outcome\":\"success\"",
        "\"wall_contacts\":0", "\"min_clearance_m\"", "\"duration_s\"", "\"longitudinal\"",
        "\"lateral\"", "\"vertical\"", "\"realtime_factor\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing in: " << r.out;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  std::ifstream csv(dir / "flight.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,p_x,p_y,p_z", 0), 0u);
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_GT(rows, 200);
}

TEST(VehicleCli, MissionWithLogDirWritesTheOnboardMapAndTheFlightCsv) {
  const auto dir = scratch("mission");
  const ProcessResult r =
      run("--world straight --speed 1.0 --seed 1 --auto-confirm --no-dds "
          "--log-level warn --log-dir " +
          dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"state\":\"HOVER\""), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  std::ifstream bt(dir / "map.bt", std::ios::binary);
  std::string first_line;
  std::getline(bt, first_line);
  EXPECT_EQ(first_line.rfind("# Octomap OcTree binary file", 0), 0u) << first_line;
  EXPECT_GT(std::filesystem::file_size(dir / "map.bt"), 10000u);  // the whole tube, not a header
  std::ifstream csv(dir / "flight.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,p_x,p_y,p_z", 0), 0u) << header;
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_GT(rows, 500) << "50 rows a second over a ~15 s mission";
}

TEST(VehicleCli, UnknownWorldIsBadInput) {
  const ProcessResult r = run("--world no_such_world --reference");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no_such_world"), std::string::npos) << r.out;
}

TEST(VehicleCli, MalformedWorldFileIsRefusedWithReason) {
  const auto dir = scratch("badworld");
  std::ofstream(dir / "bad.yaml") << "name: bad\ncross_section: square\nsize: -0.6\n"
                                     "centerline:\n  - [0, 0, 1]\n  - [3, 0, 1]\n"
                                     "start:\n  position: [-2, 0, 1]\n  yaw_deg: 0\n";
  const ProcessResult r = run("--world " + (dir / "bad.yaml").string() + " --reference");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("size"), std::string::npos) << r.out;
}

TEST(VehicleCli, OutOfRangeParameterNamesKeyAndLimit) {
  const ProcessResult r = run("--reference --param run.physics_rate_hz=100");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("run.physics_rate_hz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("500"), std::string::npos) << r.out;
}

TEST(VehicleCli, HelpParamsListsEveryModule) {
  const ProcessResult r = run("--help-params");
  EXPECT_EQ(r.status, 0);
  for (const char* prefix : {"physics.", "aero.", "imu.", "control.se3.", "sim.flight_controller.",
                             "run.", "reference."}) {
    EXPECT_NE(r.out.find(prefix), std::string::npos) << prefix;
  }
}

}  // namespace
