#pragma once
// Simulated time: everything onboard reads time from here, never from the wall clock. In real-time
// mode the scheduler paces advance() to the wall clock; in test and sweep mode it runs flat out.
#include <cstdint>

namespace tunnelfly {

class SimClock {
 public:
  // Time is kept in integer nanoseconds so that rates like 1 kHz and 30 Hz stay exact over long runs.
  void advance_ns(int64_t dt_ns) { now_ns_ += dt_ns; }
  int64_t now_ns() const { return now_ns_; }
  double now_s() const { return static_cast<double>(now_ns_) * 1e-9; }
  void reset(int64_t t_ns = 0) { now_ns_ = t_ns; }

 private:
  int64_t now_ns_ = 0;
};

constexpr int64_t seconds_to_ns(double s) { return static_cast<int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }

}  // namespace tunnelfly
