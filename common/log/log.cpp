#include "common/log/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

namespace tunnelfly::log {
namespace {

const double* g_sim_time_s = nullptr;

// Logs go to stderr so stdout stays free for the machine-readable summary line. The thread-safe
// sink: the ground logs from Civetweb workers, per-client writers and its DDS loop at once.
spdlog::logger& logger() {
  static std::shared_ptr<spdlog::logger> instance = [] {
    auto l = spdlog::stderr_color_mt("tunnelfly");
    l->set_pattern("[%^%l%$] %v");
    return l;
  }();
  return *instance;
}

void emit(spdlog::level::level_enum level, std::string_view msg) {
  if (g_sim_time_s) {
    logger().log(level, "[t={:9.3f}] {}", *g_sim_time_s, msg);
  } else {
    logger().log(level, "{}", msg);
  }
}

}  // namespace

void set_level(Level level) {
  static const spdlog::level::level_enum map[] = {spdlog::level::debug, spdlog::level::info,
                                                  spdlog::level::warn, spdlog::level::err};
  logger().set_level(map[static_cast<int>(level)]);
}

Level parse_level(std::string_view name) {
  if (name == "debug") return Level::kDebug;
  if (name == "info") return Level::kInfo;
  if (name == "warn") return Level::kWarn;
  if (name == "error") return Level::kError;
  throw std::invalid_argument("log level '" + std::string(name) +
                              "' is not one of debug|info|warn|error");
}

void set_time_source(const double* sim_time_s) { g_sim_time_s = sim_time_s; }

void debug(std::string_view msg) { emit(spdlog::level::debug, msg); }
void info(std::string_view msg) { emit(spdlog::level::info, msg); }
void warn(std::string_view msg) { emit(spdlog::level::warn, msg); }
void error(std::string_view msg) { emit(spdlog::level::err, msg); }

}  // namespace tunnelfly::log
