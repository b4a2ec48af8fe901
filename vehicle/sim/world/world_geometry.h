#pragma once
// Internal to sim_world: the built geometry behind World and the functions that query it.
//
// Layout (all in the entrance frame at s = 0: t0 into the tunnel, l0 left, u0 up, origin o = axis
// point at s = 0):
// - Tube: walls between the inner section (half side / radius a = size/2) and the outer section
//   (a + wall_thickness), swept along the axis from s = 0 to s = length; open at the exit end.
// - Entrance face: a plate occupying along in [0, kFaceThickness] behind the plane through o normal
// to
//   t0, lateral in [-half_width, half_width], vertical in [v_bottom, v_top], with the inner section
//   cut out as the opening. It is 2.0 m x 1.6 m (larger for big sections: kFaceMarginAroundTube
//   around the outer wall) and reaches down to the ground when the ground is closer than its half
//   height. The front plane (along = 0) is what a vehicle approaching the tunnel sees.
// - Ground: the half-space z < 0.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vehicle/sim/world/tunnel_axis.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim::detail {

constexpr double kFaceThickness = 0.05;     // [m] entrance plate thickness
constexpr double kFaceMinHalfWidth = 1.0;   // [m] plate is 2.0 m wide
constexpr double kFaceMinHalfHeight = 0.8;  // [m] plate is 1.6 m tall unless cut by the ground
constexpr double kFaceMarginAroundTube =
    0.3;                                  // [m] plate extends at least this far beyond the tube
constexpr double kMarkerGap = 0.03;       // [m] from the opening's bounding square to a marker
constexpr double kMarkerLift = 0.001;     // [m] markers sit this far in front of the face
constexpr double kMeshStepS = 0.03;       // [m] ring spacing of the wall meshes along s
constexpr int kCircleSides = 64;          // polygon sides of a round section (sag < 0.5 mm)
constexpr int kSquareSideSplits = 4;      // edges per side of a square section ring
constexpr double kGroundHalfSize = 20.0;  // [m] ground quad is 40 m x 40 m

struct EntranceFace {
  Vec3 origin = Vec3::Zero(), t = Vec3::UnitX(), l = Vec3::UnitY(), u = Vec3::UnitZ();
  double half_width = 0.0, v_bottom = 0.0, v_top = 0.0, thickness = kFaceThickness;
  // Coordinates of p in the entrance frame: x along t0 (0 on the front plane), y along l0, z along
  // u0.
  Vec3 local(const Vec3& p) const {
    const Vec3 d = p - origin;
    return {d.dot(t), d.dot(l), d.dot(u)};
  }
  Vec3 world(double along, double lateral, double vertical) const {
    return origin + along * t + lateral * l + vertical * u;
  }
};

struct WorldGeometry {
  explicit WorldGeometry(const WorldSpec& spec);
  CrossSection cross_section;
  double inner_half = 0.0, outer_half = 0.0;  // [m] half side or radius of the inner/outer section
  TunnelAxis axis;
  EntranceFace face;
  uint32_t texture_seed = 1;
  std::vector<std::array<double, 2>> plain_walls;  // WorldSpec::plain_walls
  bool has_tube() const { return cross_section != CrossSection::kNone; }
};

enum class Solid { kGround, kFace, kTube };

// 2-D signed distance of (lateral, vertical) to a section of half size `half` (negative inside).
double section_sdf(CrossSection shape, double half, double lateral, double vertical);
// Polygon of a section (lateral, vertical) pairs, counter-clockwise seen looking along -t.
std::vector<std::array<double, 2>> section_outline(CrossSection shape, double half);

SectionQuery section_at(const WorldGeometry& g, const Vec3& p_world);
Clearances clearances_at(const WorldGeometry& g, const Vec3& p_world);
double solid_distance(const WorldGeometry& g, Solid solid, const Vec3& p_world);
double signed_distance_at(const WorldGeometry& g, const Vec3& p_world, Solid* nearest);
Vec3 normal_at(const WorldGeometry& g, const Vec3& p_world);

std::vector<std::array<Vec3, 4>> marker_corners_of(const WorldGeometry& g,
                                                   const MarkerSpec& markers);
std::vector<Triangle> build_mesh(const WorldGeometry& g);
double albedo_at(uint32_t seed, const Vec3& p_world);

// Validation shared by the YAML loader and the World constructor; throws std::invalid_argument
// "<source>: key '<key>': <problem>".
void validate_spec_values(const WorldSpec& spec, const std::string& source);
void validate_geometry(const WorldSpec& spec, const WorldGeometry& g, const std::string& source);
[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& what);
// A marker id against its dictionary, on the id as written (the reader calls it before narrowing
// to int, so 4294967299 is not read as 3); an unknown dictionary is refused first.
void check_marker_id(long long id, const std::string& dictionary, const std::string& source);

}  // namespace tunnelfly::sim::detail
