#pragma once
// Counts free-text reasons (validator refusals, mission failures) by their shape: every number is
// replaced by '#', so "radius 0.58 m below 0.60 m" and "radius 0.61 m below 0.70 m" fall into one
// group, kept with one example that still has its numbers.
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace tunnelfly::sim {

// "stuck at s = 3.25 m for 5 s" -> "stuck at s = # m for # s". A number is a run of digits (with an
// optional sign, decimals and exponent) that does not continue a word, so names such as
// DICT_4X4_50 or gen_5_3 keep their digits.
std::string normalise_reason(const std::string& reason);

class ReasonTally {
 public:
  struct Group {
    std::string pattern;  // the normalised reason
    int count = 0;
    std::string example;  // the first reason seen in the group, numbers kept
  };

  void add(const std::string& reason);
  int total() const { return total_; }
  // Largest groups first; equal counts in pattern order.
  std::vector<Group> groups() const;

 private:
  std::map<std::string, Group> by_pattern_;
  int total_ = 0;
};

// Markdown table "| count | reason | example |", largest group first; nothing for an empty tally.
void write_reason_table(std::ostream& out, const ReasonTally& tally);
// Text for one markdown table cell: '|' escaped, line breaks as spaces.
std::string markdown_cell(const std::string& text);

}  // namespace tunnelfly::sim
