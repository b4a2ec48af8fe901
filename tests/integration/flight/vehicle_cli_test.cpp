// The vehicle executable's contract as a separate process: the JSON summary line, the log files and
// the exit status (0 success, 1 failed flight, 2 bad input, 3 internal error); and the bad-input contract of every
// tool's number options and input files (docs/security.md): exit status 2, a message naming the option and
// the range, nothing crashes.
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

// `tool_env` names the environment variable ctest sets to the tool's path.
ProcessResult run_tool(const char* tool_env, const std::string& args) {
  const char* bin = std::getenv(tool_env);
  EXPECT_NE(bin, nullptr) << tool_env << " is set by ctest";
  const std::string cmd = std::string(bin) + " " + args + " 2>&1";
  ProcessResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

ProcessResult run(const std::string& args) { return run_tool("TUNNELFLY_VEHICLE_BIN", args); }

std::string source_file(const std::string& relative) {
  const char* root = std::getenv("TUNNELFLY_SOURCE_DIR");
  EXPECT_NE(root, nullptr) << "TUNNELFLY_SOURCE_DIR is set by ctest";
  return std::string(root) + "/" + relative;
}

// Exit status 2 and `expected` in the output.
void expect_bad_input(const char* tool_env, const std::string& args, const std::string& expected) {
  const ProcessResult r = run_tool(tool_env, args);
  EXPECT_EQ(r.status, 2) << tool_env << " " << args << ":\n" << r.out;
  EXPECT_NE(r.out.find(expected), std::string::npos)
      << args << ": '" << expected << "' missing in\n"
      << r.out;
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

// In simulation the world's markers are the installed ones: a marker parameter that contradicts
// them is refused naming both, not silently overwritten (it used to be).
TEST(VehicleCli, MarkerParameterContradictingTheWorldIsBadInput) {
  const ProcessResult r =
      run("--world curved_2 --no-dds --auto-confirm --param estimation.entrance.expected_id_0=7");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("estimation.entrance.expected_id_0 = 7 but world 'curved_2' has 0"),
            std::string::npos)
      << r.out;
  // Set to what the world has: agreed, flies (the check compares, it does not forbid the key).
  const ProcessResult same = run("--world curved_2 --no-dds --auto-confirm --seed 2 "
                                 "--param estimation.entrance.expected_id_0=0");
  EXPECT_EQ(same.status, 0) << same.out;
}

// A log directory that cannot be made is the user's input (2), named, before any flight; not an
// internal error (3).
TEST(VehicleCli, UnwritableLogDirIsBadInput) {
  const ProcessResult r = run("--reference --log-dir /proc/tunnelfly-no-such-place");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--log-dir"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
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

constexpr const char* kVehicle = "TUNNELFLY_VEHICLE_BIN";
const std::string kSeedRange = "': must be a whole number in 0..18446744073709551615";

TEST(VehicleCli, NumberOptionsAreStrict) {
  // --seed -1 used to fly with seed 18446744073709551615, --speed nan to reach the flight.
  for (const char* seed : {"-1", "1e3", "abc", "18446744073709551616"}) {
    expect_bad_input(kVehicle, std::string("--reference --seed ") + seed,
                     std::string("--seed '") + seed + kSeedRange);
  }
  for (const char* speed : {"nan", "inf", "-1", "0x1", "3.5"}) {
    expect_bad_input(
        kVehicle, std::string("--reference --speed ") + speed,
        std::string("--speed '") + speed + "': must be a finite number in [0.05, 3] m/s");
  }
}

TEST(VehicleCli, AttackWorldFilesAreBadInputNotCrashes) {
  const std::string dir = source_file("tests/unit/sim_world/worlds/attacks/");
  // size 5e7 and wall_thickness 1e8 used to end in SIGSEGV (exit status 139).
  expect_bad_input(kVehicle, "--reference --world " + dir + "size_5e7.yaml",
                   "key 'size': 5e+07 m is outside [0.3, 5] m");
  expect_bad_input(kVehicle, "--reference --world " + dir + "wall_thickness_1e8.yaml",
                   "key 'wall_thickness': 1e+08 m is outside [0.001, 1] m");
  expect_bad_input(kVehicle, "--reference --world " + dir + "duplicate_key.yaml",
                   "key 'size': duplicate key");
  expect_bad_input(kVehicle, "--reference --world " + dir + "marker_id_4294967299.yaml",
                   "id 4294967299 is outside DICT_4X4_50 (0..49)");
  const ProcessResult shadow = run("--reference --world " + dir + "shadow_like.txt");
  EXPECT_EQ(shadow.status, 2) << shadow.out;
  EXPECT_NE(shadow.out.find("not a YAML world file"), std::string::npos) << shadow.out;
  EXPECT_EQ(shadow.out.find("root"), std::string::npos) << shadow.out;
}

TEST(VehicleCli, ParamsAliasBombIsRefusedBeforeExpansion) {
  // It used to take ~2 GB and end in std::bad_alloc.
  expect_bad_input(
      kVehicle, "--reference --params " + source_file("tests/unit/common/attacks/alias_bomb.yaml"),
      "anchors (&name) are not allowed");
}

TEST(ToolsCli, SweepNumberOptionsAreStrict) {
  constexpr const char* kSweep = "TUNNELFLY_SWEEP_BIN";
  expect_bad_input(kSweep, "--seeds 0", "--seeds '0': must be a whole number in 1..1000000");
  expect_bad_input(kSweep, "--seeds 1e3", "--seeds '1e3': must be a whole number in 1..1000000");
  expect_bad_input(kSweep, "--jobs -1", "--jobs '-1': must be a whole number in 1..256");
  expect_bad_input(kSweep, "--seed-offset 4294967296",
                   "--seed-offset '4294967296': must be a whole number in 0..1000000000");
  expect_bad_input(kSweep, "--open-seeds x", "--open-seeds 'x': must be a whole number");
  expect_bad_input(kSweep, "--mode mission --open-world none --generate 0",
                   "--generate '0': must be a whole number in 1..10000");
  expect_bad_input(kSweep, "--mode mission --open-world none --generate 1 --gen-seed -1",
                   "--gen-seed '-1" + kSeedRange);
  expect_bad_input(kSweep, "--speeds nan", "--speeds 'nan'");
  // It used to build 3e9 speeds (24 GB) before any check.
  expect_bad_input(kSweep, "--speeds 0.05:3:1e-9", "speeds, over the limit of 1000");
}

TEST(ToolsCli, WorldgenNumberOptionsAreStrict) {
  constexpr const char* kWorldgen = "TUNNELFLY_WORLDGEN_BIN";
  const auto out = scratch("worldgen_bad");
  expect_bad_input(kWorldgen, "--seed -1 --out " + out.string(), "--seed '-1" + kSeedRange);
  expect_bad_input(kWorldgen, "--seed 1.5 --out " + out.string(), "--seed '1.5" + kSeedRange);
  expect_bad_input(kWorldgen, "--count 0 --out " + out.string(),
                   "--count '0': must be a whole number in 1..10000");
  EXPECT_TRUE(std::filesystem::is_empty(out)) << "nothing is written on bad input";
}

TEST(ToolsCli, GroundNumberOptionsAreStrict) {
  constexpr const char* kGround = "TUNNELFLY_GROUND_BIN";
  expect_bad_input(kGround, "--domain -1", "--domain '-1': must be a whole number in 0..230");
  expect_bad_input(kGround, "--domain 231", "--domain '231': must be a whole number in 0..230");
  expect_bad_input(kGround, "--http 127.0.0.1:99999",
                   "--http port '99999': must be a whole number in 1..65535");
  expect_bad_input(kGround, "--http 127.0.0.1:-80",
                   "--http port '-80': must be a whole number in 1..65535");
  expect_bad_input(kGround, "--params " + source_file("tests/unit/common/attacks/alias_bomb.yaml"),
                   "anchors (&name) are not allowed");
}

}  // namespace
