#pragma once
// The one formatter of numbers in messages, reports and written files: one value through one printf
// conversion ("%.3g", "%.2f", "%016llx" is not for this: doubles only). Locale-independent output
// needs the "C" numeric locale, which the executables never change.
#include <string>

namespace tunnelfly::text {

std::string format_number(const char* printf_format, double v);

// Three significant digits, the form of numbers in status, rejection and failure texts ("0.001",
// "0.05", "5.05e-05").
inline std::string significant3(double v) { return format_number("%.3g", v); }

}  // namespace tunnelfly::text
