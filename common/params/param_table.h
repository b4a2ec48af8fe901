#pragma once
// One table per config struct: the key, range, unit and reason of each field, written once and used
// both to declare the fields in a ParamSet and to validate a struct built in code (a config made in
// code never went through the ParamSet's checks). The default is the struct's own member
// initialiser, so it is written once too.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/params/param_set.h"

namespace tunnelfly {

template <class Config>
struct ParamField {
  double Config::*as_double = nullptr;  // exactly one of the two member pointers is set
  int Config::*as_int = nullptr;
  const char* key = "";  // relative to the prefix
  double min_value = 0.0;
  double max_value = 0.0;
  const char* unit = "1";
  const char* description = "";
};

template <class Config>
double field_value(const Config& config, const ParamField<Config>& field) {
  if (field.as_double) return config.*field.as_double;
  return static_cast<double>(config.*field.as_int);
}

// Declares each field under prefix + "." + key; its value in `config` is the default, so pass a
// default-constructed config (ParamSet::add).
template <class Config>
void declare_fields(ParamSet& params, Config& config, const std::string& prefix,
                    const std::vector<ParamField<Config>>& table) {
  for (const auto& field : table) {
    ParamSpec spec{prefix + "." + field.key, field.min_value, field.max_value, field.unit,
                   field.description};
    if (field.as_double) {
      params.add(&(config.*field.as_double), spec);
    } else {
      params.add_int(&(config.*field.as_int), spec);
    }
  }
}

// Throws std::invalid_argument naming the key, the value and the range of the first bad field.
template <class Config>
void validate_fields(const Config& config, const std::string& prefix,
                     const std::vector<ParamField<Config>>& table) {
  for (const auto& field : table) {
    const double value = field_value(config, field);
    if (!std::isfinite(value) || value < field.min_value || value > field.max_value) {
      std::ostringstream os;
      os << prefix << "." << field.key << " = " << value << " outside [" << field.min_value << ", "
         << field.max_value << "] " << field.unit;
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace tunnelfly
