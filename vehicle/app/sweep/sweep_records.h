#pragma once
// A sweep's flights read back from the CSV files it wrote (flights.csv, and robustness.csv in
// mission mode), with every field a report reads. Reports are always made from these records, in a
// single run as after a merge of shards, so both give the same files byte for byte.
#include <string>
#include <vector>

#include "vehicle/app/sweep/csv_rows.h"
#include "vehicle/app/sweep/sweep_runner.h"

namespace tunnelfly::app {

// The CSV text of the flights, as write_flights_csv / write_robustness_csv write it.
struct SweepCsv {
  std::string flights;
  std::string robustness;  // empty: reference mode (no robustness.csv)
};

SweepCsv to_csv(const std::vector<SweepFlight>& flights, bool mission);

// Parses the text back. Throws std::invalid_argument naming `source`, the line and the column for
// a header that is not the sweep's, a field that is not a number where one is expected, or files
// whose rows do not describe the same flights.
std::vector<SweepFlight> from_csv(const SweepCsv& csv, const std::string& source);

}  // namespace tunnelfly::app
