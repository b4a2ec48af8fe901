// libFuzzer target: any bytes as a --params file, and the first line as a --param override. The
// contract: std::invalid_argument or success (a value inside its range), never a crash, hang,
// memory blow-up (an alias bomb) or sanitizer report; a refused file changes nothing.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "common/params/param_set.h"

namespace {

struct Demo {  // the member initialisers are the defaults
  double mass = 1.0, gain = 5.0;
  int samples = 32;
};

tunnelfly::ParamSet declare(Demo* d) {
  tunnelfly::ParamSet ps;
  ps.add(&d->mass, {"physics.mass", 0.1, 10.0, "kg", "vehicle mass"});
  ps.add(&d->gain, {"control.se3.kp_xy", 0.0, 50.0, "1/s^2", "position gain"});
  ps.add_int(&d->samples, {"planning.samples", 8, 64, "1", "sphere samples"});
  return ps;
}

bool in_range(const Demo& d) {
  return d.mass >= 0.1 && d.mass <= 10.0 && d.gain >= 0.0 && d.gain <= 50.0 && d.samples >= 8 &&
         d.samples <= 64;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Demo d;
  tunnelfly::ParamSet ps = declare(&d);
  try {
    ps.apply_yaml_text(text, "fuzz.yaml");
  } catch (const std::invalid_argument&) {
    if (d.mass != 1.0 || d.gain != 5.0 || d.samples != 32) std::abort();  // changed nothing
  }
  try {
    ps.apply_override(text.substr(0, text.find('\n')));
  } catch (const std::invalid_argument&) {
  }
  if (!in_range(d)) std::abort();
  return 0;
}
