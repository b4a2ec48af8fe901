#pragma once
// The one formatter of numbers in messages, reports and written files: one value through one printf
// conversion ("%.3g", "%.2f"; doubles only). Locale-independent output
// needs the "C" numeric locale, which the executables never change.
#include <string>

#include "common/math/types.h"

namespace tunnelfly::text {

std::string format_number(const char* printf_format, double v);
// The three coordinates through a format with three conversions ("[%g, %g, %g]").
std::string format_vec3(const char* printf_format, const Vec3& v);

// Three significant digits, the form of numbers in status, rejection and failure texts ("0.001",
// "0.05", "5.05e-05").
inline std::string significant3(double v) { return format_number("%.3g", v); }

// "(x, y, z)" with significant3 coordinates; rounding noise below a micrometre prints as 0.
std::string vec3(const Vec3& v);

}  // namespace tunnelfly::text
