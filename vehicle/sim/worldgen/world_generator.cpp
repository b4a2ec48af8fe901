#include "vehicle/sim/worldgen/world_generator.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace tunnelfly::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kPointStepM = 0.15;  // centre-line spacing: the validator's spline needs it dense
constexpr double kFloorClearanceM = 0.20;  // inner floor above the ground at the lowest point
constexpr double kMaxBendRadiusM = 2.5;
constexpr int kMaxCandidatesPerWorld = 50;  // refusals beyond this mean a generator bug

// Every draw comes from the engine's raw 64-bit output: std::mt19937_64 is specified exactly by the
// standard, the std::*_distribution classes are not (libstdc++ and libc++ give other numbers).
class WorldDraw {
 public:
  explicit WorldDraw(uint64_t seed) : rng_(seed) {}
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double rounded(double lo, double hi, double step) {  // a multiple of step in [lo, hi]
    return std::clamp(std::round(range(lo, hi) / step) * step, lo, hi);
  }
  int integer(int lo, int hi) {  // inclusive
    return std::min(hi, lo + static_cast<int>(uniform() * (hi - lo + 1)));
  }
  bool chance(double p) { return uniform() < p; }
  uint64_t raw() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

// The bend radius: from the validator's limit (radius of curvature >= size) up to 2.5 m. Radii near
// the limit are refused now and then where the spline's curvature overshoots the arc's; those
// refusals are counted, not avoided, so the report shows where the limit bites.
double draw_radius(WorldDraw& d, double size_m) {
  return std::ceil(d.range(size_m, kMaxBendRadiusM) * 100.0) / 100.0;
}

// One vertical bend (the tunnel ends climbing or descending) or a pair: up, straight, down (or the
// reverse for a descent). Returns how many bend slots it used.
int add_vertical(WorldDraw& d, WorldParams& p, bool pair) {
  const double sign = d.chance(0.4) ? -1.0 : 1.0;  // 40 % descents
  const double slope = d.rounded(8.0, 20.0, 1.0);
  const double radius = draw_radius(d, p.size_m);
  p.bends.push_back({BendAxis::kPitch, sign * slope, radius});
  if (!pair) return 1;
  p.straights_m.push_back(d.rounded(0.5, 2.0, 0.05));  // the climb itself
  p.bends.push_back({BendAxis::kPitch, -sign * slope, radius});
  return 2;
}

void add_yaw(WorldDraw& d, WorldParams& p, double* last_yaw_sign) {
  // The first yaw bend turns either way; each later one reverses the previous (an S-bend when they
  // are consecutive) with probability 0.3: lateral bends the same way are the common case.
  double sign = d.chance(0.5) ? 1.0 : -1.0;
  if (*last_yaw_sign != 0.0) sign = d.chance(0.3) ? -*last_yaw_sign : *last_yaw_sign;
  *last_yaw_sign = sign;
  p.bends.push_back({BendAxis::kYaw, sign * d.rounded(30.0, 90.0, 1.0), draw_radius(d, p.size_m)});
}

void draw_bends(WorldDraw& d, WorldParams& p) {
  const int n = d.integer(1, 4);
  bool vertical = false;  // at most one climb or descent per tunnel
  double last_yaw_sign = 0.0;
  p.straights_m.push_back(d.rounded(1.0, 2.0, 0.05));  // lead-in: the markers face a straight
  for (int used = 0; used < n;) {
    const int left = n - used;
    if (!vertical && left >= 2 && d.chance(0.3)) {
      used += add_vertical(d, p, true);
      vertical = true;
    } else if (!vertical && left == 1 && d.chance(0.15)) {
      used += add_vertical(d, p, false);
      vertical = true;
    } else {
      add_yaw(d, p, &last_yaw_sign);
      ++used;
    }
    const bool last = used == n;
    p.straights_m.push_back(last ? d.rounded(0.5, 2.0, 0.05) : d.rounded(0.3, 1.5, 0.05));
  }
  // Short tunnels get a longer exit straight rather than a refusal.
  const double shortfall = kGenMinLengthM - p.length_m();
  if (shortfall > 0.0) p.straights_m.back() += std::ceil(shortfall * 20.0) / 20.0;
}

MarkerSpec draw_markers(WorldDraw& d) {
  MarkerSpec m;  // DICT_4X4_50, ids 0..3, 0.10 m: the catalogue's markers, 80 %
  const double kind = d.uniform();
  if (kind < 0.8) {
    m.ids = {0, 1, 2, 3};
    return m;
  }
  if (kind >= 0.9) {  // 10 %: the 5x5 dictionary, slightly larger markers
    m.dictionary = "DICT_5X5_50";
    m.side_m = 0.12;
  }
  while (m.ids.size() < 4) {  // 20 %: four distinct random ids of the dictionary's 50
    const int id = d.integer(0, 49);
    if (std::find(m.ids.begin(), m.ids.end(), id) == m.ids.end()) m.ids.push_back(id);
  }
  return m;
}

WorldParams draw_params(WorldDraw& d) {
  WorldParams p;
  p.section = d.chance(0.5) ? CrossSection::kSquare : CrossSection::kCircle;
  p.size_m = d.rounded(0.60, 1.00, 0.01);
  draw_bends(d, p);
  p.markers = draw_markers(d);
  p.texture_seed = static_cast<uint32_t>(d.raw() >> 40);
  // The entrance height keeps the floor kFloorClearanceM above the ground at the lowest point of
  // the axis (descents start higher); the bottom markers (3 cm + side below the opening) fit then.
  p.z0_m = 0.0;
  double lowest = 0.0;
  for (const Vec3& q : centerline_points(p)) lowest = std::min(lowest, q.z());
  p.z0_m = std::ceil((0.5 * p.size_m + kFloorClearanceM - lowest) * 1000.0) / 1000.0;
  return p;
}

// The validator's message is "<source>: key '<key>': <problem>"; the source is the candidate's
// name, which is not part of the reason.
std::string without_source(const std::string& message) {
  const std::size_t at = message.find("key '");
  return at == std::string::npos ? message : message.substr(at);
}

std::string length_text(double m) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "axis length %.2f m above %.0f m", m, kGenMaxLengthM);
  return buf;
}

}  // namespace

double WorldParams::length_m() const {
  double total = 0.0;
  for (double s : straights_m) total += s;
  for (const Bend& b : bends) total += b.radius_m * std::abs(b.angle_deg) * kDegToRad;
  return total;
}

double WorldParams::climb_deg() const {
  double pitch = 0.0, steepest = 0.0;
  for (const Bend& b : bends) {
    if (b.axis != BendAxis::kPitch) continue;
    pitch += b.angle_deg;
    if (std::abs(pitch) > std::abs(steepest)) steepest = pitch;
  }
  return steepest;
}

double WorldParams::rise_m() const {
  const std::vector<Vec3> points = centerline_points(*this);
  return points.back().z() - points.front().z();
}

bool WorldParams::has_s_bend() const {
  for (std::size_t i = 1; i < bends.size(); ++i) {
    const Bend& a = bends[i - 1];
    const Bend& b = bends[i];
    if (a.axis == BendAxis::kYaw && b.axis == BendAxis::kYaw && a.angle_deg * b.angle_deg < 0.0) {
      return true;
    }
  }
  return false;
}

// Straights and circular arcs joined tangentially, sampled every <= kPointStepM. Yaw bends turn
// about the world vertical (the generator only yaws on level parts), pitch bends in the vertical
// plane of the heading.
std::vector<Vec3> centerline_points(const WorldParams& params) {
  Vec3 p(0.0, 0.0, params.z0_m), dir = Vec3::UnitX();
  std::vector<Vec3> points{p};
  auto straight = [&](double length) {
    const int n = std::max(1, static_cast<int>(std::ceil(length / kPointStepM)));
    for (int k = 1; k <= n; ++k) points.push_back(p + dir * (length * k / n));
    p += dir * length;
  };
  for (std::size_t i = 0; i < params.straights_m.size(); ++i) {
    straight(params.straights_m[i]);
    if (i == params.bends.size()) break;
    const Bend& b = params.bends[i];
    const Vec3 side = b.axis == BendAxis::kYaw
                          ? Vec3(Vec3::UnitZ().cross(dir).normalized())
                          : Vec3((Vec3::UnitZ() - Vec3::UnitZ().dot(dir) * dir).normalized());
    const Vec3 normal = (b.angle_deg > 0.0 ? 1.0 : -1.0) * side;  // towards the bend's centre
    const double phi = std::abs(b.angle_deg) * kDegToRad;
    const int n = std::max(2, static_cast<int>(std::ceil(b.radius_m * phi / kPointStepM)));
    for (int k = 1; k <= n; ++k) {
      const double a = phi * k / n;
      points.push_back(p + b.radius_m * (std::sin(a) * dir + (1.0 - std::cos(a)) * normal));
    }
    p = points.back();
    dir = (std::cos(phi) * dir + std::sin(phi) * normal).normalized();
  }
  return points;
}

GenerationResult generate_worlds(uint64_t seed, int count) {
  if (count < 1 || count > kMaxGeneratedWorlds) {
    throw std::invalid_argument("--count " + std::to_string(count) + ": must be in 1.." +
                                std::to_string(kMaxGeneratedWorlds));
  }
  GenerationResult result;
  result.seed = seed;
  WorldDraw draw(seed);
  while (static_cast<int>(result.worlds.size()) < count) {
    if (result.candidates >= kMaxCandidatesPerWorld * count) {
      throw std::runtime_error("worldgen: " + std::to_string(result.candidates) +
                               " candidates drawn for " + std::to_string(result.worlds.size()) +
                               " valid worlds; the generator's ranges break the validator");
    }
    ++result.candidates;
    GeneratedWorld w;
    w.params = draw_params(draw);
    if (w.params.length_m() > kGenMaxLengthM) {
      result.out_of_range.add(length_text(w.params.length_m()));
      continue;
    }
    w.name = "gen_" + std::to_string(seed) + "_" + std::to_string(result.worlds.size());
    w.yaml = world_yaml(w.name, w.params, seed);
    try {
      w.spec = parse_world_spec(w.yaml, w.name + ".yaml");
      const World world(w.spec);  // the constructor's checks too: what flies must load
    } catch (const std::invalid_argument& e) {
      result.refused.add(without_source(e.what()));
      continue;
    }
    result.worlds.push_back(std::move(w));
  }
  return result;
}

}  // namespace tunnelfly::sim
