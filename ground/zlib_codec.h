#pragma once
// zlib streams (RFC 1950, what a browser's DecompressionStream('deflate') reads) for the map
// frames. zlib stays in zlib_codec.cpp.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace tunnelfly::ground {

// Compresses all of `data` (level 1-9). Throws std::runtime_error if zlib fails (out of memory).
std::string zlib_compress(std::string_view data, int level);

// Inflates one zlib stream that must fill exactly `expected_bytes` and end with the input. Refuses
// (nullopt and *error) a corrupt or truncated stream, one that inflates to more or fewer bytes,
// and bytes after its end; never allocates more than expected_bytes + 1.
std::optional<std::string> zlib_inflate_exact(std::string_view stream, std::size_t expected_bytes,
                                              std::string* error);

}  // namespace tunnelfly::ground
