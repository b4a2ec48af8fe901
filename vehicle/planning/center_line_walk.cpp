// Algorithm 1's walk along the tunnel: from the start point, one re-centred waypoint per step (the
// step itself, sampling, descent and fit, is center_line.cpp), through openings that are wide
// spots, until the exit, the map's frontier, the plan range or a step without a direction.
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vehicle/planning/center_line.h"
#include "vehicle/planning/center_line_geometry.h"

namespace tunnelfly::planning {

using namespace center_line_detail;

namespace {

// Fallback (and wall-normal) steps of one line, by kind, with the first occurrence's numbers.
class FallbackNotes {
 public:
  void add(const std::string& kind, const std::string& detail, size_t waypoint) {
    auto [it, inserted] = kinds_.try_emplace(kind, Entry{0, waypoint, detail});
    ++it->second.count;
  }
  std::string str() const {
    std::ostringstream os;
    for (const auto& [kind, e] : kinds_) {
      if (os.tellp() > 0) os << "; ";
      os << kind << " x" << e.count << " (first at waypoint " << e.first_waypoint << ": "
         << e.detail << ")";
    }
    return os.str();
  }

 private:
  struct Entry {
    int count;
    size_t first_waypoint;
    std::string detail;
  };
  std::map<std::string, Entry> kinds_;
};

void check_input(const CenterLineInput& input) {
  if (!input.p_start_world.allFinite() || !input.v_start_world.allFinite() ||
      !input.dir_hint_world.allFinite()) {
    throw std::invalid_argument(
        "CenterLineExtractor: p_start_world / v_start_world / dir_hint_world not finite");
  }
  if (!std::isfinite(input.plan_range_m)) {
    throw std::invalid_argument("CenterLineExtractor: plan_range_m not finite");
  }
  if (!(input.tunnel_dimension_m > 0.0) || !std::isfinite(input.tunnel_dimension_m)) {
    throw std::invalid_argument(describe("CenterLineExtractor: tunnel_dimension_m",
                                         input.tunnel_dimension_m, "must be > 0"));
  }
  if (!(input.v_des_mps > 0.0) || !std::isfinite(input.v_des_mps)) {
    throw std::invalid_argument(
        describe("CenterLineExtractor: v_des_mps", input.v_des_mps, "must be > 0"));
  }
}

}  // namespace

bool CenterLineExtractor::sees_unobserved_space(const Ascent& at, const Vec3& dir,
                                                const mapping::DistanceField& field,
                                                std::string* why) const {
  // The EDF is the distance to observed walls only. Where part of a waypoint's inscribed sphere
  // is unobserved (the inner wall just past a bend the camera has not looked into, the far end
  // of a map that stopped updating) the wall may be right there: the EDF there is too large, its
  // ridge leans toward the unseen side and a line built on it runs into that wall (measured:
  // waypoints 0.1-0.2 m off the axis of a 0.6 m tube). Such a point is the map's frontier.
  // Half the EDF: mid-way to the walls, where every ray to them passes. Nearer the walls small
  // unobserved pockets are normal (grazing rays, corners) and say nothing about a missing wall:
  // a ring one voxel inside the EDF found one somewhere in 14 of 164 worlds, each then STUCK.
  const double radius = 0.5 * at.distance_m;
  if (radius < config_.voxel_size_m) return false;  // against a wall: the sphere is all but empty
  const int unknown = unknown_on_ring(at.p_world, dir, radius, field);
  if (unknown == 0) return false;
  *why = std::to_string(unknown) + " of 8 points of the cross-section ring of radius " +
         std::to_string(radius) +
         " m (half the EDF) unobserved: the walls there are not "
         "mapped yet";
  return true;
}

bool CenterLineExtractor::outside_the_walls(const Vec3& p_world, const Vec3& dir,
                                            double tunnel_dimension_m,
                                            const mapping::DistanceField& field) const {
  // Where the tube's wall would be if it went on: a voxel beyond D/2 all round. Inside a tunnel
  // those points are wall or unseen behind it; only past a real exit are they observed and free.
  const double ring_m = 0.5 * tunnel_dimension_m + config_.voxel_size_m;
  return unknown_on_ring(p_world, dir, ring_m, field) == 0 &&
         min_distance_on_ring(p_world, dir, ring_m, field) >= 0.5 * config_.voxel_size_m;
}

std::optional<CenterLineStop> CenterLineExtractor::follow_opening(
    Ascent* p, const Vec3& dir, double tunnel_dimension_m, double plan_range_m,
    const mapping::DistanceField& field, CenterLine* line, std::string* detail) const {
  const double exit_distance = 0.5 * tunnel_dimension_m + config_.exit_margin_m;
  const double first_edf = p->distance_m;
  const Vec3 opening_start = p->p_world;
  for (;;) {
    if (outside_the_walls(p->p_world, dir, tunnel_dimension_m, field)) {
      *detail = describe("EDF", first_edf, "m > D/2 + margin " + std::to_string(exit_distance)) +
                ", and the ring where the walls would be is observed free: the exit";
      return CenterLineStop::kExitReached;
    }
    // Wider than the tunnel for a whole tunnel dimension along the way: no hole in a map's wall
    // is that long, so this is the open space past the end even where the camera has not seen
    // all round the wall ring (a climb's exit, the sky). Without this bound the line ran on
    // through the open at the plan range and the vehicle flew away (gen_31337_26).
    const double in_opening_m = (p->p_world - opening_start).norm();
    if (in_opening_m > tunnel_dimension_m) {
      *detail = describe("EDF", first_edf, "m > D/2 + margin " + std::to_string(exit_distance)) +
                " for " + std::to_string(in_opening_m) + " m > D: open space, the exit";
      return CenterLineStop::kExitReached;
    }
    const double length = line->length_m + (p->p_world - line->waypoints_world.back()).norm();
    if (length > plan_range_m) {
      *detail = describe("plan distance", length, "m > R_p before the exit was confirmed");
      return CenterLineStop::kRangeReached;
    }
    line->length_m = length;
    line->waypoints_world.push_back(p->p_world);
    line->distance_m.push_back(p->distance_m);
    line->direction_world.push_back(dir);
    p->p_world += config_.step_length_m * dir;
    if (!field.is_known(p->p_world)) {
      *detail = describe("EDF", first_edf, "m > D/2 + margin") +
                ", straight on through the opening until unobserved space";
      return CenterLineStop::kMapFrontier;
    }
    p->distance_m = field.distance(p->p_world);
    if (p->distance_m <= exit_distance) {
      *detail = describe("EDF", first_edf, "m > D/2 + margin, then back to") +
                std::to_string(p->distance_m) + " m within " +
                std::to_string(line->waypoints_world.size()) + " waypoints";
      return std::nullopt;
    }
  }
}

// One extraction's state: the line so far, the direction it travels, the next re-centred point.
struct CenterLineExtractor::Walk {
  Walk(const CenterLineInput& in, const mapping::DistanceField& f) : input(in), field(f) {}
  const CenterLineInput& input;
  const mapping::DistanceField& field;
  CenterLine line;
  FallbackNotes notes;
  Vec3 dir = Vec3::UnitX();
  Ascent next;
  double plan_range_m = 0.0;
  double exit_distance_m = 0.0;  // EDF beyond D/2 + margin: an opening (exit or wide spot)
  int consecutive_fallbacks = 0, walls_lost_run = 0;
};

CenterLine CenterLineExtractor::extract(const CenterLineInput& input,
                                        const mapping::DistanceField& field) {
  check_input(input);
  Walk w(input, field);
  if (std::optional<Ending> e = start_walk(&w)) return finish(&w, std::move(*e));
  // Enough steps for the range even if the ascent shortens some; a cap, never the normal exit.
  const int max_steps = static_cast<int>(std::ceil(4.0 * w.plan_range_m / config_.step_length_m));
  for (int step = 0; step < max_steps; ++step) {
    if (std::optional<Ending> e = walk_step(&w)) return finish(&w, std::move(*e));
  }
  return finish(&w, {CenterLineStop::kRangeReached, "step cap reached before the plan range"});
}

CenterLine CenterLineExtractor::finish(Walk* w, Ending ending) const {
  CenterLine& line = w->line;
  line.stop = ending.stop;
  line.detail = std::move(ending.detail);
  line.notes = w->notes.str();
  if (line.waypoints_world.size() >= 2) {
    line.spline = UniformBSpline::fit(
        config_.spline_degree, config_.step_length_m / w->input.v_des_mps, line.waypoints_world);
  }
  return std::move(line);
}

std::optional<CenterLineExtractor::Ending> CenterLineExtractor::start_walk(Walk* w) const {
  const CenterLineInput& input = w->input;
  CenterLine& line = w->line;
  const Vec3& p_start = input.p_start_world;
  const double speed = input.v_start_world.norm();
  if (!w->field.is_known(p_start)) {
    return Ending{CenterLineStop::kMapFrontier, "start point is in unknown space"};
  }
  line.waypoints_world.push_back(p_start);
  line.distance_m.push_back(w->field.distance(p_start));
  const bool has_hint = input.dir_hint_world.norm() > 0.5;
  // A hint is the way the vehicle was travelling: a start velocity against it (a stop's last
  // wobble) must not turn the search back the way it came.
  const bool from_velocity = speed >= config_.min_start_speed_mps &&
                             (!has_hint || input.v_start_world.dot(input.dir_hint_world) > 0.0);
  if (!from_velocity && !has_hint) {
    line.direction_world.push_back(speed > 0.0 ? Vec3(input.v_start_world / speed) : Vec3::UnitX());
    return Ending{CenterLineStop::kDegenerate,
                  describe("start speed", speed,
                           "m/s < min_start_speed " + std::to_string(config_.min_start_speed_mps))};
  }
  w->dir =
      from_velocity ? Vec3(input.v_start_world / speed) : Vec3(input.dir_hint_world.normalized());
  line.direction_world.push_back(w->dir);
  line.end_direction_world = w->dir;
  w->plan_range_m = input.plan_range_m > 0.0 ? input.plan_range_m : config_.plan_range_m;
  w->exit_distance_m = 0.5 * input.tunnel_dimension_m + config_.exit_margin_m;
  w->next = gradient_ascend(p_start + config_.step_length_m * w->dir, w->dir, w->field);
  return std::nullopt;
}

std::optional<CenterLineExtractor::Ending> CenterLineExtractor::walk_step(Walk* w) {
  const mapping::DistanceField& field = w->field;
  CenterLine& line = w->line;
  Ascent& next = w->next;
  const Ending unknown_ahead{CenterLineStop::kMapFrontier, "next step lies in unknown space"};
  if (!next.known) return unknown_ahead;
  if (next.distance_m > w->exit_distance_m) {
    std::string detail;
    const std::optional<CenterLineStop> stop = follow_opening(
        &next, w->dir, w->input.tunnel_dimension_m, w->plan_range_m, field, &line, &detail);
    if (stop) return Ending{*stop, detail};
    // Walls again: a wide spot (or a hole in the map's wall), not the exit; carry on.
    w->notes.add("wide spot passed straight", detail, line.waypoints_world.size() - 1);
    next = gradient_ascend(next.p_world, w->dir, field);
    if (!next.known) return unknown_ahead;
  }
  if (std::string why; sees_unobserved_space(next, w->dir, field, &why)) {
    return Ending{CenterLineStop::kMapFrontier, why};
  }
  const double length = line.length_m + (next.p_world - line.waypoints_world.back()).norm();
  if (length > w->plan_range_m) {
    return Ending{CenterLineStop::kRangeReached, describe("plan distance", length, "m > R_p")};
  }
  line.length_m = length;
  line.waypoints_world.push_back(next.p_world);
  line.distance_m.push_back(next.distance_m);
  line.direction_world.push_back(w->dir);  // replaced by the new one below when there is one
  const StepResult turn =
      next_direction(next.p_world, w->dir, step_direction(line.waypoints_world, w->dir),
                     next.distance_m, w->input.p_start_world, field);
  line.samples_drawn += turn.samples;
  if (!turn.ok) return Ending{turn.stop, turn.detail};
  if (std::optional<Ending> e = count_fallback(w, turn)) return e;
  w->dir = turn.dir;
  line.direction_world.back() = w->dir;
  line.end_direction_world = w->dir;
  next = gradient_ascend(next.p_world + config_.step_length_m * w->dir, w->dir, field);
  return std::nullopt;
}

std::optional<CenterLineExtractor::Ending> CenterLineExtractor::count_fallback(
    Walk* w, const StepResult& turn) const {
  CenterLine& line = w->line;
  const size_t waypoint = line.waypoints_world.size() - 1;
  if (turn.fallback.empty()) {
    w->consecutive_fallbacks = w->walls_lost_run = 0;
    if (!turn.note.empty()) w->notes.add(turn.note, turn.detail, waypoint);
    return std::nullopt;
  }
  ++line.fallback_steps;
  w->notes.add(turn.fallback, turn.detail, waypoint);
  w->walls_lost_run = turn.walls_lost ? w->walls_lost_run + 1 : 0;
  const int run = ++w->consecutive_fallbacks;
  if (run <= config_.max_consecutive_fallbacks) return std::nullopt;
  const double d_run_start = line.distance_m[line.distance_m.size() - static_cast<size_t>(run)];
  if (w->walls_lost_run == run && w->next.distance_m > d_run_start) {
    // No wall within reach for the whole run, none of it unobserved, and the inscribed sphere
    // growing: the walls fell away, the tunnel ends here (exit, not a failure).
    std::ostringstream os;
    os << "walls fell away: " << run
       << " steps in a row with too few samples reaching a wall (none in unknown space), EDF "
       << d_run_start << " -> " << w->next.distance_m << " m";
    return Ending{CenterLineStop::kExitReached, os.str()};
  }
  // The run never found the walls again: drop the waypoints it placed on borrowed directions, so
  // the line ends at the last one a fit (or the start) vouched for.
  const size_t keep = line.waypoints_world.size() - config_.max_consecutive_fallbacks;
  line.waypoints_world.resize(keep);
  line.distance_m.resize(keep);
  line.direction_world.resize(keep);
  line.end_direction_world = line.direction_world.back();
  line.length_m = polyline_length(line.waypoints_world);
  return Ending{CenterLineStop::kDegenerate,
                turn.detail + " (" + std::to_string(run) +
                    " fallback steps in a row > max_consecutive_fallbacks " +
                    std::to_string(config_.max_consecutive_fallbacks) + ": " + turn.fallback +
                    "; their waypoints dropped)"};
}

}  // namespace tunnelfly::planning
