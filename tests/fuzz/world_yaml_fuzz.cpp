// libFuzzer target: any bytes as a world file. The contract under test: parse_world_spec either
// returns a valid spec (values and geometry checked), or throws std::invalid_argument; it never
// crashes, hangs, leaks, exhausts memory or trips a sanitizer, and an error stays short (never the
// file quoted). Any other exception escapes and libFuzzer reports it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "vehicle/sim/world/world.h"

namespace {

// An error may name keys of the input (echo_safe cuts each to 40 characters, nesting is at most 8)
// but never quote the file: its length is bounded whatever the input. (Searching the message for
// runs of the input instead would teach libFuzzer the message text through its memcmp hooks, and
// it then writes our own key lists into the input: a false echo. The unit tests check that no
// line of a non-world file is quoted.)
constexpr std::size_t kMaxMessageChars = 1024;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // parse_world_spec validates values and geometry exactly as World's constructor does, so an
    // accepted spec is not built a second time (the geometry checks dominate the run time).
    const tunnelfly::sim::WorldSpec spec = tunnelfly::sim::parse_world_spec(text, "fuzz.yaml");
    if (spec.centerline.size() < 2) std::abort();  // an accepted world has an axis
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).size() > kMaxMessageChars) std::abort();
  }
  return 0;
}
