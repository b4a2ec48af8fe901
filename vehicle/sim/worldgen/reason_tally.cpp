#include "vehicle/sim/worldgen/reason_tally.h"

#include <algorithm>
#include <cctype>

namespace tunnelfly::sim {
namespace {

bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_word(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// Length of the number starting at text[i] (digits, optional fraction and exponent), 0 if none.
std::size_t number_length(const std::string& text, std::size_t i) {
  std::size_t j = i;
  while (j < text.size() && is_digit(text[j])) ++j;
  if (j == i) return 0;
  if (j + 1 < text.size() && text[j] == '.' && is_digit(text[j + 1])) {
    ++j;
    while (j < text.size() && is_digit(text[j])) ++j;
  }
  if (j + 1 < text.size() && (text[j] == 'e' || text[j] == 'E')) {
    std::size_t k = j + 1;
    if (k < text.size() && (text[k] == '-' || text[k] == '+')) ++k;
    if (k < text.size() && is_digit(text[k])) {
      j = k;
      while (j < text.size() && is_digit(text[j])) ++j;
    }
  }
  return j - i;
}

}  // namespace

std::string normalise_reason(const std::string& reason) {
  std::string out;
  std::size_t i = 0;
  while (i < reason.size()) {
    // Digits that continue a word or a dotted name (DICT_4X4_50, gen_5_3, v1.2) are not numbers.
    const bool word_before = i > 0 && (is_word(reason[i - 1]) || reason[i - 1] == '.');
    const bool sign = (reason[i] == '-' || reason[i] == '+') && i + 1 < reason.size();
    const std::size_t start = sign ? i + 1 : i;
    const std::size_t n = word_before ? 0 : number_length(reason, start);
    if (n > 0) {
      out += '#';
      i = start + n;
    } else {
      out += reason[i];
      ++i;
    }
  }
  return out;
}

void ReasonTally::add(const std::string& reason) {
  Group& g = by_pattern_[normalise_reason(reason)];
  if (g.count == 0) {
    g.pattern = normalise_reason(reason);
    g.example = reason;
  }
  ++g.count;
  ++total_;
}

std::vector<ReasonTally::Group> ReasonTally::groups() const {
  std::vector<Group> out;
  for (const auto& [pattern, g] : by_pattern_) out.push_back(g);
  std::stable_sort(out.begin(), out.end(),
                   [](const Group& a, const Group& b) { return a.count > b.count; });
  return out;
}

void write_reason_table(std::ostream& out, const ReasonTally& tally) {
  if (tally.total() == 0) return;
  out << "| count | reason | example |\n|---|---|---|\n";
  for (const auto& g : tally.groups()) {
    out << "| " << g.count << " | " << markdown_cell(g.pattern) << " | " << markdown_cell(g.example)
        << " |\n";
  }
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += (c == '\n' || c == '\r') ? ' ' : c;
    }
  }
  return out;
}

}  // namespace tunnelfly::sim
