#include "ground/zlib_codec.h"

#include <zlib.h>

#include <climits>
#include <stdexcept>

namespace tunnelfly::ground {

std::string zlib_compress(std::string_view data, int level) {
  if (data.size() > UINT_MAX / 2) throw std::runtime_error("zlib_compress: input over 2 GB");
  uLongf out_bytes = compressBound(static_cast<uLong>(data.size()));
  std::string out(out_bytes, '\0');
  const int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &out_bytes,
                           reinterpret_cast<const Bytef*>(data.data()),
                           static_cast<uLong>(data.size()), level);
  if (rc != Z_OK) throw std::runtime_error("zlib compress2 failed: " + std::to_string(rc));
  out.resize(out_bytes);
  return out;
}

std::optional<std::string> zlib_inflate_exact(std::string_view stream, std::size_t expected_bytes,
                                              std::string* error) {
  auto bad = [&](const std::string& why) -> std::optional<std::string> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (stream.size() > UINT_MAX || expected_bytes >= UINT_MAX) return bad("zlib stream over 4 GB");
  // One spare byte: a stream that inflates past expected_bytes fills it instead of stopping
  // exactly at the limit, so "too long" is told apart from "exactly right".
  std::string out(expected_bytes + 1, '\0');
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) throw std::runtime_error("zlib inflateInit failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(stream.data()));
  zs.avail_in = static_cast<uInt>(stream.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&zs, Z_FINISH);
  const std::string message = zs.msg ? zs.msg : "";
  const std::size_t produced = zs.total_out;
  const std::size_t left_in = zs.avail_in;
  inflateEnd(&zs);
  if (produced > expected_bytes) {
    return bad("body inflates to more than its declared " + std::to_string(expected_bytes) +
               " bytes");
  }
  if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT) return bad("corrupt zlib stream: " + message);
  if (rc != Z_STREAM_END) return bad("truncated zlib stream (" + std::to_string(rc) + ")");
  if (produced != expected_bytes) {
    return bad("body inflates to " + std::to_string(produced) + " bytes, declared " +
               std::to_string(expected_bytes));
  }
  if (left_in != 0) return bad(std::to_string(left_in) + " bytes after the zlib stream");
  out.resize(expected_bytes);
  return out;
}

}  // namespace tunnelfly::ground
