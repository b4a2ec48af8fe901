#pragma once
// The speeds of a sweep from the command line: "first:last:step" (inclusive, the paper's
// 0.1:2.5:0.1) or a comma list ("0.2,0.5,1").
#include <string>
#include <vector>

namespace tunnelfly::app {

constexpr double kMinSweepSpeedMps = 0.05;  // the reference flight's lower speed limit
constexpr double kMaxSweepSpeedMps = 3.0;   // and its upper one (tunnelfly-vehicle --speed)
// 1000 speeds x 10 seeds is already 10^4 flights; "0.05:3:1e-9" would be 3e9 values (24 GB).
constexpr int kMaxSweepSpeeds = 1000;

// Throws std::invalid_argument naming the spec and the limit it breaks.
std::vector<double> parse_speed_list(const std::string& spec);

// The shortest text that reads back as exactly v ("1", "0.35"): folder names and replay commands.
std::string speed_text(double v);

}  // namespace tunnelfly::app
