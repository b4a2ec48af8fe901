#pragma once
// CLI11 options whose text goes through the strict parser of strict_number.h (the only
// conversion: CLI11's own would take "-1" for an unsigned seed). A bad value is a CLI::ParseError,
// so every tool's existing `catch (const CLI::ParseError&)` exits with status 2 and the message.
// Header-only: included by the executables, which link CLI11 (the common library does not).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/cli/strict_number.h"

namespace tunnelfly::cli {

template <typename Int>
CLI::Option* add_whole_option(CLI::App& app, const std::string& name, Int& field,
                              const std::string& description, std::uint64_t min,
                              std::uint64_t max) {
  const auto store = [&field, name, min, max](const std::string& text) {
    try {
      field = static_cast<Int>(parse_whole_number(text, name, min, max));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
  };
  return app
      .add_option_function<std::string>(
          name, store, description + " (" + std::to_string(min) + ".." + std::to_string(max) + ")")
      ->type_name("UINT");
}

inline CLI::Option* add_real_option(CLI::App& app, const std::string& name, double& field,
                                    const std::string& description, double min, double max,
                                    const std::string& unit) {
  const auto store = [&field, name, min, max, unit](const std::string& text) {
    try {
      field = parse_real_number(text, name, min, max, unit);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
  };
  char range[64];
  std::snprintf(range, sizeof(range), " [%g, %g] %s", min, max, unit.c_str());
  return app.add_option_function<std::string>(name, store, description + range)->type_name("FLOAT");
}

}  // namespace tunnelfly::cli
