#include "tests/integration/ground_test_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

namespace tunnelfly::testing {

using nlohmann::json;

const std::string kTestToken = "0123456789abcdef0123456789abcdef";

double timing_scale() {
  const char* text = std::getenv("TUNNELFLY_TIMING_SCALE");
  if (!text || !*text) return 1.0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (*end != '\0' || !(v >= 1.0 && v <= 100.0)) {
    std::fprintf(stderr, "TUNNELFLY_TIMING_SCALE='%s' is not a number in [1, 100]\n", text);
    std::abort();
  }
  return v;
}

Isolation::Isolation() {
  std::mt19937_64 rng(static_cast<uint64_t>(getpid()) * 7919u + std::random_device{}());
  domain = 1 + static_cast<int>(rng() % 200);
  vehicle_id = "test" + std::to_string(getpid()) + "_" + std::to_string(rng() % 100000);
}

std::map<std::string, std::string> dds_env(DdsSecurity security) {
  const char* src_env = std::getenv("TUNNELFLY_SOURCE_DIR");
  const std::string profiles = std::string(src_env ? src_env : ".") + "/deploy/cyclonedds/";
  std::string uri = "file://" + profiles + "loopback.xml";
  if (security == DdsSecurity::kSecure) uri += ",file://" + profiles + "secure.xml";
  return {{"CYCLONEDDS_URI", uri},
          {"TUNNELFLY_DDS_SECURITY_DIR", built_program("dds-security")}};
}

bool has_type(const std::vector<json>& ms, const std::string& type) {
  for (const json& m : ms) {
    if (m.is_object() && m.value("type", "") == type) return true;
  }
  return false;
}

json find_last(const std::vector<json>& ms, const std::string& type,
               const std::function<bool(const json&)>& pred) {
  for (auto it = ms.rbegin(); it != ms.rend(); ++it) {
    if (it->is_object() && it->value("type", "") == type && pred(*it)) return *it;
  }
  return nullptr;
}

GroundProcess::GroundProcess(const Isolation& iso) : port_(free_local_port()) {
  const std::string token_file =
      built_program("tests/integration/test_token_" + std::to_string(getpid()));
  std::ofstream(token_file) << kTestToken << "\n";
  child_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{built_program("ground/tunnelfly-ground"), "--http",
                               "127.0.0.1:" + std::to_string(port_), "--vehicle-id", iso.vehicle_id,
                               "--domain", std::to_string(iso.domain), "--token-file", token_file},
      dds_env());
  started_ = child_->wait_for_line("dashboard http://", 20.0).has_value();
}

Operator::Operator(int port)
    : ws_(std::make_unique<WsTestClient>(port, kTestToken,
                                         "http://127.0.0.1:" + std::to_string(port))) {}

json Operator::command(const std::string& kind, double value, double timeout_s) {
  const uint64_t id = ++next_id_;
  ws_->send_text(
      json{{"token", kTestToken}, {"kind", kind}, {"value", value}, {"command_id", id}}.dump());
  json answer;
  ws_->wait_until(
      [&](const std::vector<json>& ms) {
        answer = find_last(ms, "ack", [&](const json& m) {
          return m.value("client_command_id", uint64_t{0}) == id &&
                 m.value("result", "") != "in_progress";
        });
        if (answer.is_null()) {
          answer = find_last(ms, "error", [&](const json& m) {
            return m.value("client_command_id", uint64_t{0}) == id;
          });
        }
        return !answer.is_null();
      },
      timeout_s);
  return answer;
}

json Operator::send_expecting_error(const std::string& text, double timeout_s) {
  const std::size_t before = ws_->messages().size();
  ws_->send_text(text);
  json e;
  ws_->wait_until(
      [&](const std::vector<json>& ms) {
        for (std::size_t i = before; i < ms.size(); ++i) {
          if (ms[i].is_object() && ms[i].value("type", "") == "error") {
            e = ms[i];
            return true;
          }
        }
        return false;
      },
      timeout_s);
  return e;
}

bool Operator::wait_state(const std::string& state, double timeout_s) {
  return ws_->wait_until(
      [&](const std::vector<json>& ms) {
        const json s = find_last(ms, "state");
        return !s.is_null() && s.value("mission_state", "") == state;
      },
      timeout_s);
}

std::string Operator::last_state() const {
  const json s = find_last(ws_->messages(), "state");
  return s.is_null() ? "(none)" : s.value("mission_state", "?");
}

}  // namespace tunnelfly::testing

namespace tunnelfly::testing {

std::unique_ptr<ChildProcess> start_real_vehicle(const Isolation& iso, double speed_mps,
                                                 const std::vector<std::string>& extra) {
  char speed[32];
  std::snprintf(speed, sizeof(speed), "%.3f", speed_mps);
  std::vector<std::string> argv = {built_program("vehicle/app/tunnelfly-vehicle"),
                                   "--world",
                                   "straight",
                                   "--speed",
                                   speed,
                                   "--seed",
                                   "1",
                                   "--realtime",
                                   "--vehicle-id",
                                   iso.vehicle_id,
                                   "--param",
                                   "transport.link.domain_id=" + std::to_string(iso.domain),
                                   "--param",
                                   "run.mission_time_limit_s=1200"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(argv, dds_env());
}

nlohmann::json wait_vehicle_summary(ChildProcess& vehicle, double timeout_s) {
  const auto line = vehicle.wait_for_line("\"outcome\"", timeout_s);
  if (!line) return nullptr;
  return nlohmann::json::parse(*line, nullptr, false);
}

}  // namespace tunnelfly::testing
