#pragma once
// The speed-selection rule (paper Sec. III-C.2, written down): a speed is practical when none of
// its tunnel flights failed, its lateral and vertical tunnel-minus-open RMSE medians are within
// `tolerance_m` of the lowest over all speeds (the tunnel adds no more disturbance there than at
// the best speed), and, where the estimator counted features, the 10th percentile of the minimum
// tracked features is at least `min_features`. The recommended range is the longest run of
// consecutive practical speeds (the slower one on a tie).
#include <string>
#include <vector>

#include "vehicle/app/sweep/sweep_report.h"

namespace tunnelfly::app {

struct SpeedRangeRule {
  double tolerance_m = 0.005;  // 0.5 cm: below the spread of ten flights' RMSE medians
  double min_features = 20.0;  // the paper: "larger than 20" in its chosen range
};

struct SpeedRange {
  bool found = false;
  double low_mps = 0.0, high_mps = 0.0;
  std::vector<double> practical_mps;  // every speed that met the rule
};

// rows: summarise()'s, ascending speed. min_features_p10: per row, NaN where not measured.
SpeedRange select_speed_range(const std::vector<SpeedSummary>& rows,
                              const std::vector<double>& min_features_p10,
                              const SpeedRangeRule& rule = {});

// The rule in one sentence, with its numbers (for the report and the plots' caption).
std::string describe(const SpeedRangeRule& rule);

}  // namespace tunnelfly::app
