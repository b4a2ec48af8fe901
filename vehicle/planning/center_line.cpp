#include "vehicle/planning/center_line.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/math/plane_fit.h"
#include "common/params/param_table.h"
#include "vehicle/planning/center_line_geometry.h"

namespace tunnelfly::planning {

using namespace center_line_detail;

namespace {

using C = CenterLineConfig;

const std::vector<ParamField<C>>& table() {
  static const std::vector<ParamField<C>> fields = {
      {&C::step_length_m, nullptr, "step_length", 0.01, 0.5, "m",
       "Search step S between centre-line waypoints; 0.05 m (about one map voxel) in the authors' "
       "follow-up system."},
      {&C::plan_range_m, nullptr, "plan_range", 0.2, 5.0, "m",
       "Plan range R_p: the search stops after this much centre line; 1.8-2.0 m in the follow-up "
       "system, inside its ~3 m local EDF box."},
      {&C::ascent_min_step_m, nullptr, "ascent_min_step", 1e-5, 0.01, "m",
       "Gradient ascent stops once its halved step falls below this (~4e-4 m in the follow-up "
       "system): far below the voxel, so the centre is as good as the map allows."},
      {nullptr, &C::ascent_max_iterations, "ascent_max_iterations", 5, 1000, "1",
       "Safety cap on ascent iterations; a 0.3 m offset needs ~6 accepted steps plus ~7 halvings."},
      {nullptr, &C::min_samples, "min_samples", 8, 256, "1",
       "Sphere samples per waypoint, drawn 8 (one per octant) per round: 8 is the paper, >= 32 the "
       "follow-up system, which averages out map noise in the plane fit."},
      {&C::sphere_margin_m, nullptr, "sphere_margin", 0.0, 0.25, "m",
       "The samples descend on a sphere of radius EDF(p) + this. A voxel map's EDF measures to "
       "occupied voxel centres and its trilinear interpolant is flat near a square tunnel's "
       "centre, "
       "so EDF(p) reads up to a voxel short of the walls and a sphere of exactly EDF(p) reaches "
       "only "
       "the nearest wall; half a voxel brings the others within descent_tolerance (exact fields "
       "only see the contact ring split into two rings about the cross-section)."},
      {&C::descent_tolerance_m, nullptr, "descent_tolerance", 1e-4, 0.25, "m",
       "A descended sample counts as touching a wall when its EDF ends below this: one voxel, the "
       "resolution of the map's surface (its walls sit up to a voxel off the true surface)."},
      {&C::descent_min_step_m, nullptr, "descent_min_step", 1e-5, 0.01, "m",
       "On-sphere descent stops once its halved step falls below this, like the ascent (4e-4 m)."},
      {nullptr, &C::descent_max_steps, "descent_max_steps", 1, 200, "1",
       "Cap on descent steps per sample: an octant sample travels at most ~55 deg of arc to the "
       "contact circle, ~6 voxel steps plus ~7 halvings."},
      {&C::min_plane_conditioning, nullptr, "min_plane_conditioning", 0.0, 1.0, "1",
       "The descended points count as collinear (the plane normal is not trusted) when, projected "
       "on the plane normal to the travel direction, their smaller/larger spread is below this: "
       "a ring or four walls give ~1, three walls (one side of a bend not yet seen) 0.2-0.4, two "
       "opposite walls (a slot, or floor and ceiling nearer than the quantised side walls) ~0. "
       "0.45 sends three walls to the wall-normal axis: their plane tilts 5-15 deg on the map."},
      {&C::min_wall_normal_spread, nullptr, "min_wall_normal_spread", 0.0, 0.5, "1",
       "Contacts that span no cross-section (conditioning below min_plane_conditioning) still "
       "give the axis as the direction most perpendicular to the wall normals at them (the EDF "
       "gradient 0.05 m inside the sphere), when the second eigenvalue of the normals' mean "
       "outer product exceeds this: floor + ceiling + one side wall give ~0.3, floor + ceiling "
       "alone ~0. Three walls are the rule just past a bend, where the inner wall is hidden."},
      {&C::min_valid_sample_fraction, nullptr, "min_valid_sample_fraction", 0.1, 1.0, "1",
       "Fraction of the samples that must reach a wall for the plane fit to be trusted; 0.5 keeps "
       "the rear half-sphere enough near a frontier."},
      {&C::direction_blend_new, nullptr, "direction_blend_new", 0.0, 1.0, "1",
       "Weight of the fitted normal in the new direction (rest: previous direction); 0.85 in the "
       "follow-up system, damping sampling noise."},
      {&C::max_normal_ambiguity, nullptr, "max_normal_ambiguity", 0.5, 1.0, "1",
       "Degenerate when the smallest/middle singular values of the fit exceed this: no direction "
       "stands out (a tube's contact ring gives ~0, free descent in a pipe ~0.82)."},
      {&C::max_turn_per_step_rad, nullptr, "max_turn_per_step", 0.01, 1.57, "rad",
       "Degenerate when the fitted normal turns more than this from the previous direction in one "
       "step: 0.35 rad per 0.05 m is a bend radius of 0.14 m, sharper than any flyable tunnel."},
      {&C::min_collinear_spread_m, nullptr, "min_collinear_spread", 0.0, 1.0, "m",
       "Descended points that are collinear (only two opposite walls touched) still fix the "
       "direction to the plane normal to their line, resolved by the last step's direction, when "
       "they lie at least this far apart (one voxel); closer points are a cluster that fixes "
       "nothing."},
      {nullptr, &C::max_consecutive_fallbacks, "max_consecutive_fallbacks", 0, 40, "1",
       "Steps in a row whose direction needed a fallback (collinear fit resolved by the last "
       "step's direction; that direction kept for a clustered, ambiguous or sharply turning fit "
       "or too few wall samples) before the search stops degenerate: 4 steps = 0.2 m, two voxels "
       "of rough map bridged, never a whole slot or open space. The last step's direction is its "
       "chord, re-centred by the ascent, so it follows a bend the fits cannot see."},
      {&C::exit_margin_m, nullptr, "exit_margin", 0.0, 0.5, "m",
       "Exit when EDF(p) > D/2 + this: 1.5 voxels, above the voxel map's distance error inside "
       "a tunnel (walls quantised to voxel centres on both sides: up to ~0.045 m measured in "
       "generated 0.61-0.65 m tunnels' bends, which half a voxel read as exits). At a real exit "
       "the EDF on the axis passes it ~0.22 m past the end of a 0.6 m tube."},
      {&C::min_start_speed_mps, nullptr, "min_start_speed", 1e-4, 1.0, "m/s",
       "Below this start speed V has no reliable direction and the search reports degenerate."},
      {nullptr, &C::spline_degree, "spline_degree", 3, 7, "1",
       "Degree of the centre-line B-spline; 3 (cubic) as in Fast-Planner, the paper's base."},
      {nullptr, &C::seed, "seed", 0, 2147483647, "1",
       "Seed of the sphere sampler's random rotations (std::mt19937_64): same seed, same line."},
  };
  return fields;
}

}  // namespace

void declare_params(ParamSet& params, CenterLineConfig& config, const std::string& prefix) {
  declare_fields(params, config, prefix, table());
}

void validate(const CenterLineConfig& config, const std::string& prefix) {
  validate_fields(config, prefix, table());
  // Not a parameter: the map's voxel size (mapping.map.resolution_m), wired by the app.
  if (!(config.voxel_size_m >= 0.005 && config.voxel_size_m <= 0.5)) {
    throw std::invalid_argument(prefix + ".voxel_size_m = " + std::to_string(config.voxel_size_m) +
                                " outside [0.005, 0.5] m (the map's voxel size)");
  }
}

const char* to_string(CenterLineStop stop) {
  switch (stop) {
    case CenterLineStop::kExitReached:
      return "exit_reached";
    case CenterLineStop::kRangeReached:
      return "range_reached";
    case CenterLineStop::kMapFrontier:
      return "map_frontier";
    case CenterLineStop::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

CenterLineExtractor::CenterLineExtractor(const CenterLineConfig& config)
    : config_(config), rng_(static_cast<std::uint64_t>(config.seed)) {
  validate(config_);
}

CenterLineExtractor::Ascent CenterLineExtractor::gradient_ascend(
    const Vec3& p_world, const Vec3& dir, const mapping::DistanceField& field) const {
  const mapping::FieldSample start = field.sample(p_world);
  Ascent out{p_world, 0.0, start.known};
  if (!out.known) return out;
  out.distance_m = start.distance_m;
  Vec3 g = start.gradient;  // at out.p_world
  double step = config_.voxel_size_m;
  for (int it = 0; it < config_.ascent_max_iterations && step >= config_.ascent_min_step_m; ++it) {
    const Vec3 g_plane = g - g.dot(dir) * dir;  // stay in the plane normal to the travel direction
    const double norm = g_plane.norm();
    if (norm < 1e-9) break;  // a ridge or flat field: no direction left to climb
    const Vec3 candidate = out.p_world + (step / norm) * g_plane;
    const mapping::FieldSample at = field.sample(candidate);
    if (at.known) {
      const double d = at.distance_m;
      // Climbing toward unobserved space only chases a distance the unseen wall would cut short.
      if (!field.is_known(candidate + (d / norm) * g_plane)) break;
      if (d > out.distance_m) {
        out.p_world = candidate;
        out.distance_m = d;
        g = at.gradient;
        continue;
      }
    }
    step *= 0.5;  // overshot the ridge (or left the map): retry closer
  }
  return out;
}

std::vector<Vec3> CenterLineExtractor::sphere_random_sample(const Vec3& p_world, const Vec3& dir,
                                                            double radius) {
  Vec3 e1, e2;
  complete_frame(dir, &e1, &e2);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  const double c = 1.0 / std::sqrt(3.0);  // octant diagonal (+-1, +-1, +-1) / sqrt(3)
  std::vector<Vec3> points;
  points.reserve(static_cast<size_t>(config_.min_samples) + 7);
  while (static_cast<int>(points.size()) < config_.min_samples) {
    const double theta = angle(rng_);
    // Rotate the octant frame about dir: lateral axes at theta and theta + 90 deg.
    const Vec3 a1 = std::cos(theta) * e1 + std::sin(theta) * e2;
    const Vec3 a2 = -std::sin(theta) * e1 + std::cos(theta) * e2;
    for (int octant = 0; octant < 8; ++octant) {
      const double s0 = (octant & 1) ? 1.0 : -1.0;
      const double s1 = (octant & 2) ? 1.0 : -1.0;
      const double s2 = (octant & 4) ? 1.0 : -1.0;
      points.push_back(p_world + radius * c * (s0 * dir + s1 * a1 + s2 * a2));
    }
  }
  return points;
}

CenterLineExtractor::Descent CenterLineExtractor::sphere_gradient_descend(
    Vec3* p_world, const Vec3& center_world, double radius,
    const mapping::DistanceField& field) const {
  Vec3& q = *p_world;
  const mapping::FieldSample start = field.sample(q);
  if (!start.known) return Descent::kUnknownSpace;
  double d = start.distance_m;
  Vec3 g = start.gradient;                                // at q
  double step = std::max(d, config_.descent_min_step_m);  // the wall is at least d away
  for (int it = 0; it < config_.descent_max_steps && step >= config_.descent_min_step_m; ++it) {
    if (d <= config_.descent_min_step_m) break;  // touching the wall: as close as it gets
    const Vec3 normal = (q - center_world) / radius;
    const Vec3 g_tangent = g - g.dot(normal) * normal;  // descent direction along the sphere
    const double norm = g_tangent.norm();
    if (norm < 1e-9) break;  // a minimum of the EDF on the sphere
    const Vec3 moved = q - (step / norm) * g_tangent;
    const Vec3 candidate = center_world + radius * (moved - center_world).normalized();
    const mapping::FieldSample at = field.sample(candidate);
    if (at.known && at.distance_m < d) {
      q = candidate;
      d = at.distance_m;
      g = at.gradient;
      continue;
    }
    step *= 0.5;
  }
  if (d <= config_.descent_tolerance_m) return Descent::kOnSurface;
  return g.norm() < 1e-6 ? Descent::kFlatField : Descent::kStepCap;
}

CenterLineExtractor::StepResult CenterLineExtractor::next_direction(
    const Vec3& p_world, const Vec3& dir, const Vec3& fallback_dir, double edf,
    const Vec3& p_line_start, const mapping::DistanceField& field) {
  StepResult r;
  const double radius = edf + config_.sphere_margin_m;
  std::vector<Vec3> points = sphere_random_sample(p_world, dir, radius);
  r.samples = static_cast<int>(points.size());
  std::vector<Vec3> on_wall;
  on_wall.reserve(points.size());
  int unknown = 0, behind = 0;
  for (Vec3& q : points) {
    // Samples starting behind the line's start probe space already passed: near the entrance it
    // lies outside the tube, where no wall is in reach. They count only if they find a wall.
    const bool starts_behind = (q - p_line_start).dot(dir) < 0.0;
    const Descent outcome = sphere_gradient_descend(&q, p_world, radius, field);
    if (outcome == Descent::kOnSurface) {
      on_wall.push_back(q);
    } else if (starts_behind) {
      ++behind;
    } else if (outcome == Descent::kUnknownSpace) {
      ++unknown;
    }
  }
  const int considered = r.samples - behind;
  const int needed =
      std::max(3, static_cast<int>(std::ceil(config_.min_valid_sample_fraction * considered)));
  if (static_cast<int>(on_wall.size()) < needed) {
    std::ostringstream os;
    os << on_wall.size() << " of " << considered << " sphere samples reached a wall (" << unknown
       << " in unknown space";
    if (behind > 0) os << ", " << behind << " more behind the start ignored";
    os << "), need " << needed;
    r.detail = os.str();
    if (unknown > 0) {
      r.stop = CenterLineStop::kMapFrontier;
      return r;
    }
    // A patch of rough or missing wall: carry on along the previous direction (bounded by
    // max_consecutive_fallbacks), so a gap of a voxel or two does not end the line.
    r.ok = true;
    r.dir = fallback_dir;
    r.fallback = "too few wall samples, last step's direction kept";
    r.walls_lost = true;
    return r;
  }
  fitted_direction(on_wall, p_world, radius, dir, fallback_dir, field, &r);
  return r;
}

namespace {

// How well the contacts surround the line in the cross-section: the in-plane conditioning of their
// projection on the plane normal to dir (1: a ring or four walls, 0: two opposite walls). Strips
// along the tunnel on two opposite walls span a plane too, but one containing dir, whose normal is
// meaningless; projected they collapse to two clusters. Three walls (one side not seen yet) give
// 0.2-0.4, whose plane normal is off by 5-15 deg on the voxel map: below the default threshold, so
// those go to axis_from_wall_normals().
double cross_section_conditioning(const std::vector<Vec3>& points, const Vec3& dir) {
  std::vector<Vec3> projected;
  projected.reserve(points.size());
  for (const Vec3& q : points) projected.push_back(q - q.dot(dir) * dir);
  return fit_plane(projected).conditioning;
}

}  // namespace

void CenterLineExtractor::fitted_direction(const std::vector<Vec3>& on_wall,
                                           const Vec3& center_world, double radius, const Vec3& dir,
                                           const Vec3& fallback_dir,
                                           const mapping::DistanceField& field,
                                           StepResult* r) const {
  const PlaneFit fit = fit_plane(on_wall);
  const double conditioning = fit.ok ? cross_section_conditioning(on_wall, dir) : 0.0;
  if (conditioning < config_.min_plane_conditioning) {
    if (wall_normal_direction(on_wall, center_world, radius, dir, field, r,
                              "contacts span no cross-section, axis from the wall normals")) {
      return;
    }
    collinear_direction(on_wall, dir, fallback_dir, conditioning, r);
    return;
  }
  r->ok = true;
  const double ambiguity = fit.singular_values[2] / fit.singular_values[1];
  if (ambiguity > config_.max_normal_ambiguity) {
    r->dir = fallback_dir;
    r->fallback = "ambiguous plane normal, last step's direction kept";
    r->detail = describe("plane fit normal ill-defined: singular value ratio", ambiguity,
                         "> max_normal_ambiguity " + std::to_string(config_.max_normal_ambiguity));
    return;
  }
  const Vec3 normal = oriented_like(fit.normal, dir);
  const double turn = angle_between(normal, dir);
  if (turn > config_.max_turn_per_step_rad) {
    // Not the wall-normal axis here: tried, it fixed two contact flights in replay but on the
    // 300-world population it declared five exits in mid-tunnel (a wrong axis in a bend puts the
    // exit ring along the tube, where it is free). docs/robustness.md.
    r->dir = fallback_dir;
    r->fallback = "sharp turn rejected, last step's direction kept";
    r->detail =
        describe("fitted direction turns", turn,
                 "rad > max_turn_per_step " + std::to_string(config_.max_turn_per_step_rad));
    return;
  }
  r->dir = blended(normal, dir);
}

std::optional<Vec3> CenterLineExtractor::axis_from_wall_normals(const std::vector<Vec3>& on_wall,
                                                                const Vec3& center_world,
                                                                double radius,
                                                                const mapping::DistanceField& field,
                                                                double* spread) const {
  // Normals are read a little inside the sphere, off the voxel surface, where the EDF gradient
  // is defined (on the surface it vanishes).
  const double inset = std::min(config_.voxel_size_m, 0.5 * radius);
  Mat3 scatter = Mat3::Zero();
  int n = 0;
  for (const Vec3& q : on_wall) {
    const Vec3 p = q + inset * (center_world - q).normalized();
    if (!field.is_known(p)) continue;
    const Vec3 g = field.gradient(p);
    if (g.norm() < 0.5) continue;  // on a ridge between walls: no single normal
    const Vec3 normal = g.normalized();
    scatter += normal * normal.transpose();
    ++n;
  }
  if (n < 3) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter / static_cast<double>(n));  // ascending
  if (spread != nullptr) *spread = eig.eigenvalues()(1);
  if (eig.eigenvalues()(1) < config_.min_wall_normal_spread) return std::nullopt;
  return Vec3(eig.eigenvectors().col(0));
}

bool CenterLineExtractor::wall_normal_direction(const std::vector<Vec3>& on_wall,
                                                const Vec3& center_world, double radius,
                                                const Vec3& dir,
                                                const mapping::DistanceField& field, StepResult* r,
                                                const char* note) const {
  double spread = 0.0;
  const std::optional<Vec3> found =
      axis_from_wall_normals(on_wall, center_world, radius, field, &spread);
  if (!found) return false;
  const Vec3 axis = oriented_like(*found, dir);
  if (angle_between(axis, dir) > config_.max_turn_per_step_rad) return false;
  r->ok = true;
  r->dir = blended(axis, dir);
  r->note = note;
  r->detail =
      describe("second eigenvalue of the wall normals", spread,
               ">= min_wall_normal_spread " + std::to_string(config_.min_wall_normal_spread));
  return true;
}

void CenterLineExtractor::collinear_direction(const std::vector<Vec3>& on_wall, const Vec3& dir,
                                              const Vec3& fallback_dir, double conditioning,
                                              StepResult* r) const {
  // The sphere touched only two opposite walls (or one): the points lie on a line L across the
  // tunnel. The tunnel runs in the plane normal to L; take the direction in it closest to the
  // previous one, n = normalize(dir - (dir . L) L).
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : on_wall) centroid += q;
  centroid /= static_cast<double>(on_wall.size());
  Mat3 scatter = Mat3::Zero();
  for (const Vec3& q : on_wall) scatter += (q - centroid) * (q - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  const Vec3 line = eig.eigenvectors().col(2);
  const double spread = 2.0 * std::sqrt(eig.eigenvalues()(2) / on_wall.size());  // ~2 sigma
  const std::string why =
      describe("descended points nearly collinear, cross-section conditioning", conditioning,
               "< min_plane_conditioning " + std::to_string(config_.min_plane_conditioning));
  r->ok = true;
  if (spread < config_.min_collinear_spread_m) {
    r->dir = fallback_dir;
    r->fallback = "descended points clustered, last step's direction kept";
    r->detail =
        describe(why + "; spread", spread,
                 "m < min_collinear_spread " + std::to_string(config_.min_collinear_spread_m));
    return;
  }
  if ((dir - dir.dot(line) * line).norm() < std::sin(config_.max_turn_per_step_rad)) {
    r->ok = false;  // the line of contacts runs along the travel direction: nothing to resolve
    r->detail = "plane fit ill-defined: " + why + ", and their line is the travel direction";
    return;
  }
  const Vec3 projected = fallback_dir - fallback_dir.dot(line) * line;
  r->dir = projected.norm() > 1e-6 ? Vec3(projected.normalized()) : dir;
  r->fallback = "collinear fit resolved with the last step's direction";
  r->detail = why;
}

Vec3 CenterLineExtractor::step_direction(const std::vector<Vec3>& waypoints,
                                         const Vec3& dir) const {
  // The ascent re-centred the end of the last step in the cross-section, so in a bend its chord
  // has turned with the tunnel even when the previous direction had not. The first step starts
  // at P, which need not be centred: its chord is mostly that offset, so it is not used.
  if (waypoints.size() < 3) return dir;
  const Vec3 chord = waypoints.back() - waypoints[waypoints.size() - 2];
  if (chord.norm() < 0.5 * config_.step_length_m) return dir;
  const Vec3 c = chord.normalized();
  if (angle_between(c, dir) > config_.max_turn_per_step_rad) return dir;
  return blended(c, dir);
}

Vec3 CenterLineExtractor::blended(const Vec3& found, const Vec3& dir) const {
  const double blend = config_.direction_blend_new;
  return (blend * found + (1.0 - blend) * dir).normalized();
}

}  // namespace tunnelfly::planning
