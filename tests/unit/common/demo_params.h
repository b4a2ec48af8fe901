#pragma once
// A small ParamSet for the parameter tests (param_set_test, param_input_limits_test), and the text
// of the std::invalid_argument a call throws.
#include <functional>
#include <stdexcept>
#include <string>

#include "common/params/param_set.h"

namespace tunnelfly::testing {

struct Demo {  // the member initialisers are the parameters' defaults
  double mass = 1.23;
  double speed = 1.0;
  int count = 32;
};

inline ParamSet make(Demo* d) {
  ParamSet ps;
  ps.add(&d->mass, {"physics.mass", 0.1, 10.0, "kg", "vehicle mass"});
  ps.add(&d->speed, {"mission.speed", 0.1, 2.5, "m/s", "desired speed"});
  ps.add_int(&d->count, {"planning.samples", 8, 64, "1", "sphere samples"});
  return ps;
}

// "" when f throws nothing.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace tunnelfly::testing
