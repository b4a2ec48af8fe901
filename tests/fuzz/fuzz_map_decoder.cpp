// libFuzzer target: a stream of map updates into common/map_codec's MapDecoder, as the ground gets
// them from DDS (the vehicle, or anyone on the network, controls every field). The input is a
// sequence of records:
//   byte 0: bit 0 full snapshot, bit 1 raw (payload is zstd_bytes as is; otherwise the payload is
//           a decompressed OctoMap stream that is zstd-compressed here, with checksum, so the
//           fuzzer reaches the header, structure checks and OctoMap's parser), bits 2-3 resolution
//   byte 1: sequence step (signed) from the previous record
//   byte 2: box half-width in 0.25 m steps (255: 1e9 m)
//   bytes 3-4: payload length (little endian), then the payload
// After the records the occupied voxels are expanded as the ground does for the browser.
#include <zstd.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "common/map_codec/map_decoder.h"

namespace {

using tunnelfly::map_codec::MapUpdate;

std::vector<std::uint8_t> compress(const std::uint8_t* p, std::size_t n) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(n));
  ZSTD_CCtx* ctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_compressionLevel, 1);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_contentSizeFlag, 1);
  const std::size_t got = ZSTD_compress2(ctx, out.data(), out.size(), p, n);
  ZSTD_freeCCtx(ctx);
  out.resize(ZSTD_isError(got) ? 0 : got);
  return out;
}

MapUpdate record(const std::uint8_t* h, const std::uint8_t* payload, std::size_t n,
                 std::uint64_t sequence) {
  static const double kResolutions[] = {0.04, 0.1, 0.05, 1e-300};
  MapUpdate u;
  u.sequence = sequence;
  u.full = h[0] & 1;
  u.resolution_m = kResolutions[(h[0] >> 2) & 3];
  const double half = h[2] == 255 ? 1e9 : 0.25 * h[2];
  u.box_min = tunnelfly::Vec3::Constant(-half);
  u.box_max = tunnelfly::Vec3::Constant(half);
  if (h[0] & 2) {
    u.zstd_bytes.assign(payload, payload + n);
  } else {
    u.zstd_bytes = compress(payload, n);
  }
  return u;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tunnelfly::map_codec::MapDecoder decoder;
  std::uint64_t sequence = 0;
  std::size_t pos = 0;
  for (int records = 0; records < 8 && pos + 5 <= size; ++records) {
    const std::uint8_t* h = data + pos;
    const std::size_t n = std::min<std::size_t>(h[3] | (h[4] << 8), size - pos - 5);
    sequence += static_cast<std::int8_t>(h[1]);
    decoder.apply(record(h, data + pos + 5, n, sequence));
    pos += 5 + n;
  }
  const auto cloud = decoder.occupied_voxels();
  return cloud.centers.size() > 0 ? 0 : 0;
}
