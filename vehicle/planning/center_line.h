#pragma once
// Tunnel centre-line extraction, Algorithm 1 of the paper (Sec. III-B-1): from the start point P
// and start velocity V of the executing trajectory, step S along the tunnel, re-centre each step by
// gradient ascent of the EDF in the plane normal to the travel direction, and turn the direction to
// the normal of a plane fitted to points pushed from the maximal inscribed sphere onto the walls.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/math/bspline.h"
#include "common/math/types.h"
#include "common/params/param_set.h"
#include "vehicle/mapping/distance_field.h"

namespace tunnelfly::planning {

struct CenterLineConfig {
  double step_length_m = 0.05;  // S
  double plan_range_m = 1.9;    // R_p
  // The map's voxel size, the first ascent step (one voxel, as in the follow-up system). Not a
  // parameter of its own: whoever builds the planner sets it from the map it plans on (the app:
  // mapping.map.resolution_m).
  double voxel_size_m = 0.05;
  double ascent_min_step_m = 4e-4;  // ascent stops when its step halves below this
  int ascent_max_iterations = 100;
  int min_samples = 32;               // sphere samples drawn, 8 (one per octant) per round
  double sphere_margin_m = 0.025;     // sphere radius = EDF(p) + this
  double descent_tolerance_m = 0.05;  // a descended sample counts as on the wall below this EDF
  double descent_min_step_m = 4e-4;   // on-sphere descent stops when its step halves below this
  int descent_max_steps = 40;
  double min_plane_conditioning = 0.45;  // in-plane spread of the fit (0 = collinear points)
  double min_wall_normal_spread = 0.15;  // second eigenvalue of the contacts' wall-normal scatter
  double min_valid_sample_fraction = 0.5;
  double direction_blend_new = 0.85;   // dir <- blend * fitted + (1 - blend) * previous
  double max_normal_ambiguity = 0.95;  // smallest / middle singular value of the fit
  double max_turn_per_step_rad = 0.35;
  double min_collinear_spread_m = 0.05;  // a collinear fit needs its points this far apart
  int max_consecutive_fallbacks = 4;     // steps in a row on the previous direction, then stop
  double exit_margin_m = 0.075;          // exit when EDF(p) > D / 2 + margin
  double min_start_speed_mps = 0.05;     // below this V gives no direction
  int spline_degree = 3;
  int seed = 1;  // of the sampler's std::mt19937_64
};

// Declares every field under `prefix` (default "planning.center_line").
void declare_params(ParamSet& params, CenterLineConfig& config,
                    const std::string& prefix = "planning.center_line");
// Throws std::invalid_argument naming the key, value and range of an out-of-range field.
void validate(const CenterLineConfig& config, const std::string& prefix = "planning.center_line");

enum class CenterLineStop {
  kExitReached,   // EDF(p) > D / 2, or no sample finds a wall for max_consecutive_fallbacks + 1
                  // steps while EDF(p) grows: the walls fell away, the tunnel ends here
  kRangeReached,  // plan distance d_p > R_p
  kMapFrontier,   // the search (or too many of its samples) reached unobserved space
  kDegenerate,    // no usable direction: too few samples on walls, ill-defined plane, sharp turn
};
const char* to_string(CenterLineStop stop);

struct CenterLineInput {
  Vec3 p_start_world = Vec3::Zero();  // P [m]
  Vec3 v_start_world = Vec3::Zero();  // V [m/s]; its direction starts the search
  double tunnel_dimension_m = 0.6;    // D [m]
  double v_des_mps = 1.0;             // desired speed [m/s]: the spline's knot span is S / v_des
  double plan_range_m = 0.0;          // R_p [m]; <= 0: the config's plan_range
  // Direction the search starts along when V is too slow to give one (a replan from a hover):
  // the direction the vehicle was travelling. Unit or zero (zero: no hint, degenerate as before).
  Vec3 dir_hint_world = Vec3::Zero();
};

struct CenterLine {
  std::vector<Vec3> waypoints_world;  // W; [0] is P itself, then one point per step
  std::vector<double> distance_m;     // EDF at each waypoint (radius of its inscribed sphere)
  std::vector<Vec3> direction_world;  // travel direction leaving each waypoint (unit; the arrows)
  CenterLineStop stop = CenterLineStop::kDegenerate;
  std::string detail;  // why the search stopped, with the numbers
  // Steps that succeeded by a fallback (e.g. a collinear fit resolved with the last step's
  // direction) or by the wall-normal axis instead of the plane fit, by kind with counts; empty
  // when every step was a plane fit.
  std::string notes;
  int fallback_steps = 0;  // steps whose direction came from a fallback (see notes)
  double length_m = 0.0;   // polyline length of W (the plan distance d_p)
  Vec3 end_direction_world = Vec3::UnitX();  // direction_world.back(), V's direction if empty
  int samples_drawn = 0;                     // total sphere samples, for timing and diagnostics
  // Waypoint i at t = i * S / v_des (one waypoint per knot); empty for fewer than 2 waypoints.
  std::optional<UniformBSpline> spline;
};

class CenterLineExtractor {
 public:
  // Validates the config (std::invalid_argument) and seeds the sampler.
  explicit CenterLineExtractor(const CenterLineConfig& config);

  // Algorithm 1. Bad input (non-finite point, D <= 0, v_des <= 0) throws std::invalid_argument;
  // everything the map can cause is reported in the returned stop reason.
  CenterLine extract(const CenterLineInput& input, const mapping::DistanceField& field);

  // The steps, public for tests.
  struct Ascent {
    Vec3 p_world = Vec3::Zero();
    double distance_m = 0.0;
    bool known = true;  // false: the start of the ascent lies in unobserved space
  };
  // Gradient ascent of the EDF restricted to the plane through p normal to dir (unit).
  Ascent gradient_ascend(const Vec3& p_world, const Vec3& dir,
                         const mapping::DistanceField& field) const;
  // Points on the sphere of `radius` around p: rounds of one sample per octant of a frame aligned
  // with dir, each round rotated about dir by a random angle, until >= min_samples points.
  std::vector<Vec3> sphere_random_sample(const Vec3& p_world, const Vec3& dir, double radius);
  enum class Descent { kOnSurface, kUnknownSpace, kFlatField, kStepCap };
  // Moves a sample of the sphere (centre, radius) down the EDF along the sphere (projected
  // gradient, step halved on failure, as the ascent) to where the sphere touches the walls;
  // *p_world is updated in place. Samples gather on the contact set of the inscribed sphere, which
  // is the tunnel's cross-section, so its plane's normal is the tunnel direction (a free descent to
  // the nearest wall instead lags ~0.5 rad in a 1.5 m-radius circular bend). kOnSurface when it
  // ends within descent_tolerance of a wall.
  Descent sphere_gradient_descend(Vec3* p_world, const Vec3& center_world, double radius,
                                  const mapping::DistanceField& field) const;

  // The tunnel axis as the direction most perpendicular to the wall normals at the contacts
  // on_wall of the sphere (center, radius): walls run along a tunnel. Used when the contacts span
  // no cross-section (one side wall unseen, or floor and ceiling only). Unit, sign arbitrary;
  // empty when the normals do not span two directions (min_wall_normal_spread), so the axis is
  // not unique. *spread (optional) receives that second eigenvalue.
  std::optional<Vec3> axis_from_wall_normals(const std::vector<Vec3>& on_wall,
                                             const Vec3& center_world, double radius,
                                             const mapping::DistanceField& field,
                                             double* spread = nullptr) const;

  const CenterLineConfig& config() const { return config_; }

 private:
  // One step's outcome (next_direction).
  struct StepResult {
    bool ok = false;
    CenterLineStop stop = CenterLineStop::kDegenerate;
    std::string detail;  // why there is no direction (ok false) or why a fallback was needed
    Vec3 dir = Vec3::UnitX();
    int samples = 0;
    // Set when the direction did not come from a clean plane fit: the kind of fallback.
    std::string fallback;
    bool walls_lost = false;  // the fallback was for too few samples reaching any wall
    std::string note;         // a clean step found by other means than the plane fit
  };
  // One extraction's state, and how it ended (center_line_walk.cpp).
  struct Walk;
  struct Ending {
    CenterLineStop stop;
    std::string detail;
  };
  // The start waypoint and direction; an ending when the line cannot start.
  std::optional<Ending> start_walk(Walk* w) const;
  // One waypoint further along the tunnel; an ending when the line stops there.
  std::optional<Ending> walk_step(Walk* w);
  // Counts a step's fallback; ends the line after too many in a row (the walls fell away: the
  // exit; or never found again: degenerate, the borrowed waypoints dropped).
  std::optional<Ending> count_fallback(Walk* w, const StepResult& turn) const;
  CenterLine finish(Walk* w, Ending ending) const;
  // True (with the reason) when part of the inscribed sphere of `at` (its cross-section ring at
  // half its radius) is unobserved: the EDF there overestimates the distance to the walls.
  bool sees_unobserved_space(const Ascent& at, const Vec3& dir, const mapping::DistanceField& field,
                             std::string* why) const;
  // True when the ring a voxel beyond D/2 around p (normal to dir), where the tube's wall would
  // be, is observed and free: p is past the tunnel's end.
  bool outside_the_walls(const Vec3& p_world, const Vec3& dir, double tunnel_dimension_m,
                         const mapping::DistanceField& field) const;
  // From *p, where EDF > D/2 + margin: the exit when outside_the_walls(); otherwise straight steps
  // along dir through known space (appended to *line) until it is or the opening has lasted D
  // (kExitReached), the space ahead is unobserved (kMapFrontier) or the range ends. Empty when the
  // EDF falls back (a wide spot, or a hole in the map's wall): *p is then the first point with
  // walls again, to carry on from.
  std::optional<CenterLineStop> follow_opening(Ascent* p, const Vec3& dir,
                                               double tunnel_dimension_m, double plan_range_m,
                                               const mapping::DistanceField& field,
                                               CenterLine* line, std::string* detail) const;
  // Sample, descend and fit at waypoint p (the line started at p_line_start): the next travel
  // direction, how it was found, or why there is none. fallback_dir (unit) is the direction a
  // step takes when the contacts do not define the cross-section: the last re-centred step.
  StepResult next_direction(const Vec3& p_world, const Vec3& dir, const Vec3& fallback_dir,
                            double edf, const Vec3& p_line_start,
                            const mapping::DistanceField& field);
  void fitted_direction(const std::vector<Vec3>& on_wall, const Vec3& center_world, double radius,
                        const Vec3& dir, const Vec3& fallback_dir,
                        const mapping::DistanceField& field, StepResult* r) const;
  // axis_from_wall_normals() as the step's direction (oriented, blended, turn-checked); true
  // and r filled when it gives one.
  bool wall_normal_direction(const std::vector<Vec3>& on_wall, const Vec3& center_world,
                             double radius, const Vec3& dir, const mapping::DistanceField& field,
                             StepResult* r, const char* note) const;
  void collinear_direction(const std::vector<Vec3>& on_wall, const Vec3& dir,
                           const Vec3& fallback_dir, double conditioning, StepResult* r) const;
  // The direction of the step that ended at the last of `waypoints` (its chord, re-centred by the
  // ascent), blended with dir like a fit; dir itself for the first step, a short chord or one that
  // turns too sharply.
  Vec3 step_direction(const std::vector<Vec3>& waypoints, const Vec3& dir) const;
  // The new direction from a found one (fit normal, wall-normal axis, chord): direction_blend_new
  // of it, the rest the previous direction, normalised.
  Vec3 blended(const Vec3& found, const Vec3& dir) const;

  CenterLineConfig config_;
  std::mt19937_64 rng_;
};

}  // namespace tunnelfly::planning
