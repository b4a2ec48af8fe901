#pragma once
// Shared pieces of the multi-process ground tests: an isolated DDS domain and vehicle id per test
// process, a tunnelfly-ground child, and an "operator" (the WebSocket test client playing the
// browser) that sends commands and waits for their answers.
#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tests/integration/process_harness.h"
#include "tests/integration/ws_test_client.h"

namespace tunnelfly::testing {

extern const std::string kTestToken;

// Wall-clock bounds in these tests are the product's (acks within 1 s, state at 15 Hz or more)
// when this is 1 (ctest, CI). Under a sanitizer everything runs 5-15x slower, so
// deploy/run-sanitizers.sh sets TUNNELFLY_TIMING_SCALE (10 for TSan): the bounds then still catch
// a stall, which is what a sanitizer run can judge. Read from the environment, 1 to 100.
double timing_scale();

// A DDS domain and vehicle id of our own, so parallel tests on this machine never see each other.
struct Isolation {
  Isolation();
  int domain = 0;
  std::string vehicle_id;
};

// The environment of a tunnelfly process in a test: loopback-only DDS (deploy/cyclonedds/
// loopback.xml) with DDS Security (secure.xml, the identities the build made) unless kPlain.
enum class DdsSecurity { kSecure, kPlain };
std::map<std::string, std::string> dds_env(DdsSecurity security = DdsSecurity::kSecure);

bool has_type(const std::vector<nlohmann::json>& ms, const std::string& type);
// The latest message of a type satisfying pred, or null.
nlohmann::json find_last(
    const std::vector<nlohmann::json>& ms, const std::string& type,
    const std::function<bool(const nlohmann::json&)>& pred = [](const nlohmann::json&) {
      return true;
    });

// tunnelfly-ground on a free loopback port, watching iso's vehicle, with kTestToken.
class GroundProcess {
 public:
  explicit GroundProcess(const Isolation& iso);
  bool started() const { return started_; }
  int port() const { return port_; }
  std::string origin() const { return "http://127.0.0.1:" + std::to_string(port_); }
  ChildProcess& process() { return *child_; }

 private:
  int port_ = 0;
  bool started_ = false;
  std::unique_ptr<ChildProcess> child_;
};

// A browser connection with command helpers.
class Operator {
 public:
  explicit Operator(int port);
  WsTestClient& ws() { return *ws_; }
  bool connected() const { return ws_->connected(); }

  // Sends a command and returns the ground's final answer to it: an "error" or the vehicle's
  // "ack" (not "in_progress"); null on timeout.
  nlohmann::json command(const std::string& kind, double value, double timeout_s = 10.0);
  // Sends raw text and returns the first "error" that arrives after it (null on timeout).
  nlohmann::json send_expecting_error(const std::string& text, double timeout_s = 10.0);
  // Waits until the latest state message shows mission_state == state.
  bool wait_state(const std::string& state, double timeout_s);
  std::string last_state() const;
  uint64_t last_command_id() const { return next_id_; }

 private:
  std::unique_ptr<WsTestClient> ws_;
  uint64_t next_id_ = 0;
};

}  // namespace tunnelfly::testing

namespace tunnelfly::testing {

// The real tunnelfly-vehicle on the `straight` world, seed 1, with `speed_mps` as its default
// tunnel speed, waiting for the operator (no --auto-confirm), paced to the wall clock (--realtime:
// link timeouts are wall-clock on the ground side), with the mission time limit raised so a slow
// CI machine never times it out.
std::unique_ptr<ChildProcess> start_real_vehicle(const Isolation& iso, double speed_mps = 1.0,
                                                 const std::vector<std::string>& extra = {});

// The vehicle's one JSON summary line (stdout) within timeout_s, or null.
nlohmann::json wait_vehicle_summary(ChildProcess& vehicle, double timeout_s);

}  // namespace tunnelfly::testing
