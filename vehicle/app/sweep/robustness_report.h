#pragma once
// What a mission sweep over many tunnels reports (docs/robustness.md): robustness.csv, one row per
// flight, and robustness.md: success rate, wall contacts, the minimum-clearance and lowest
// in-tunnel speed distributions, outcomes and failure reasons counted, and the failed flights with
// the folder of their kept artefacts.
#include <ostream>
#include <string>
#include <vector>

#include "vehicle/app/sweep/sweep_runner.h"

namespace tunnelfly::app {

// A field of a CSV row (RFC 4180): quoted when it holds a comma, a quote or a line break, with
// inner quotes doubled.
std::string csv_quote(const std::string& field);

// The p-th percentile (0..100) by linear interpolation between order statistics (numpy's default);
// NaN values are ignored, NaN for no value.
double percentile(std::vector<double> values, double p);

struct HistogramBin {
  double lower = 0.0;  // the bin is [lower, lower + width)
  int count = 0;
};
// Contiguous bins of `width` from the bin of the smallest value to that of the largest (empty bins
// included); NaN values are ignored.
std::vector<HistogramBin> histogram(const std::vector<double>& values, double width);

// Success is the mission's "success": it reached HOVER after the exit with no wall contact.
bool is_success(const SweepFlight& f);
// Why a flight failed, one line: the error it threw, else the mission's failure_reason, else its
// abort_reason, else "" (the outcome alone says it).
std::string failure_reason(const SweepFlight& f);
// What a failed flight is counted under (numbers are then replaced by #, sim::ReasonTally):
// "<outcome>: <failure_reason>", "(no reason given)" for an empty reason.
std::string reason_line(const SweepFlight& f);

extern const char* const kRobustnessCsvHeader;  // robustness.csv's header, no line break
void write_robustness_csv(std::ostream& out, const std::vector<SweepFlight>& flights);
// command: the command line that produced the flights. artefacts: failed flights' folders exist
// (the sweep had --out), so the failure table names them.
void write_robustness_md(std::ostream& out, const std::vector<SweepFlight>& flights,
                         const std::string& command, bool artefacts);

}  // namespace tunnelfly::app
