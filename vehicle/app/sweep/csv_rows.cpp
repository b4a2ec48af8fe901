#include "vehicle/app/sweep/csv_rows.h"

#include <stdexcept>

namespace tunnelfly::app {
namespace {

[[noreturn]] void refuse(const std::string& source, int line, const std::string& what) {
  throw std::invalid_argument(source + " line " + std::to_string(line) + ": " + what);
}

// Parses one record starting at text[pos]; leaves pos after its line break.
CsvRecord next_record(const std::string& text, std::size_t& pos, int& line,
                      const std::string& source, const CsvLimits& limits) {
  CsvRecord record;
  record.line = line;
  const std::size_t start = pos;
  std::string field;
  bool quoted = false, in_quotes = false;
  for (;; ++pos) {
    if (pos - start > limits.max_record_bytes) {
      refuse(source, record.line,
             "record longer than " + std::to_string(limits.max_record_bytes) + " bytes");
    }
    const bool end = pos >= text.size();
    const char c = end ? '\n' : text[pos];
    if (in_quotes) {
      if (end) refuse(source, record.line, "unterminated quoted field");
      if (c == '"' && pos + 1 < text.size() && text[pos + 1] == '"') {
        field += '"';
        ++pos;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      if (!field.empty() || quoted) refuse(source, line, "quote inside an unquoted field");
      quoted = in_quotes = true;
    } else if (c == ',' || c == '\n' || c == '\r') {
      record.fields.push_back(field);
      if (record.fields.size() > limits.max_fields) {
        refuse(source, record.line, "more than " + std::to_string(limits.max_fields) + " fields");
      }
      field.clear();
      quoted = false;
      if (c == ',') continue;
      record.text = text.substr(start, pos - start);
      if (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') ++pos;
      ++pos;
      ++line;
      return record;
    } else {
      if (quoted) refuse(source, line, "text after a closing quote");
      field += c;
    }
  }
}

}  // namespace

std::vector<CsvRecord> read_csv(const std::string& text, const std::string& source,
                                const CsvLimits& limits) {
  std::vector<CsvRecord> records;
  std::size_t pos = 0;
  int line = 1;
  while (pos < text.size()) {
    if (records.size() >= limits.max_records + 1) {
      refuse(source, line, "more than " + std::to_string(limits.max_records) + " records");
    }
    records.push_back(next_record(text, pos, line, source, limits));
    const CsvRecord& r = records.back();
    if (records.size() > 1 && r.fields.size() != records.front().fields.size()) {
      refuse(source, r.line,
             std::to_string(r.fields.size()) + " fields, the header has " +
                 std::to_string(records.front().fields.size()));
    }
  }
  if (records.empty()) throw std::invalid_argument(source + ": empty (no header)");
  return records;
}

}  // namespace tunnelfly::app
