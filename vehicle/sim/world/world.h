#pragma once
// The simulated world: a tunnel (or open area) loaded from a YAML world file, with exact geometry
// queries. This is the only place that knows the true tunnel; onboard modules never include it.
//
// Tunnel frame at arc length s along the axis: t (tangent), l (left = normalize(z_world x t)),
// u (up = t x l). The cross-section keeps its floor level: l is always horizontal.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/math/types.h"

namespace tunnelfly::sim {

enum class CrossSection { kSquare, kCircle, kNone };

struct MarkerSpec {
  std::string dictionary = "DICT_4X4_50";
  std::vector<int> ids;  // four ids, placed top-left, top-right, bottom-right, bottom-left
  double side_m = 0.10;
};

// Gusts of the air around the tunnel (optional key wind; none by default: a tunnel in a hall).
// The vehicle feels them as rotor drag on the gust velocity (aero.gust_drag), sheltered inside the
// tube. Horizontal gusts have std gust_std; vertical ones half of it (near the ground vertical
// gusts are damped: Dryden low-altitude sigma_w / sigma_u ~ 0.5 at 1 m, MIL-HDBK-1797).
struct WindSpec {
  double gust_std_mps = 0.0;   // std of the horizontal gust velocity [m/s]; 0: still air
  double length_m = 3.0;       // correlation length of the gusts (frozen turbulence) [m]
  double advection_mps = 1.0;  // mean wind carrying the gusts past a hovering vehicle [m/s]
};

// The albedo of a plain wall section: mid-grey paint.
inline constexpr double kPlainWallAlbedo = 0.5;

struct WorldSpec {
  std::string name;
  CrossSection cross_section = CrossSection::kSquare;
  double size_m = 0.60;  // inner side (square) or inner diameter (circle)
  double wall_thickness_m = 0.05;
  std::vector<Vec3> centerline;  // >= 2 points [m], world frame
  std::optional<MarkerSpec> markers;
  Vec3 start_position = Vec3::Zero();
  double start_yaw_rad = 0.0;
  uint32_t texture_seed = 1;  // seeded wall texture (optional key texture_seed)
  // Axis arc-length ranges [s_start, s_end] [m] whose walls are one uniform albedo (a painted or
  // smooth plastic section, nothing for a feature tracker to hold on to); optional key plain_walls.
  std::vector<std::array<double, 2>> plain_walls;
  WindSpec wind;  // optional key wind: {gust_std [m/s], length [m], advection [m/s]}
};

// Parses and validates; throws std::invalid_argument naming the file, the key and the problem.
WorldSpec load_world_spec_file(const std::string& path);
WorldSpec parse_world_spec(const std::string& yaml_text, const std::string& source_name);
// A built-in name (straight, curved_1, curved_2, curved_3, vent_1, vent_2, open) or a path.
WorldSpec resolve_world(const std::string& name_or_path);
std::vector<std::string> catalogue_names();

// Where a point sits relative to the tunnel axis.
struct SectionQuery {
  double s = 0.0;              // arc length of the closest axis point [m], clamped to [0, length]
  Vec3 p_axis = Vec3::Zero();  // closest axis point
  Vec3 tangent = Vec3::UnitX(), left = Vec3::UnitY(), up = Vec3::UnitZ();
  double lateral = 0.0;   // offset along left [m]
  double vertical = 0.0;  // offset along up [m]
  double along = 0.0;     // offset along tangent beyond the ends (0 inside [0, length]) [m]
  bool inside = false;    // within the tube's length and inner cross-section
};

// Distances from a point to the surfaces around it, for aerodynamics [m]; +inf where there is none.
struct Clearances {
  double ground = 0.0;   // down to the surface below (tunnel floor inside, z=0 plane outside)
  double ceiling = 0.0;  // up to the surface above (tunnel ceiling, else +inf)
  double wall_left = 0.0, wall_right = 0.0;  // along +left / -left to the side walls
  Vec3 nearest_wall_dir = Vec3::Zero();  // unit, world frame, towards the nearest side/round wall
  double nearest_wall = 0.0;             // distance to it
  double section_size = 0.0;             // D [m] of the tunnel here, 0 outside
  bool in_tunnel = false;
};

struct Triangle {
  Vec3 a, b, c;
  int surface = 0;  // 0 ground, 1 tunnel inner wall, 2 tunnel outer wall/rims, 3 entrance face
};

class World {
 public:
  explicit World(WorldSpec spec);
  const WorldSpec& spec() const { return spec_; }
  double length() const;  // axis arc length [m] (the reference line length in open areas)

  // Axis point and frame at arc length s (clamped); for `none` the reference line.
  Vec3 axis_point(double s) const;
  void axis_frame(double s, Vec3* tangent, Vec3* left, Vec3* up) const;

  SectionQuery section(const Vec3& p_world) const;
  Clearances clearances(const Vec3& p_world) const;
  // Signed distance from a point to the nearest solid (walls with thickness, entrance face,
  // ground): positive in free space [m]. Exact for planar parts, within 1 mm for curved walls.
  double signed_distance(const Vec3& p_world) const;
  // Outward surface normal of the nearest solid at p (unit).
  Vec3 surface_normal(const Vec3& p_world) const;

  // Entrance: axis point at s = 0 and the tangent there (pointing into the tunnel).
  Vec3 entrance_center() const { return axis_point(0.0); }
  Vec3 entrance_normal() const;
  // True marker centres and corners on the entrance face (world), in the order of
  // spec().markers->ids.
  std::vector<Vec3> marker_centers() const;
  std::vector<std::array<Vec3, 4>> marker_corners() const;

  // Triangle mesh of walls (with thickness), entrance face and ground for sensor rendering.
  std::vector<Triangle> mesh() const;
  // Seeded procedural wall albedo in [0,1] at a world point on a wall (for the camera model);
  // kPlainWallAlbedo on a plain_walls section.
  double wall_albedo(const Vec3& p_world) const;

 private:
  struct Impl;
  WorldSpec spec_;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace tunnelfly::sim
