#pragma once
// Internal to map_codec: OcTree <-> zstd bytes with validation.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/map_codec/map_update.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::map_codec {

std::vector<std::uint8_t> compress_tree(const octomap::OcTree& tree, int zstd_level);

// Decompresses and parses; on any problem returns nullptr and sets *error to a sentence naming
// what was wrong (size, checksum, header field, node structure).
std::unique_ptr<octomap::OcTree> decompress_tree(const std::vector<std::uint8_t>& bytes,
                                                 std::string* error);

}  // namespace tunnelfly::map_codec
