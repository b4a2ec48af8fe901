#pragma once
// The one strict parser for numbers typed on a command line (tunnelfly-vehicle, -sweep, -worldgen,
// -ground). Stricter than std::stoull/std::stod and CLI11's own conversion, which take "-1" as
// 2^64 - 1, "1e3" as 1, "nan" as a speed, and ignore leading blanks. Errors are
// std::invalid_argument naming the option, the text and the allowed range:
//   --seed '-1': must be a whole number in 0..18446744073709551615
//   --speed 'nan': must be a finite number in [0.05, 3] m/s
#include <cstdint>
#include <string>

namespace tunnelfly::cli {

// Decimal digits only (no sign, blanks, exponent or hex), within [min, max].
std::uint64_t parse_whole_number(const std::string& text, const std::string& option,
                                 std::uint64_t min, std::uint64_t max);

// A finite decimal number ("0.5", "-2", "1e-3"; not "nan", "inf", hex or blanks) in [min, max].
double parse_real_number(const std::string& text, const std::string& option, double min, double max,
                         const std::string& unit);

}  // namespace tunnelfly::cli
