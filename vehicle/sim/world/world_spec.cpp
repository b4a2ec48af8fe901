// World file parsing: the YAML schema below is a contract other tools rely on. Unknown keys are
// rejected at every level so a typo never silently falls back to a default.
//
//   name: text                     cross_section: square | circle | none
//   size: [m] (square/circle)      wall_thickness: [m], optional (0.05)
//   centerline: >= 2 points [x, y, z] [m]
//   markers: {dictionary, ids: [4 ids], side [m]}   optional, not with none
//   start: {position: [x, y, z] [m], yaw_deg: [deg] optional (0)}
//   texture_seed: integer >= 0, optional (1)
//   plain_walls: list of [s_start, s_end] [m] along the axis, optional (none): untextured walls
//   wind: {gust_std [m/s], length [m] optional (3), advection [m/s] optional (1)}, optional
// Every number has a physical limit (world_limits.h, checked before any geometry is built); the
// text is scanned first (common/yaml/yaml_guard.h: size cap, no aliases or duplicate keys).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "common/yaml/yaml_guard.h"
#include "vehicle/sim/world/world_geometry.h"
#include "vehicle/sim/world/world_limits.h"

namespace tunnelfly::sim {
namespace {

using detail::fail;

std::string at_line(const YAML::Node& node) {
  return node.Mark().is_null() ? "" : " (line " + std::to_string(node.Mark().line + 1) + ")";
}

std::string joined(const std::set<std::string>& words) {
  std::string list;
  for (const std::string& w : words) list += (list.empty() ? "" : ", ") + w;
  return list;
}

void check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                const std::string& prefix, const std::string& source) {
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    if (allowed.count(key) == 0) {
      fail(source, prefix + yaml::echo_safe(key),
           "unknown key" + at_line(entry.first) + " (allowed: " + joined(allowed) + ")");
    }
  }
}

// A map none of whose keys is a world key is some other file (/etc/shadow parses as a map of its
// lines): refused without quoting any of it, where an unknown-key error would quote a line.
void check_is_world(const YAML::Node& root, const std::set<std::string>& allowed,
                    const std::string& source) {
  const char* const what = "not a YAML world file";
  if (!root.IsMap()) fail(source, "(document)", std::string(what) + " (not a map of keys)");
  for (const auto& entry : root) {
    if (allowed.count(entry.first.as<std::string>()) > 0) return;
  }
  fail(source, "(document)",
       std::string(what) + " (none of its keys is a world key: " + joined(allowed) + ")");
}

YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& path,
                   const std::string& source) {
  const YAML::Node node = map[key];
  if (!node) fail(source, path, "missing required key");
  return node;
}

double read_number(const YAML::Node& node, const std::string& path, const std::string& source) {
  double value = 0.0;
  try {
    if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, path, "must be a number" + at_line(node));
  }
  if (!std::isfinite(value)) {
    fail(source, path, "must be finite (got " + yaml::echo_safe(node.Scalar()) + ")");
  }
  return value;
}

std::string read_text(const YAML::Node& node, const std::string& path, const std::string& source) {
  if (!node.IsScalar()) fail(source, path, "must be text" + at_line(node));
  return node.Scalar();
}

long long read_integer(const YAML::Node& node, const std::string& path, const std::string& source) {
  try {
    if (node.IsScalar()) return node.as<long long>();
  } catch (const YAML::Exception&) {
  }
  fail(source, path, "must be an integer" + at_line(node));
}

Vec3 read_point(const YAML::Node& node, const std::string& path, const std::string& source) {
  if (!node.IsSequence() || node.size() != 3) {
    fail(source, path, "must be a point [x, y, z] of 3 numbers" + at_line(node));
  }
  return {read_number(node[0], path, source), read_number(node[1], path, source),
          read_number(node[2], path, source)};
}

CrossSection read_cross_section(const YAML::Node& node, const std::string& source) {
  const std::string text = read_text(node, "cross_section", source);
  if (text == "square") return CrossSection::kSquare;
  if (text == "circle") return CrossSection::kCircle;
  if (text == "none") return CrossSection::kNone;
  fail(source, "cross_section",
       "unknown value '" + yaml::echo_safe(text) + "' (expected square, circle or none)");
}

std::vector<Vec3> read_centerline(const YAML::Node& node, const std::string& source) {
  if (!node.IsSequence()) fail(source, "centerline", "must be a list of points" + at_line(node));
  std::vector<Vec3> points;
  for (size_t i = 0; i < node.size(); ++i) {
    points.push_back(read_point(node[i], "centerline[" + std::to_string(i) + "]", source));
  }
  return points;
}

std::vector<std::array<double, 2>> read_plain_walls(const YAML::Node& node,
                                                    const std::string& source) {
  if (!node.IsSequence() || node.size() > limits::kMaxPlainWalls) {
    fail(source, "plain_walls",
         "must be a list of at most " + std::to_string(limits::kMaxPlainWalls) +
             " [s_start, s_end] ranges" + at_line(node));
  }
  std::vector<std::array<double, 2>> ranges;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string key = "plain_walls[" + std::to_string(i) + "]";
    if (!node[i].IsSequence() || node[i].size() != 2) {
      fail(source, key, "must be [s_start, s_end] in metres along the axis" + at_line(node[i]));
    }
    ranges.push_back({read_number(node[i][0], key, source), read_number(node[i][1], key, source)});
  }
  return ranges;
}

MarkerSpec read_markers(const YAML::Node& node, const std::string& source) {
  if (!node.IsMap()) fail(source, "markers", "must be a map" + at_line(node));
  check_keys(node, {"dictionary", "ids", "side"}, "markers.", source);
  MarkerSpec m;
  m.dictionary = read_text(require(node, "dictionary", "markers.dictionary", source),
                           "markers.dictionary", source);
  const YAML::Node ids = require(node, "ids", "markers.ids", source);
  if (!ids.IsSequence()) fail(source, "markers.ids", "must be a list of integers" + at_line(ids));
  for (const auto& id : ids) {
    const long long value = read_integer(id, "markers.ids", source);
    detail::check_marker_id(value, m.dictionary, source);  // before the narrowing to int
    m.ids.push_back(static_cast<int>(value));
  }
  m.side_m = read_number(require(node, "side", "markers.side", source), "markers.side", source);
  return m;
}

void read_start(const YAML::Node& node, const std::string& source, WorldSpec* spec) {
  if (!node.IsMap()) fail(source, "start", "must be a map" + at_line(node));
  check_keys(node, {"position", "yaw_deg"}, "start.", source);
  spec->start_position =
      read_point(require(node, "position", "start.position", source), "start.position", source);
  if (node["yaw_deg"]) {
    spec->start_yaw_rad = read_number(node["yaw_deg"], "start.yaw_deg", source) * M_PI / 180.0;
  }
}

double read_bounded(const YAML::Node& node, const std::string& key, double lo, double hi,
                    const char* unit, const std::string& source) {
  const double v = read_number(node, key, source);
  if (!(v >= lo && v <= hi)) {
    fail(source, key,
         std::to_string(v) + " " + unit + " is outside [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "] " + unit);
  }
  return v;
}

WindSpec read_wind(const YAML::Node& node, const std::string& source) {
  if (!node.IsMap()) fail(source, "wind", "must be a map" + at_line(node));
  check_keys(node, {"gust_std", "length", "advection"}, "wind.", source);
  WindSpec w;
  w.gust_std_mps = read_bounded(require(node, "gust_std", "wind.gust_std", source),
                                "wind.gust_std", 0.0, limits::kMaxGustStdMps, "m/s", source);
  if (node["length"]) {
    w.length_m = read_bounded(node["length"], "wind.length", limits::kMinGustLengthM,
                              limits::kMaxGustLengthM, "m", source);
  }
  if (node["advection"]) {
    w.advection_mps = read_bounded(node["advection"], "wind.advection", 0.0,
                                   limits::kMaxWindAdvectionMps, "m/s", source);
  }
  return w;
}

// The event scan refuses aliases, merge keys, duplicate keys and oversized input before a node
// tree is built; a centre line of kMaxCenterlinePoints points is 4 nodes a point.
const yaml::YamlLimits& world_yaml_limits() {
  static const yaml::YamlLimits bounds{yaml::kMaxFileBytes, 4 * limits::kMaxCenterlinePoints + 100,
                                       8};
  return bounds;
}

}  // namespace

WorldSpec parse_world_spec(const std::string& yaml_text, const std::string& source_name) {
  yaml::check_plain_yaml(yaml_text, source_name, "world file", world_yaml_limits());
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {  // the scan above has parsed the same text already
    fail(source_name, "(document)",
         "not a YAML world file (line " + std::to_string(e.mark.line + 1) + ")");
  }
  const std::set<std::string> keys = {"name",           "cross_section", "size",
                                      "wall_thickness", "centerline",    "markers",
                                      "start",          "texture_seed",  "plain_walls",
                                      "wind"};
  check_is_world(root, keys, source_name);
  check_keys(root, keys, "", source_name);
  WorldSpec spec;
  spec.name = read_text(require(root, "name", "name", source_name), "name", source_name);
  spec.cross_section =
      read_cross_section(require(root, "cross_section", "cross_section", source_name), source_name);
  const bool tube = spec.cross_section != CrossSection::kNone;
  if (tube || root["size"]) {
    spec.size_m = read_number(require(root, "size", "size", source_name), "size", source_name);
  }
  if (root["wall_thickness"]) {
    spec.wall_thickness_m = read_number(root["wall_thickness"], "wall_thickness", source_name);
  }
  spec.centerline =
      read_centerline(require(root, "centerline", "centerline", source_name), source_name);
  if (root["markers"]) spec.markers = read_markers(root["markers"], source_name);
  read_start(require(root, "start", "start", source_name), source_name, &spec);
  if (root["texture_seed"]) {
    const long long seed = read_integer(root["texture_seed"], "texture_seed", source_name);
    if (seed < 0 || seed > 0xFFFFFFFFll) {
      fail(source_name, "texture_seed",
           "must be in 0..4294967295 (got " + std::to_string(seed) + ")");
    }
    spec.texture_seed = static_cast<uint32_t>(seed);
  }
  if (root["plain_walls"]) spec.plain_walls = read_plain_walls(root["plain_walls"], source_name);
  if (root["wind"]) spec.wind = read_wind(root["wind"], source_name);
  detail::validate_spec_values(spec, source_name);
  detail::validate_geometry(spec, detail::WorldGeometry(spec), source_name);
  return spec;
}

WorldSpec load_world_spec_file(const std::string& path) {
  return parse_world_spec(yaml::read_bounded_file(path, yaml::kMaxFileBytes, "world file"), path);
}

}  // namespace tunnelfly::sim
