// Writes the seed corpus of fuzz_map_decoder (tests/fuzz/corpus/map_decoder/): records in that
// target's format holding real OctoMap streams (a ring of tube wall, then a region update), so the
// fuzzer starts from inputs that get past every check. Run: make_map_decoder_seeds <dir>.
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

namespace {

// The uncompressed stream map_codec's compress_tree() writes.
std::string raw_stream(const octomap::OcTree& tree) {
  std::ostringstream s;
  s << "# Octomap OcTree binary file\n# written by tunnelfly map_codec\n#\n"
    << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres "
    << std::setprecision(17) << tree.getResolution() << "\ndata\n";
  tree.writeBinaryData(s);
  return s.str();
}

// flags: bit 0 full; resolution 0.04 (bits 2-3 = 0); payload compressed by the target.
std::string rec(bool full, int step, int half_quarters, const std::string& payload) {
  std::string r;
  r += static_cast<char>(full ? 1 : 0);
  r += static_cast<char>(step);
  r += static_cast<char>(half_quarters);
  r += static_cast<char>(payload.size() & 0xff);
  r += static_cast<char>(payload.size() >> 8);
  return r + payload;
}

void ring(octomap::OcTree* t, double x, bool occupied) {
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * M_PI * i / 24;
    t->updateNode(octomap::point3d(x, 0.3 * std::cos(a), 1.0 + 0.3 * std::sin(a)), occupied);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  octomap::OcTree full(0.04);
  for (double x = 0.0; x < 0.2; x += 0.04) ring(&full, x, true);
  octomap::OcTree region(0.04);
  ring(&region, 0.2, true);
  ring(&region, 0.0, false);
  const std::string f = raw_stream(full), r = raw_stream(region);
  std::ofstream(dir + "/full", std::ios::binary) << rec(true, 1, 8, f);
  std::ofstream(dir + "/full_then_region", std::ios::binary)
      << rec(true, 1, 8, f) << rec(false, 1, 8, r);
  std::ofstream(dir + "/region_first", std::ios::binary) << rec(false, 1, 8, r);
  octomap::OcTree empty(0.04);
  std::ofstream(dir + "/empty_full", std::ios::binary) << rec(true, 1, 0, raw_stream(empty));
  return 0;
}
