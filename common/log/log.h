#pragma once
// The one logging front end (spdlog behind it, kept out of this header). Messages carry simulated
// time when a clock is attached, so logs of a seeded flight are identical run to run.
#include <string>
#include <string_view>

namespace tunnelfly::log {

enum class Level { kDebug, kInfo, kWarn, kError };

void set_level(Level level);
// Parses "debug|info|warn|error"; throws std::invalid_argument naming the input otherwise.
Level parse_level(std::string_view name);
// Attaches a source of simulated time [s] printed in each line; nullptr detaches.
void set_time_source(const double* sim_time_s);

void debug(std::string_view msg);
void info(std::string_view msg);
void warn(std::string_view msg);
void error(std::string_view msg);

}  // namespace tunnelfly::log
