#pragma once
// Input guard for the YAML files tunnelfly reads (world files, parameter files): a size cap
// checked before reading, and a scan of the text with yaml-cpp's event parser BEFORE a YAML::Node
// is built, so hostile input never reaches the node tree (an alias bomb expands there, 10^6 points
// cost gigabytes there, and a duplicate key there silently keeps its first value).
// Errors are std::invalid_argument "<source>: key '<path>': <what>" and never quote file content
// beyond a key path of the file's own (at most kMaxEchoedChars characters).
#include <cstddef>
#include <string>

namespace tunnelfly::yaml {

inline constexpr std::size_t kMaxFileBytes = 1 << 20;  // 1 MiB: 15x the largest world we write
inline constexpr std::size_t kMaxEchoedChars = 40;     // longest key text quoted in an error

struct YamlLimits {
  std::size_t max_bytes = kMaxFileBytes;
  std::size_t max_nodes = 10000;  // scalars, nulls, maps and sequences together
  std::size_t max_depth = 16;     // nesting of maps and sequences
};

// The whole file, or std::invalid_argument "<what> '<path>': cannot read" (missing, unreadable,
// not a regular file) or "... is N bytes, over the limit of M bytes" (checked before reading).
std::string read_bounded_file(const std::string& path, std::size_t max_bytes,
                              const std::string& what);

// Refuses, naming the key path and line: more than one document, anchors (&), aliases (*), merge
// keys (<<), keys that are not plain text, duplicate keys in one map, and more nodes, nesting or
// bytes than `limits`. A syntax error is reported by line and column with yaml-cpp's fixed message
// (never the text around it).
// `kind` names the expected file in that message: "not a YAML world file (syntax error ...)".
void check_plain_yaml(const std::string& text, const std::string& source, const std::string& kind,
                      const YamlLimits& limits);

// `text` cut to kMaxEchoedChars, with anything but printable ASCII replaced by '?', for errors.
std::string echo_safe(const std::string& text);

}  // namespace tunnelfly::yaml
