#include <octomap/OcTree.h>

#include <stdexcept>

#include "common/map_codec/map_export.h"

namespace tunnelfly::map_codec {

void write_bt(const octomap::OcTree& tree, const std::string& path) {
  octomap::OcTree copy(tree);  // writeBinary prunes: never on the live tree
  if (!copy.writeBinary(path)) {
    throw std::runtime_error("write_bt: cannot write OctoMap file '" + path + "'");
  }
}

}  // namespace tunnelfly::map_codec
