#pragma once
// What a flight is judged by: tracking error decomposed in the tunnel frame (inside the tunnel
// only), wall contacts, clearance, duration. Fed at the control rate by the app; knows nothing of
// the sim.
#include <string>

#include "common/math/types.h"

namespace tunnelfly::app {

// Tunnel frame at the commanded point: unit tangent, left and up (world).
struct TunnelFrame {
  Vec3 tangent = Vec3::UnitX(), left = Vec3::UnitY(), up = Vec3::UnitZ();
  bool inside =
      false;  // commanded point lies within the tunnel's length (or the open reference line)
};

struct RmseSummary {
  double longitudinal = 0.0, lateral = 0.0, vertical = 0.0;  // [m]
  int samples = 0;
};

class TrackingErrorAccumulator {
 public:
  // error_world = actual - commanded position.
  void add(const Vec3& error_world, const TunnelFrame& frame);
  RmseSummary summary() const;
  // Lateral and vertical errors only (for figures: a deviation that feeds itself shows here).
  double max_abs_lateral() const { return max_lateral_; }

 private:
  double sum_lon2_ = 0.0, sum_lat2_ = 0.0, sum_ver2_ = 0.0, max_lateral_ = 0.0;
  int n_ = 0;
};

}  // namespace tunnelfly::app
