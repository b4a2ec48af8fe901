#include "common/map_codec/octree_bytes.h"

#include <octomap/OcTree.h>
#include <zstd.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/map_codec/voxels.h"

namespace tunnelfly::map_codec {
namespace {

constexpr std::size_t kMaxTreeBytes = std::size_t{512} << 20;  // 512 MiB decompressed
constexpr int kTreeDepth = 16;                                 // OctoMap's fixed depth
constexpr int kKeyOffset = 32768;

struct Header {
  std::string id;
  std::size_t size = 0;
  double resolution = 0.0;
  std::size_t data_offset = 0;
};

bool parse_header(const std::string& text, Header* h, std::string* error) {
  static const std::string kFirstLine = "# Octomap OcTree binary file";
  if (text.compare(0, kFirstLine.size(), kFirstLine) != 0) {
    *error = "missing OctoMap binary header line";
    return false;
  }
  std::size_t pos = 0;
  bool has_size = false, has_res = false;
  // Header lines are short; anything longer than 64 lines is not an OctoMap header.
  for (int line_no = 0; line_no < 64 && pos < text.size(); ++line_no) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    std::istringstream in(line);
    std::string token;
    in >> token;
    if (token == "id") {
      in >> h->id;
    } else if (token == "size") {
      has_size = static_cast<bool>(in >> h->size);
    } else if (token == "res") {
      has_res = static_cast<bool>(in >> h->resolution);
    } else if (token == "data") {
      h->data_offset = pos;
      if (h->id != "OcTree") {
        *error = "tree id '" + h->id + "' is not OcTree";
      } else if (!has_size || !has_res || !(h->resolution > 0.0) || !std::isfinite(h->resolution)) {
        *error = "header lacks a valid size or res (res = " + std::to_string(h->resolution) + ")";
      } else {
        return true;
      }
      return false;
    }
  }
  *error = "OctoMap header has no 'data' line";
  return false;
}

// Walks the node stream iteratively (OctoMap's reader recurses without a depth limit and reads
// past the end): each inner node is two bytes of 2-bit child codes, 11 = inner child.
bool check_structure(const std::string& text, const Header& h, std::string* error) {
  const std::size_t data_bytes = text.size() - h.data_offset;
  if (h.size == 0) {
    if (data_bytes == 0) return true;
    *error = "empty tree carries " + std::to_string(data_bytes) + " data bytes";
    return false;
  }
  const auto* data = reinterpret_cast<const unsigned char*>(text.data() + h.data_offset);
  std::size_t cursor = 0, nodes = 1;
  std::vector<int> pending_inner;  // per depth on the stack: inner children still to read
  std::vector<int> depth_of;       // depth of the node whose children are pending
  pending_inner.push_back(1);      // the root itself
  depth_of.push_back(-1);
  while (!pending_inner.empty()) {
    if (pending_inner.back() == 0) {
      pending_inner.pop_back();
      depth_of.pop_back();
      continue;
    }
    --pending_inner.back();
    const int depth = depth_of.back() + 1;
    if (cursor + 2 > data_bytes) {
      *error = "node data truncated at byte " + std::to_string(cursor);
      return false;
    }
    int inner = 0;
    for (int b = 0; b < 2; ++b) {
      const unsigned bits = data[cursor + b];
      for (int i = 0; i < 4; ++i) {
        const unsigned code = (bits >> (2 * i)) & 3u;
        if (code != 0) ++nodes;
        if (code == 3u) ++inner;
      }
    }
    cursor += 2;
    if (inner > 0 && depth + 1 >= kTreeDepth) {
      *error = "node at depth " + std::to_string(depth + 1) + " has children (max depth 16)";
      return false;
    }
    if (inner > 0) {
      pending_inner.push_back(inner);
      depth_of.push_back(depth);
    }
  }
  if (cursor != data_bytes || nodes != h.size) {
    *error = "node stream has " + std::to_string(nodes) + " nodes in " + std::to_string(cursor) +
             " bytes, header says " + std::to_string(h.size) + " nodes in " +
             std::to_string(data_bytes) + " bytes";
    return false;
  }
  return true;
}

bool decompress(const std::vector<std::uint8_t>& bytes, std::string* out, std::string* error) {
  if (bytes.empty()) {
    *error = "zstd_bytes is empty";
    return false;
  }
  const unsigned long long size = ZSTD_getFrameContentSize(bytes.data(), bytes.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN) {
    *error = "zstd_bytes is not a zstd frame with a content size";
    return false;
  }
  if (size > kMaxTreeBytes) {
    *error = "zstd frame declares " + std::to_string(size) + " bytes, limit " +
             std::to_string(kMaxTreeBytes);
    return false;
  }
  out->resize(static_cast<std::size_t>(size));
  const std::size_t got = ZSTD_decompress(out->data(), out->size(), bytes.data(), bytes.size());
  if (ZSTD_isError(got) || got != size) {
    *error = std::string("zstd decompression failed: ") +
             (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short frame");
    return false;
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> compress_tree(const octomap::OcTree& tree, int zstd_level) {
  // The stream writeBinaryConst() produces, with the header written here: the library's
  // writeBinaryConst logs every call to stderr, the inlined writeBinaryData does not (NDEBUG).
  std::ostringstream stream;
  stream << "# Octomap OcTree binary file\n# written by tunnelfly map_codec\n#\n"
         << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres "
         << std::setprecision(17) << tree.getResolution() << "\ndata\n";
  tree.writeBinaryData(stream);
  const std::string raw = stream.str();
  std::vector<std::uint8_t> out(ZSTD_compressBound(raw.size()));
  ZSTD_CCtx* ctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_compressionLevel, zstd_level);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_contentSizeFlag, 1);
  const std::size_t n = ZSTD_compress2(ctx, out.data(), out.size(), raw.data(), raw.size());
  ZSTD_freeCCtx(ctx);
  if (ZSTD_isError(n)) {
    throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  }
  out.resize(n);
  return out;
}

std::unique_ptr<octomap::OcTree> decompress_tree(const std::vector<std::uint8_t>& bytes,
                                                 std::string* error) {
  std::string text;
  Header header;
  if (!decompress(bytes, &text, error) || !parse_header(text, &header, error) ||
      !check_structure(text, header, error)) {
    return nullptr;
  }
  auto tree = std::make_unique<octomap::OcTree>(header.resolution);
  if (header.size == 0) return tree;
  // readBinaryData, not readBinary: the header is parsed above, and readBinary logs each call.
  std::istringstream in(text.substr(header.data_offset));
  if (!tree->readBinaryData(in) || tree->size() != header.size) {
    *error = "OctoMap rejected the node stream";
    return nullptr;
  }
  return tree;
}

VoxelCloud occupied_voxels(const octomap::OcTree& tree) {
  VoxelCloud cloud;
  cloud.size_m = tree.getResolution();
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // A pruned leaf at depth d is a block of 2^(16 - d) voxels per axis from its index key.
    const int span = 1 << (max_depth - it.getDepth());
    const octomap::OcTreeKey first = it.getIndexKey();
    for (int dx = 0; dx < span; ++dx)
      for (int dy = 0; dy < span; ++dy)
        for (int dz = 0; dz < span; ++dz) {
          const Vec3 index(first[0] + dx - kKeyOffset, first[1] + dy - kKeyOffset,
                           first[2] + dz - kKeyOffset);
          cloud.centers.push_back((index + Vec3::Constant(0.5)) * cloud.size_m);
        }
  }
  return cloud;
}

std::uint64_t expanded_voxel_count(const octomap::OcTree& tree, bool occupied_only) {
  const unsigned max_depth = tree.getTreeDepth();
  std::uint64_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (occupied_only && !tree.isNodeOccupied(*it)) continue;
    n += std::uint64_t{1} << (3 * (max_depth - it.getDepth()));
  }
  return n;
}

}  // namespace tunnelfly::map_codec
