#pragma once
// The one strict parser for numbers typed on a command line (tunnelfly-vehicle, -sweep, -worldgen,
// -ground). Stricter than std::stoull/std::stod and CLI11's own conversion, which take "-1" as
// 2^64 - 1, "1e3" as 1, "nan" as a speed, and ignore leading blanks. Errors are
// std::invalid_argument naming the option, the text and the allowed range:
//   --seed '-1': must be a whole number in 0..18446744073709551615
//   --speed 'nan': must be a finite number in [0.05, 3] m/s
#include <cstdint>
#include <optional>
#include <string>

namespace tunnelfly::cli {

// The conversions themselves, for callers with their own messages (parameter values, --speeds):
// the whole text must be a decimal number; nothing else is taken.
std::optional<std::uint64_t> to_whole_number(const std::string& text);  // digits only
std::optional<double> to_finite_number(const std::string& text);        // finite decimal

// Decimal digits only (no sign, blanks, exponent or hex), within [min, max].
std::uint64_t parse_whole_number(const std::string& text, const std::string& option,
                                 std::uint64_t min, std::uint64_t max);

// A finite decimal number ("0.5", "-2", "1e-3"; not "nan", "inf", hex or blanks) in [min, max].
double parse_real_number(const std::string& text, const std::string& option, double min, double max,
                         const std::string& unit);

}  // namespace tunnelfly::cli
