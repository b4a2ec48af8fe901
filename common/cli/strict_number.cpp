#include "common/cli/strict_number.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/text/number_format.h"
#include "common/yaml/yaml_guard.h"

namespace tunnelfly::cli {
namespace {

// The option and what was typed (cut and made printable: it is echoed to a terminal).
std::string quoted(const std::string& option, const std::string& text) {
  return option + " '" + yaml::echo_safe(text) + "'";
}

}  // namespace

std::optional<std::uint64_t> to_whole_number(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  // from_chars would take a leading '-' for a signed type only, but checking digits keeps it plain.
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return {};
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return {};  // out of range
  return value;
}

std::optional<double> to_finite_number(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  // from_chars takes no leading blanks or '+' and no hex in the general format; it does take
  // "nan" and "inf", refused by the finiteness test.
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) return {};
  return value;
}

std::uint64_t parse_whole_number(const std::string& text, const std::string& option,
                                 std::uint64_t min, std::uint64_t max) {
  const std::optional<std::uint64_t> value = to_whole_number(text);
  if (!value || *value < min || *value > max) {
    throw std::invalid_argument(quoted(option, text) + ": must be a whole number in " +
                                std::to_string(min) + ".." + std::to_string(max));
  }
  return *value;
}

double parse_real_number(const std::string& text, const std::string& option, double min, double max,
                         const std::string& unit) {
  const std::optional<double> value = to_finite_number(text);
  if (!value || *value < min || *value > max) {
    throw std::invalid_argument(quoted(option, text) + ": must be a finite number in [" +
                                text::format_number("%g", min) + ", " +
                                text::format_number("%g", max) + "] " + unit);
  }
  return *value;
}

}  // namespace tunnelfly::cli
