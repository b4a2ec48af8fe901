#include "vehicle/app/flight_metrics.h"

#include <algorithm>
#include <cmath>

namespace tunnelfly::app {

void TrackingErrorAccumulator::add(const Vec3& error_world, const TunnelFrame& frame) {
  if (!frame.inside) return;
  const double lon = error_world.dot(frame.tangent);
  const double lat = error_world.dot(frame.left);
  const double ver = error_world.dot(frame.up);
  sum_lon2_ += lon * lon;
  sum_lat2_ += lat * lat;
  sum_ver2_ += ver * ver;
  max_lateral_ = std::max(max_lateral_, std::abs(lat));
  ++n_;
}

RmseSummary TrackingErrorAccumulator::summary() const {
  if (n_ == 0) return {};
  return {std::sqrt(sum_lon2_ / n_), std::sqrt(sum_lat2_ / n_), std::sqrt(sum_ver2_ / n_), n_};
}

}  // namespace tunnelfly::app
