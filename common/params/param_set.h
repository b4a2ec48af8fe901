#pragma once
// One description per parameter: key, range, unit and description, bound to a field of a plain
// config struct whose member initialiser is the default (the only place a default is written).
// The same table loads YAML, validates, applies --param overrides and prints --help-params.
// Errors name the key, the value and the limit (std::invalid_argument).
#include <string>
#include <vector>

namespace tunnelfly {

struct ParamSpec {
  std::string key;          // dotted path, e.g. "physics.mass"
  double min_value;         // inclusive
  double max_value;         // inclusive
  std::string unit;         // SI, e.g. "kg", "m/s", "1" for dimensionless
  std::string description;  // one sentence, with the source or reasoning where it matters
  bool integer = false;     // value must be a whole number
  double default_value = 0.0;  // not written by callers: add() takes the field's value
};

class ParamSet {
 public:
  // Declares a parameter bound to *field. The field's value at this call is the default, so declare
  // on a default-constructed config (its member initialisers). A duplicate key, or a default outside
  // the range, throws std::logic_error (a programming error, not bad input).
  void add(double* field, ParamSpec spec);
  void add_int(int* field, ParamSpec spec);

  // Applies a YAML document of nested maps (physics: {mass: 1.2}); unknown keys, non-numbers and
  // out-of-range values throw, naming the key and the limit. Nothing is changed if anything is bad.
  // Also refused (common/yaml/yaml_guard.h), before a node tree is built: a key given twice,
  // anchors, aliases and merge keys, more than 10000 nodes or 1 MiB; a file that is not a
  // parameter file is refused without quoting it.
  void apply_yaml_text(const std::string& yaml_text, const std::string& source_name);
  void apply_yaml_file(const std::string& path);  // regular files of at most 1 MiB
  // "key=value" from the command line.
  void apply_override(const std::string& key_equals_value);
  void set(const std::string& key, double value);
  double get(const std::string& key) const;
  // True once a file, an override or set() gave the key a value (even its default's).
  bool was_set(const std::string& key) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }
  // Fixed-width table: key, default, current, range, unit, description.
  std::string help_table() const;

 private:
  struct Binding {
    double* as_double = nullptr;
    int* as_int = nullptr;
  };
  void declare(ParamSpec spec, Binding binding);
  int index_of(const std::string& key) const;
  void check(const ParamSpec& spec, double value, const std::string& source) const;
  void write(int index, double value);
  std::vector<ParamSpec> specs_;
  std::vector<Binding> bindings_;
  std::vector<bool> set_;
};

}  // namespace tunnelfly
