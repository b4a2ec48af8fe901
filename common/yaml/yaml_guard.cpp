#include "common/yaml/yaml_guard.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace tunnelfly::yaml {
namespace {

std::string line_of(const YAML::Mark& mark) {
  return mark.is_null() ? "" : " (line " + std::to_string(mark.line + 1) + ")";
}

// Walks the event stream keeping the path of the node being read ("markers.ids[2]") and, per open
// map, the keys seen so far. Throws on the first thing the schema readers must never see.
class GuardHandler : public YAML::EventHandler {
 public:
  GuardHandler(const std::string& source, const YamlLimits& limits)
      : source_(source), limits_(limits) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) fail("", mark, "a second YAML document ('---'): one document per file");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    value_node(mark, anchor);
    done_value();
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override {
    fail(child_path(), mark, "YAML aliases (*name) are not allowed: write the value out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                const std::string& value) override {
    if (in_key_position()) return key(mark, anchor, value);
    value_node(mark, anchor);
    done_value();
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark& mark, const std::string& /*name*/) override {
    fail(child_path(), mark, "YAML anchors (&name) are not allowed");
  }

 private:
  struct Frame {
    bool is_map = false;
    bool want_key = true;  // maps: the next event is a key
    std::string path, key;
    std::size_t index = 0;            // sequences: the next item's index
    std::map<std::string, int> keys;  // maps: key -> line (1-based) of its first use
  };

  [[noreturn]] void fail(const std::string& path, const YAML::Mark& mark,
                         const std::string& what) const {
    throw std::invalid_argument(source_ + ": key '" + (path.empty() ? "(document)" : path) +
                                "': " + what + line_of(mark));
  }

  bool in_key_position() const {
    return !stack_.empty() && stack_.back().is_map && stack_.back().want_key;
  }

  std::string child_path() const {
    if (stack_.empty()) return "";
    const Frame& top = stack_.back();
    if (!top.is_map) return top.path + "[" + std::to_string(top.index) + "]";
    return top.path.empty() ? top.key : top.path + "." + top.key;
  }

  void count(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor)
      fail(child_path(), mark, "YAML anchors (&name) are not allowed");
    if (++nodes_ > limits_.max_nodes) {
      fail("", mark,
           "more than " + std::to_string(limits_.max_nodes) +
               " YAML nodes (values, lists, maps), the limit for this file");
    }
  }

  // A value that is not a plain-text key: keys must be text (no lists, maps or nulls as keys).
  void value_node(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (in_key_position()) fail(stack_.back().path, mark, "a key must be plain text");
    count(mark, anchor);
  }

  void key(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& text) {
    count(mark, anchor);
    Frame& top = stack_.back();
    top.key = echo_safe(text);
    if (text == "<<") fail(child_path(), mark, "YAML merge keys (<<) are not allowed");
    const auto [at, fresh] = top.keys.emplace(text, mark.line + 1);
    if (!fresh) {
      fail(child_path(), mark,
           "duplicate key (first at line " + std::to_string(at->second) + "); give it once");
    }
    top.want_key = false;
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    value_node(mark, anchor);
    if (stack_.size() >= limits_.max_depth) {
      fail(child_path(), mark,
           "nested deeper than " + std::to_string(limits_.max_depth) +
               " levels, the limit for this file");
    }
    Frame frame;
    frame.is_map = is_map;
    frame.path = child_path();
    stack_.push_back(std::move(frame));
  }

  void close() {
    stack_.pop_back();
    done_value();
  }

  void done_value() {
    if (stack_.empty()) return;
    Frame& top = stack_.back();
    if (top.is_map) {
      top.want_key = true;
    } else {
      ++top.index;
    }
  }

  const std::string& source_;
  const YamlLimits& limits_;
  std::vector<Frame> stack_;
  std::size_t nodes_ = 0;
  int documents_ = 0;
};

std::string over_limit(std::size_t bytes, std::size_t max_bytes) {
  return "is " + std::to_string(bytes) + " bytes, over the limit of " + std::to_string(max_bytes) +
         " bytes";
}

}  // namespace

std::string echo_safe(const std::string& text) {
  std::string out = text.substr(0, kMaxEchoedChars);
  for (char& c : out) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return text.size() > kMaxEchoedChars ? out + "..." : out;
}

std::string read_bounded_file(const std::string& path, std::size_t max_bytes,
                              const std::string& what) {
  const std::string name = what + " '" + path + "'";
  std::error_code ec;
  // Regular files only: /dev/zero or a FIFO has no size to check and may never end.
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(name + ": cannot read (not a regular file)");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::invalid_argument(name + ": cannot read");
  if (size > max_bytes) throw std::invalid_argument(name + ": " + over_limit(size, max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(name + ": cannot read (permission denied?)");
  std::string text(max_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw std::invalid_argument(name + ": cannot read");
  text.resize(static_cast<std::size_t>(in.gcount()));
  // The file may have grown since file_size().
  if (text.size() > max_bytes)
    throw std::invalid_argument(name + ": " + over_limit(size, max_bytes));
  return text;
}

void check_plain_yaml(const std::string& text, const std::string& source, const std::string& kind,
                      const YamlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw std::invalid_argument(source +
                                ": key '(document)': " + over_limit(text.size(), limits.max_bytes));
  }
  std::istringstream in(text);
  GuardHandler handler(source, limits);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(handler)) {
    }
  } catch (const YAML::Exception& e) {
    // yaml-cpp's messages are fixed texts, some followed by ": <the offending characters>"; only
    // the fixed part is kept so no file content reaches the error.
    const std::string where = e.mark.is_null()
                                  ? ""
                                  : " at line " + std::to_string(e.mark.line + 1) + ", column " +
                                        std::to_string(e.mark.column + 1);
    throw std::invalid_argument(source + ": key '(document)': not a YAML " + kind +
                                " (syntax error" + where + ": " + e.msg.substr(0, e.msg.find(':')) +
                                ")");
  }
}

}  // namespace tunnelfly::yaml
