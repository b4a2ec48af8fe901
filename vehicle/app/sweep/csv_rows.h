#pragma once
// Reading back the CSV files a sweep writes (RFC 4180: fields quoted when they hold a comma, a
// quote or a line break, inner quotes doubled), so shards can be merged and reports rebuilt from
// files. The files may come from another machine: every record is bounded and a malformed one is
// refused with the file, the record number and what is wrong.
#include <cstddef>
#include <string>
#include <vector>

namespace tunnelfly::app {

struct CsvRecord {
  std::string text;                 // the record as written, without its final line break
  std::vector<std::string> fields;  // unquoted
  int line = 0;                     // 1-based line where the record starts
};

struct CsvLimits {
  std::size_t max_records = 1000000;  // a sweep of 10^6 flights
  std::size_t max_record_bytes = 64 * 1024;
  std::size_t max_fields = 64;
};

// Every record of `text` (the header first). Throws std::invalid_argument naming `source`, the
// line and the limit for an unterminated quote, a quote inside an unquoted field, a record over
// the limits, or records whose field count differs from the header's.
std::vector<CsvRecord> read_csv(const std::string& text, const std::string& source,
                                const CsvLimits& limits = {});

}  // namespace tunnelfly::app
