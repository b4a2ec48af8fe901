#include "vehicle/app/sweep/speed_list.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/cli/strict_number.h"

namespace tunnelfly::app {
namespace {

// The shared strict conversion (std::stod took " 1", "0x1" and "1m/s" as numbers).
double parse_number(const std::string& text, const std::string& spec) {
  const std::optional<double> v = cli::to_finite_number(text);
  if (!v) throw std::invalid_argument("--speeds '" + spec + "': '" + text + "' is not a number");
  return *v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}

void check_speed(double v, const std::string& spec) {
  if (v < kMinSweepSpeedMps || v > kMaxSweepSpeedMps) {
    std::ostringstream msg;
    msg << "--speeds '" << spec << "': speed " << v << " m/s outside [" << kMinSweepSpeedMps << ", "
        << kMaxSweepSpeedMps << "]";
    throw std::invalid_argument(msg.str());
  }
}

void check_count(double count, const std::string& spec) {
  if (count > kMaxSweepSpeeds) {
    std::ostringstream msg;
    msg << "--speeds '" << spec << "': " << count << " speeds, over the limit of "
        << kMaxSweepSpeeds;
    throw std::invalid_argument(msg.str());
  }
}

// The sweep's files give speeds to 1 mm/s (flights.csv: 3 decimals), and reports group flights
// by the speed read back: a finer speed would be merged with its neighbour or misnamed there.
double to_resolution(double v, const std::string& spec) {
  const double mm_s = std::round(v * 1000.0);
  if (std::abs(v * 1000.0 - mm_s) > 1e-6) {
    std::ostringstream msg;
    msg << "--speeds '" << spec << "': speed " << v
        << " m/s is finer than the sweep's resolution of 0.001 m/s";
    throw std::invalid_argument(msg.str());
  }
  return mm_s / 1000.0;
}

std::vector<double> parse_range(const std::vector<std::string>& parts, const std::string& spec) {
  const double first = parse_number(parts[0], spec);
  const double last = parse_number(parts[1], spec);
  const double step = parse_number(parts[2], spec);
  if (!(step > 0.0)) {
    throw std::invalid_argument("--speeds '" + spec + "': step " + parts[2] + " must be > 0");
  }
  if (last < first) {
    throw std::invalid_argument("--speeds '" + spec + "': last " + parts[1] + " is below first " +
                                parts[0]);
  }
  // Bounds and count before the loop: they keep the count finite and small.
  check_speed(first, spec);
  check_speed(last, spec);
  check_count(std::floor((last - first) / step + 1e-6) + 1.0, spec);
  // Index-based so 0.1:2.5:0.1 gives exactly 25 values without accumulated rounding; each value
  // is rounded to 1e-9 m/s so the printed speeds are the intended decimals.
  const long n = std::lround(std::floor((last - first) / step + 1e-6));
  std::vector<double> speeds;
  for (long i = 0; i <= n; ++i) speeds.push_back(std::round((first + i * step) * 1e9) / 1e9);
  return speeds;
}

}  // namespace

std::vector<double> parse_speed_list(const std::string& spec) {
  std::vector<double> speeds;
  const std::vector<std::string> range = split(spec, ':');
  if (range.size() == 3) {
    speeds = parse_range(range, spec);
  } else if (range.size() == 1) {
    const std::vector<std::string> items = split(spec, ',');
    check_count(static_cast<double>(items.size()), spec);
    for (const std::string& item : items) speeds.push_back(parse_number(item, spec));
  } else {
    throw std::invalid_argument("--speeds '" + spec +
                                "': expected first:last:step or a comma list");
  }
  if (speeds.empty()) throw std::invalid_argument("--speeds '" + spec + "': no speeds");
  for (double& v : speeds) {
    check_speed(v, spec);
    v = to_resolution(v, spec);
  }
  return speeds;
}

std::string speed_text(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof(buf), v).ptr;
  return std::string(buf, end);
}

}  // namespace tunnelfly::app
