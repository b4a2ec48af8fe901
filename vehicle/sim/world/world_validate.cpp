// Checks a WorldSpec before anything flies in it: values first, then the geometry they make.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/text/number_format.h"
#include "common/types/aruco_dictionaries.h"
#include "common/yaml/yaml_guard.h"
#include "vehicle/sim/world/world_geometry.h"
#include "vehicle/sim/world/world_limits.h"

namespace tunnelfly::sim::detail {
namespace {

constexpr double kDuplicatePointDistance = 1e-6;  // [m] consecutive points closer are duplicates
constexpr double kMinHorizontalTangent = 0.2;     // |t_xy| limit: ~78 deg slope keeps l defined
constexpr double kSelfIntersectionStep = 0.02;    // [m] axis sampling of the self-intersection test

std::string num(double v) { return text::format_number("%g", v); }

std::string vec(const Vec3& v) { return text::format_vec3("[%g, %g, %g]", v); }

// "<key>: 5e+07 m is outside [0.3, 5] m": the limits of world_limits.h, named in the error.
void check_range(double value, double min, double max, const std::string& source,
                 const std::string& key, const std::string& unit) {
  if (!std::isfinite(value) || value < min || value > max) {
    fail(source, key,
         num(value) + " " + unit + " is outside [" + num(min) + ", " + num(max) + "] " + unit);
  }
}

// The number of markers in the dictionary, or the error naming it.
int dictionary_size(const std::string& dictionary, const std::string& source) {
  const ArucoDictionary* dict = find_aruco_dictionary(dictionary);
  if (!dict) {
    fail(source, "markers.dictionary",
         "unknown ArUco dictionary '" + yaml::echo_safe(dictionary) +
             "' (expected an OpenCV predefined name such as DICT_4X4_50)");
  }
  return dict->markers;
}

void validate_markers(const MarkerSpec& m, const std::string& source) {
  dictionary_size(m.dictionary, source);
  if (m.ids.size() != 4) {
    fail(source, "markers.ids",
         "needs exactly 4 ids (top-left, top-right, bottom-right, bottom-left), got " +
             std::to_string(m.ids.size()));
  }
  std::set<int> seen;
  for (int id : m.ids) {
    check_marker_id(id, m.dictionary, source);
    if (!seen.insert(id).second) fail(source, "markers.ids", "duplicate id " + std::to_string(id));
  }
  check_range(m.side_m, limits::kMinMarkerSideM, limits::kMaxMarkerSideM, source, "markers.side",
              "m");
}

void check_steepness(const WorldGeometry& g, const std::string& source) {
  const TunnelAxis& axis = g.axis;
  for (size_t i = 0; i < axis.samples().size(); ++i) {
    const double s = std::min(i * axis.sample_step(), axis.length());
    const Vec3 t = axis.tangent(s);
    if (t.head<2>().norm() < kMinHorizontalTangent) {
      fail(source, "centerline",
           "axis is too steep at s = " + num(s) + " m (horizontal part of the tangent " +
               num(t.head<2>().norm()) + " < " + num(kMinHorizontalTangent) +
               "): the level section frame needs a slope below ~78 deg");
    }
  }
}

void check_curvature(const WorldSpec& spec, const WorldGeometry& g, const std::string& source) {
  if (g.axis.min_radius() < spec.size_m) {
    fail(source, "centerline",
         "minimum radius of curvature " + num(g.axis.min_radius()) +
             " m at s = " + num(g.axis.min_radius_s()) +
             " m is below the limit size = " + num(spec.size_m) + " m (the inner wall would fold)");
  }
}

// The axis must not come back within size + 2 * wall_thickness (where two tubes would touch) of a
// part of itself more than twice that far away along the axis.
void check_self_intersection(const WorldSpec& spec, const WorldGeometry& g,
                             const std::string& source) {
  const double clearance = spec.size_m + 2.0 * spec.wall_thickness_m;
  const double window = 2.0 * clearance;
  const int n = static_cast<int>(std::ceil(g.axis.length() / kSelfIntersectionStep));
  std::vector<Vec3> p(n + 1);
  for (int i = 0; i <= n; ++i) p[i] = g.axis.point(g.axis.length() * i / n);
  const double ds = g.axis.length() / n;
  // In double: the limits keep window / ds small, but a cast of a huge ratio to int is undefined
  // (without the limits a size of 5e7 crashed here; docs/security.md).
  const double skip_steps = std::ceil(window / ds);
  if (skip_steps >= n) return;  // nothing is farther apart along the axis than the window
  const int skip = static_cast<int>(skip_steps);
  for (int i = 0; i <= n; ++i) {
    for (int j = i + skip + 1; j <= n; ++j) {
      const double d = (p[i] - p[j]).norm();
      if (d < clearance) {
        fail(source, "centerline",
             "axis self-intersects: s = " + num(i * ds) + " m and s = " + num(j * ds) + " m are " +
                 num(d) + " m apart, below size + 2 * wall_thickness = " + num(clearance) + " m");
      }
    }
  }
}

void check_above_ground(const WorldGeometry& g, const std::string& source) {
  const TunnelAxis& axis = g.axis;
  for (size_t i = 0; i < axis.samples().size(); ++i) {
    const double s = std::min(i * axis.sample_step(), axis.length());
    Vec3 t, l, u;
    axis.frame(s, &t, &l, &u);
    const double lowest = axis.point(s).z() - g.outer_half * u.z();
    if (lowest < -1e-9) {
      fail(source, "centerline",
           "the tube's outer wall goes below the ground plane z = 0 (z = " + num(lowest) +
               " m at s = " + num(s) + " m); raise the centre line");
    }
  }
}

void check_markers_fit(const WorldSpec& spec, const WorldGeometry& g, const std::string& source) {
  const EntranceFace& f = g.face;
  for (const auto& corners : marker_corners_of(g, *spec.markers)) {
    for (const Vec3& corner : corners) {
      const Vec3 q = f.local(corner);
      if (std::abs(q.y()) > f.half_width + 1e-9 || q.z() > f.v_top + 1e-9 ||
          q.z() < f.v_bottom - 1e-9) {
        fail(source, "markers.side",
             "markers of side " + num(spec.markers->side_m) +
                 " m do not fit on the entrance face "
                 "(a marker corner is at lateral " +
                 num(q.y()) + " m, vertical " + num(q.z()) + " m; the face spans lateral +-" +
                 num(f.half_width) + " m, vertical " + num(f.v_bottom) + ".." + num(f.v_top) +
                 " m, cut by the ground); raise the centre "
                 "line or use smaller markers");
      }
    }
  }
}

// The vehicle starts facing the entrance and must see its markers and fly to it: the straight
// line from the start to the entrance centre must not pass through a solid (a tube that loops back
// in front of its own entrance hides it).
void check_approach_clear(const WorldSpec& spec, const WorldGeometry& g,
                          const std::string& source) {
  constexpr double kStepM = 0.02;
  const Vec3 a = spec.start_position, b = g.axis.point(0.0);
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kStepM)));
  for (int i = 1; i < n; ++i) {
    const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
    const double d = signed_distance_at(g, p, nullptr);
    if (d <= 0.0) {
      fail(source, "start.position",
           "the straight line from the start " + vec(a) + " to the entrance centre " + vec(b) +
               " passes through a solid at " + vec(p) +
               " (the vehicle could neither see the entrance nor fly to it)");
    }
  }
}

}  // namespace

void fail(const std::string& source, const std::string& key, const std::string& what) {
  throw std::invalid_argument(source + ": key '" + key + "': " + what);
}

void check_marker_id(long long id, const std::string& dictionary, const std::string& source) {
  const int size = dictionary_size(dictionary, source);
  if (id < 0 || id >= size) {
    fail(source, "markers.ids",
         "id " + std::to_string(id) + " is outside " + dictionary + " (0.." +
             std::to_string(size - 1) + ")");
  }
}

namespace {

void check_point(const Vec3& p, const std::string& source, const std::string& key) {
  if (!p.allFinite()) fail(source, key, "non-finite point " + vec(p));
  for (int k = 0; k < 3; ++k) {
    check_range(p[k], -limits::kMaxCoordinateM, limits::kMaxCoordinateM, source, key, "m");
  }
}

// Count first (it bounds the loop), then each point, then the polyline length: the spline, its
// 1 cm resampling and the self-intersection test scale with it.
void validate_centerline(const std::vector<Vec3>& c, const std::string& source) {
  if (c.size() < 2)
    fail(source, "centerline", "needs at least 2 points, got " + std::to_string(c.size()));
  if (c.size() > limits::kMaxCenterlinePoints) {
    fail(source, "centerline",
         std::to_string(c.size()) + " points, over the limit of " +
             std::to_string(limits::kMaxCenterlinePoints));
  }
  double length = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    const std::string key = "centerline[" + std::to_string(i) + "]";
    check_point(c[i], source, key);
    if (i == 0) continue;
    const double step = (c[i] - c[i - 1]).norm();
    if (step < kDuplicatePointDistance)
      fail(source, key, "duplicates the previous point " + vec(c[i]));
    length += step;
  }
  if (length > limits::kMaxLengthM) {
    fail(source, "centerline",
         "polyline length " + num(length) + " m is over the limit of " + num(limits::kMaxLengthM) +
             " m");
  }
}

void validate_start(const WorldSpec& spec, const std::string& source) {
  check_point(spec.start_position, source, "start.position");
  const double distance = (spec.start_position - spec.centerline.front()).norm();
  if (distance > limits::kMaxStartDistanceM) {
    fail(source, "start.position",
         "the start is " + num(distance) + " m from the entrance, over the limit of " +
             num(limits::kMaxStartDistanceM) + " m");
  }
  // Compared in radians as stored (yaw_deg * M_PI / 180, the reader's arithmetic), so 360 passes.
  const double max_rad = limits::kMaxAbsYawDeg * M_PI / 180.0;
  if (!(std::abs(spec.start_yaw_rad) <= max_rad)) {
    fail(source, "start.yaw_deg",
         num(spec.start_yaw_rad * 180.0 / M_PI) + " deg is outside [" +
             num(-limits::kMaxAbsYawDeg) + ", " + num(limits::kMaxAbsYawDeg) + "] deg");
  }
}

}  // namespace

// Every number inside its physical limit (world_limits.h) before any geometry is built.
void validate_spec_values(const WorldSpec& spec, const std::string& source) {
  if (spec.name.empty()) fail(source, "name", "must not be empty");
  if (spec.name.size() > limits::kMaxNameChars) {
    fail(source, "name",
         std::to_string(spec.name.size()) + " characters, over the limit of " +
             std::to_string(limits::kMaxNameChars));
  }
  if (spec.cross_section != CrossSection::kNone) {
    check_range(spec.size_m, limits::kMinSizeM, limits::kMaxSizeM, source, "size", "m");
    check_range(spec.wall_thickness_m, limits::kMinWallM, limits::kMaxWallM, source,
                "wall_thickness", "m");
  }
  validate_centerline(spec.centerline, source);
  if (spec.markers) {
    if (spec.cross_section == CrossSection::kNone) {
      fail(source, "markers", "not allowed with cross_section none (there is no entrance face)");
    }
    validate_markers(*spec.markers, source);
  }
  validate_start(spec, source);
}

// Each plain range lies on the tube's axis, start before end (a world without a tube has none).
void check_plain_walls(const WorldSpec& spec, const WorldGeometry& g, const std::string& source) {
  for (size_t i = 0; i < spec.plain_walls.size(); ++i) {
    const auto& [s0, s1] = spec.plain_walls[i];
    const std::string key = "plain_walls[" + std::to_string(i) + "]";
    if (!g.has_tube()) fail(source, key, "a world without a tube has no walls to make plain");
    if (!(s0 >= 0.0 && s0 < s1 && s1 <= g.axis.length())) {
      fail(source, key,
           text::format_number("[%g, ", s0) + num(s1) +
               "] m must satisfy 0 <= s_start < s_end <= " + num(g.axis.length()) +
               " m (the axis length)");
    }
  }
}

void validate_geometry(const WorldSpec& spec, const WorldGeometry& g, const std::string& source) {
  check_steepness(g, source);
  check_plain_walls(spec, g, source);
  if (g.has_tube()) {
    check_curvature(spec, g, source);
    check_self_intersection(spec, g, source);
    check_above_ground(g, source);
    if (spec.markers) check_markers_fit(spec, g, source);
  }
  const double clearance = signed_distance_at(g, spec.start_position, nullptr);
  if (clearance <= 0.0) {
    fail(source, "start.position",
         "start " + vec(spec.start_position) + " is inside a solid (signed distance " +
             num(clearance) + " m, must be > 0)");
  }
  if (g.has_tube()) check_approach_clear(spec, g, source);
}

}  // namespace tunnelfly::sim::detail
