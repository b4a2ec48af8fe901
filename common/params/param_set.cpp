#include "common/params/param_set.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/cli/strict_number.h"
#include "common/text/number_format.h"
#include "common/yaml/yaml_guard.h"

namespace tunnelfly {
namespace {

// A parameter file is small (a few hundred keys at most); the scan refuses aliases, merge keys,
// duplicate keys and oversized input before a node tree is built.
const yaml::YamlLimits kParamYamlLimits{yaml::kMaxFileBytes, 10000, 16};
const char* const kNotParams = ": not a YAML parameter file";

// Parameter names are letters, digits, '_' and '.': any other key (a line of /etc/shadow parses
// as one) means another kind of file, refused without quoting it.
void check_key_text(const YAML::Node& key, const std::string& source) {
  const std::string& text = key.Scalar();
  const bool name = !text.empty() && text.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_.") == std::string::npos;
  if (!name) {
    throw std::invalid_argument(source + kNotParams + " (line " +
                                std::to_string(key.Mark().line + 1) +
                                ": a key that is not a parameter name)");
  }
}

// Flattens nested YAML maps into dotted keys; leaves must be scalars.
void flatten(const YAML::Node& node, const std::string& prefix, const std::string& source,
             std::vector<std::pair<std::string, YAML::Node>>* out) {
  if (!node.IsMap()) {
    throw std::invalid_argument(source + ": expected a map of parameters" +
                                (prefix.empty() ? "" : " under '" + prefix + "'"));
  }
  for (const auto& kv : node) {
    check_key_text(kv.first, source);
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap()) {
      flatten(kv.second, key, source, out);
    } else if (kv.second.IsScalar()) {
      out->emplace_back(key, kv.second);
    } else {
      throw std::invalid_argument(source + ": parameter '" + key + "' must be a number");
    }
  }
}

// Decimal only, whole text (the shared strict conversion): std::stod would take " 2", "0x2" and
// "2kg" (as 2).
double parse_number(const std::string& text, const std::string& key, const std::string& source) {
  const std::optional<double> v = cli::to_finite_number(text);
  if (!v) {
    throw std::invalid_argument(source + ": parameter '" + key + "' = '" + yaml::echo_safe(text) +
                                "' is not a number");
  }
  return *v;
}

}  // namespace

void ParamSet::add(double* field, ParamSpec spec) {
  spec.default_value = *field;
  declare(std::move(spec), {field, nullptr});
}

void ParamSet::add_int(int* field, ParamSpec spec) {
  spec.integer = true;
  spec.default_value = *field;
  declare(std::move(spec), {nullptr, field});
}

void ParamSet::declare(ParamSpec spec, Binding binding) {
  if (index_of(spec.key) >= 0) throw std::logic_error("parameter declared twice: " + spec.key);
  if (!(spec.min_value <= spec.default_value && spec.default_value <= spec.max_value)) {
    throw std::logic_error("default of " + spec.key + " (" +
                           text::format_number("%.6g", spec.default_value) +
                           ") outside its own range");
  }
  specs_.push_back(std::move(spec));
  bindings_.push_back(binding);
  set_.push_back(false);
}

bool ParamSet::was_set(const std::string& key) const {
  const int i = index_of(key);
  if (i < 0) throw std::invalid_argument("unknown parameter '" + key + "'");
  return set_[static_cast<std::size_t>(i)];
}

int ParamSet::index_of(const std::string& key) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

void ParamSet::check(const ParamSpec& spec, double value, const std::string& source) const {
  if (!std::isfinite(value) || value < spec.min_value || value > spec.max_value) {
    throw std::invalid_argument(source + ": parameter '" + spec.key +
                                "' = " + text::format_number("%.6g", value) + " is outside [" +
                                text::format_number("%.6g", spec.min_value) + ", " +
                                text::format_number("%.6g", spec.max_value) + "] " + spec.unit);
  }
  if (spec.integer && std::floor(value) != value) {
    throw std::invalid_argument(source + ": parameter '" + spec.key + "' = " +
                                text::format_number("%.6g", value) + " must be a whole number");
  }
}

void ParamSet::write(int index, double value) {
  const Binding& b = bindings_[static_cast<std::size_t>(index)];
  set_[static_cast<std::size_t>(index)] = true;
  if (b.as_int) {
    *b.as_int = static_cast<int>(value);
  } else {
    *b.as_double = value;
  }
}

void ParamSet::set(const std::string& key, double value) {
  const int i = index_of(key);
  if (i < 0) throw std::invalid_argument("unknown parameter '" + key + "' (see --help-params)");
  check(specs_[static_cast<std::size_t>(i)], value, "--param");
  write(i, value);
}

double ParamSet::get(const std::string& key) const {
  const int i = index_of(key);
  if (i < 0) throw std::invalid_argument("unknown parameter '" + key + "'");
  const Binding& b = bindings_[static_cast<std::size_t>(i)];
  return b.as_int ? static_cast<double>(*b.as_int) : *b.as_double;
}

void ParamSet::apply_yaml_text(const std::string& yaml_text, const std::string& source_name) {
  yaml::check_plain_yaml(yaml_text, source_name, "parameter file", kParamYamlLimits);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {  // the scan above has parsed the same text already
    throw std::invalid_argument(source_name + kNotParams + " (line " +
                                std::to_string(e.mark.line + 1) + ")");
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  std::vector<std::pair<std::string, YAML::Node>> leaves;
  flatten(root, "", source_name, &leaves);
  // Validate everything first so a bad file changes nothing.
  std::vector<std::pair<int, double>> staged;
  std::set<std::string> seen;  // "a: {b: 1}" and "a.b: 2" are one parameter given twice
  for (const auto& [key, node] : leaves) {
    const int i = index_of(key);
    if (i < 0) {
      throw std::invalid_argument(source_name + ": unknown parameter '" + key +
                                  "' (see --help-params)");
    }
    if (!seen.insert(key).second) {
      throw std::invalid_argument(source_name + ": parameter '" + key + "' is given twice");
    }
    const double v = parse_number(node.Scalar(), key, source_name);
    check(specs_[static_cast<std::size_t>(i)], v, source_name);
    staged.emplace_back(i, v);
  }
  for (const auto& [i, v] : staged) write(i, v);
}

void ParamSet::apply_yaml_file(const std::string& path) {
  // Read as text (size-capped before reading) and scanned there: YAML::LoadFile + Dump used to
  // build the whole node tree of whatever the file was first.
  apply_yaml_text(yaml::read_bounded_file(path, yaml::kMaxFileBytes, "parameter file"), path);
}

void ParamSet::apply_override(const std::string& key_equals_value) {
  const auto eq = key_equals_value.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("--param expects key=value, got '" + key_equals_value + "'");
  }
  const std::string key = key_equals_value.substr(0, eq);
  set(key, parse_number(key_equals_value.substr(eq + 1), key, "--param"));
}

std::string ParamSet::help_table() const {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-44s %12s %12s %25s %-8s %s\n", "key", "default", "value",
                "range", "unit", "description");
  out << line;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParamSpec& s = specs_[i];
    char range[64];
    std::snprintf(range, sizeof(range), "[%.6g, %.6g]", s.min_value, s.max_value);
    std::snprintf(line, sizeof(line), "%-44s %12s %12s %25s %-8s ", s.key.c_str(),
                  text::format_number("%.6g", s.default_value).c_str(),
                  text::format_number("%.6g", get(s.key)).c_str(), range, s.unit.c_str());
    out << line << s.description << "\n";
  }
  return out.str();
}

}  // namespace tunnelfly
