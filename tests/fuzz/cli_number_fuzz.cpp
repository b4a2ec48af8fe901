// libFuzzer target: any bytes as the text of a command-line number option (common/cli). The
// contract: a whole number is accepted only as plain decimal digits whose value prints back as the
// same digits (leading zeros aside) and lies in the range; a real number only when finite and in
// the range; everything else is std::invalid_argument. Never a crash or sanitizer report.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "common/cli/strict_number.h"

namespace {

void check_whole(const std::string& text) {
  try {
    const std::uint64_t v = tunnelfly::cli::parse_whole_number(text, "--seed", 1, 1000000);
    const std::size_t first = text.find_first_not_of('0');
    if (v < 1 || v > 1000000 || first == std::string::npos ||
        text.substr(first) != std::to_string(v)) {
      std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
}

void check_real(const std::string& text) {
  try {
    const double v = tunnelfly::cli::parse_real_number(text, "--speed", 0.05, 3.0, "m/s");
    if (!std::isfinite(v) || v < 0.05 || v > 3.0) std::abort();
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_whole(text);
  check_real(text);
  return 0;
}
