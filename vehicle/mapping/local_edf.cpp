#include "vehicle/mapping/local_edf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace tunnelfly::mapping {
namespace {

using Vec3i = Eigen::Vector3i;

constexpr std::array<std::array<int, 3>, 26> make_neighbours() {
  std::array<std::array<int, 3>, 26> n{};
  int k = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0) n[k++] = {dx, dy, dz};
  return n;
}
constexpr auto kNeighbours = make_neighbours();

Vec3i to_vec(const std::array<int, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

LocalEdf::LocalEdf(const LocalEdfConfig& config, double resolution_m)
    : config_(config), resolution_m_(resolution_m) {
  validate(config, resolution_m);
  max_voxels_ = static_cast<int>(std::floor(config.max_distance_m / resolution_m + 1e-9));
  max_dsq_ = max_voxels_ * max_voxels_;
  const double diagonal_m = std::hypot(config.ahead_m + config.behind_m, 2.0 * config.lateral_m);
  // +1 voxel: the window origin is rounded to the voxel grid.
  const int n_xy = static_cast<int>(std::ceil(diagonal_m / resolution_m)) + 1;
  const int n_z = static_cast<int>(std::ceil(2.0 * config.vertical_m / resolution_m)) + 1;
  dims_ = Vec3i(n_xy, n_xy, n_z);
  cells_.resize(static_cast<std::size_t>(n_xy) * n_xy * n_z);
  scratch_.resize(cells_.size());
  for (std::size_t k = 0; k < kNeighbours.size(); ++k) {
    neighbour_delta_[k] = linear(to_vec(kNeighbours[k]));
  }
  lower_buckets_.resize(static_cast<std::size_t>(max_dsq_) + 1);
  lower_min_bucket_ = max_dsq_ + 1;
  // Every query reads 8 cells; a table of the few hundred possible distances replaces 8 square
  // roots per query with loads (the same values: each entry is the expression it replaces).
  distance_of_dsq_.resize(static_cast<std::size_t>(max_dsq_) + 1);
  for (std::int32_t dsq = 0; dsq <= max_dsq_; ++dsq) {
    distance_of_dsq_[static_cast<std::size_t>(dsq)] =
        std::sqrt(static_cast<double>(dsq)) * resolution_m_;
  }
}

void LocalEdf::copy_field_from(const LocalEdf& other) {
  if (other.dims_ != dims_ || other.resolution_m_ != resolution_m_) {
    throw std::invalid_argument("LocalEdf::copy_field_from: windows differ in size or resolution");
  }
  origin_ = other.origin_;
  initialised_ = other.initialised_;
  cells_ = other.cells_;  // same size: no allocation
}

bool LocalEdf::obstacle_valid(const Vec3i& local, const Cell& c) const {
  if (c.dsq > max_dsq_) return false;
  const Vec3i obstacle = local + Vec3i(c.obst[0], c.obst[1], c.obst[2]);
  return inside(obstacle) && cell(obstacle).state == VoxelState::kOccupied;
}

void LocalEdf::clear_cell(Cell& c) {
  c.dsq = max_dsq_ + 1;
  c.obst[0] = c.obst[1] = c.obst[2] = 0;
}

void LocalEdf::set_obstacle(const Vec3i& local, Cell& c) {
  c.dsq = 0;
  c.obst[0] = c.obst[1] = c.obst[2] = 0;
  c.raise = 0;
  push_lower(local, 0);
}

void LocalEdf::push_raise(const Vec3i& local, Cell& c) {
  clear_cell(c);
  c.raise = 1;
  raise_queue_.push_back({static_cast<std::int16_t>(local.x()),
                          static_cast<std::int16_t>(local.y()),
                          static_cast<std::int16_t>(local.z())});
}

void LocalEdf::push_lower(const Vec3i& local, std::int32_t dsq) {
  lower_buckets_[static_cast<std::size_t>(dsq)].push_back({static_cast<std::int16_t>(local.x()),
                                                           static_cast<std::int16_t>(local.y()),
                                                           static_cast<std::int16_t>(local.z())});
  lower_min_bucket_ = std::min<int>(lower_min_bucket_, dsq);
}

Vec3i LocalEdf::ideal_origin(const Vec3& p_world_body, const Quat& q_world_body) const {
  const Mat3 R_world_body = q_world_body.normalized().toRotationMatrix();
  const double yaw = std::atan2(R_world_body(1, 0), R_world_body(0, 0));
  const double centre_ahead_m = 0.5 * (config_.ahead_m - config_.behind_m);
  const Vec3 centre_world = p_world_body + centre_ahead_m * Vec3(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 origin = centre_world / resolution_m_ - 0.5 * dims_.cast<double>();
  return {static_cast<int>(std::lround(origin.x())), static_cast<int>(std::lround(origin.y())),
          static_cast<int>(std::lround(origin.z()))};
}

EdfUpdateStats LocalEdf::update(const OccupancyMap& map, const std::vector<VoxelChange>& changes,
                                const Vec3& p_world_body, const Quat& q_world_body) {
  EdfUpdateStats stats;
  const Vec3i target = ideal_origin(p_world_body, q_world_body);
  const int moved_voxels = (target - origin_).cwiseAbs().maxCoeff();
  if (!initialised_ ||
      (moved_voxels > 0 && moved_voxels * resolution_m_ >= config_.recentre_threshold_m - 1e-12)) {
    shift_to(map, target, &stats);
  }
  for (const VoxelChange& change : changes) apply_change(change);
  run_raise(&stats);
  run_lower(&stats);
  return stats;
}

void LocalEdf::shift_to(const OccupancyMap& map, const Vec3i& origin, EdfUpdateStats* stats) {
  const Vec3i shift = origin - origin_;  // new local = old local - shift
  // The overlap of the old and new windows, in new local coordinates: [keep_lo, keep_hi).
  Vec3i keep_lo = Vec3i::Zero(), keep_hi = Vec3i::Zero();
  bool overlap = initialised_;
  for (int a = 0; a < 3; ++a) {
    keep_lo[a] = std::max(0, -shift[a]);
    keep_hi[a] = std::min(dims_[a], dims_[a] - shift[a]);
    overlap = overlap && keep_lo[a] < keep_hi[a];
  }
  origin_ = origin;
  initialised_ = true;
  stats->shifted = true;

  std::swap(cells_, scratch_);  // scratch_ holds the old grid
  Cell blank{};
  blank.state = VoxelState::kUnknown;
  clear_cell(blank);
  std::fill(cells_.begin(), cells_.end(), blank);
  if (overlap) copy_overlap(shift, keep_lo, keep_hi);

  // Read the entering cells from the map: only known voxels are visited, so the first window
  // and each slab cost what was observed there, not the box volume.
  const auto entered = [&](const Vec3i& l) {
    return !overlap || (l.array() < keep_lo.array()).any() || (l.array() >= keep_hi.array()).any();
  };
  const auto load = [&](const Vec3i& lo, const Vec3i& hi) {  // local box [lo, hi)
    map.for_each_known(origin_ + lo, origin_ + hi - Vec3i::Ones(),
                       [&](const VoxelIndex& index, VoxelState state) {
                         const Vec3i l = index - origin_;
                         if (!entered(l)) return;
                         Cell& c = cell(l);
                         c.state = state;
                         if (state == VoxelState::kOccupied && c.dsq != 0) set_obstacle(l, c);
                       });
  };
  stats->cells_loaded = static_cast<int>(dims_.prod());
  if (!overlap) {
    load(Vec3i::Zero(), dims_);
    return;
  }
  stats->cells_loaded -= static_cast<int>((keep_hi - keep_lo).prod());
  for (int a = 0; a < 3; ++a) {
    if (shift[a] == 0) continue;
    // The slab that entered along axis a, and the kept layer next to it whose distances flow in.
    Vec3i lo = Vec3i::Zero(), hi = dims_;
    if (shift[a] > 0) {
      lo[a] = keep_hi[a];
    } else {
      hi[a] = keep_lo[a];
    }
    load(lo, hi);
    push_layer(a, shift[a] > 0 ? keep_hi[a] - 1 : keep_lo[a], keep_lo, keep_hi);
  }
}

// Copies the kept part of the old grid (scratch_) in z runs; a kept cell whose nearest obstacle
// left the window is raised.
void LocalEdf::copy_overlap(const Vec3i& shift, const Vec3i& keep_lo, const Vec3i& keep_hi) {
  const int run = keep_hi.z() - keep_lo.z();
  Vec3i l(0, 0, keep_lo.z());
  for (l.x() = keep_lo.x(); l.x() < keep_hi.x(); ++l.x()) {
    for (l.y() = keep_lo.y(); l.y() < keep_hi.y(); ++l.y()) {
      const std::ptrdiff_t to = linear(l);
      std::copy_n(scratch_.begin() + linear(l + shift), run, cells_.begin() + to);
      for (int k = 0; k < run; ++k) {
        Cell& c = cells_[static_cast<std::size_t>(to + k)];
        if (c.dsq > max_dsq_) continue;
        const Vec3i obstacle(l.x() + c.obst[0], l.y() + c.obst[1], l.z() + k + c.obst[2]);
        if (!inside(obstacle)) push_raise(Vec3i(l.x(), l.y(), l.z() + k), c);
      }
    }
  }
}

// Queues the kept cells of layer `at` along axis a for the lower wave into the entered slab.
void LocalEdf::push_layer(int axis, int at, const Vec3i& keep_lo, const Vec3i& keep_hi) {
  Vec3i lo = keep_lo, hi = keep_hi;
  lo[axis] = at;
  hi[axis] = at + 1;
  Vec3i l;
  for (l.x() = lo.x(); l.x() < hi.x(); ++l.x())
    for (l.y() = lo.y(); l.y() < hi.y(); ++l.y())
      for (l.z() = lo.z(); l.z() < hi.z(); ++l.z()) {
        const Cell& c = cell(l);
        if (c.dsq <= max_dsq_ && !c.raise) push_lower(l, c.dsq);
      }
}

void LocalEdf::apply_change(const VoxelChange& change) {
  const Vec3i l = change.index - origin_;
  if (!inside(l)) return;
  Cell& c = cell(l);
  const bool was_own_obstacle = c.dsq == 0;
  c.state = change.state;
  if (change.state == VoxelState::kOccupied) {
    if (!was_own_obstacle) set_obstacle(l, c);
  } else if (was_own_obstacle) {
    push_raise(l, c);
  }
}

void LocalEdf::run_raise(EdfUpdateStats* stats) {
  while (!raise_queue_.empty()) {
    const Queued q = raise_queue_.back();
    raise_queue_.pop_back();
    const Vec3i l(q.x, q.y, q.z);
    cell(l).raise = 0;
    ++stats->cells_raised;
    for (const auto& off : kNeighbours) {
      const Vec3i n = l + to_vec(off);
      if (!inside(n)) continue;
      Cell& nc = cell(n);
      if (nc.raise || nc.dsq > max_dsq_) continue;
      if (obstacle_valid(n, nc)) {
        push_lower(n, nc.dsq);  // border of the raised region: re-lowers it
      } else {
        push_raise(n, nc);
      }
    }
  }
}

// Offers c's obstacle to every neighbour; interior cells skip the bounds checks.
void LocalEdf::lower_from(const Vec3i& l, const Cell& c) {
  const Vec3i obstacle = l + Vec3i(c.obst[0], c.obst[1], c.obst[2]);
  const bool fast = interior(l);
  const std::ptrdiff_t base = linear(l);
  for (std::size_t k = 0; k < kNeighbours.size(); ++k) {
    const Vec3i n = l + to_vec(kNeighbours[k]);
    if (!fast && !inside(n)) continue;
    const Vec3i to_obstacle = obstacle - n;
    const std::int32_t dsq = to_obstacle.squaredNorm();
    Cell& nc = cells_[static_cast<std::size_t>(base + neighbour_delta_[k])];
    if (dsq > max_dsq_ || dsq >= nc.dsq) continue;
    nc.dsq = dsq;
    for (int a = 0; a < 3; ++a) nc.obst[a] = static_cast<std::int8_t>(to_obstacle[a]);
    push_lower(n, dsq);
  }
}

void LocalEdf::run_lower(EdfUpdateStats* stats) {
  int bucket = lower_min_bucket_;
  while (bucket <= max_dsq_) {
    auto& queue = lower_buckets_[static_cast<std::size_t>(bucket)];
    if (queue.empty()) {
      ++bucket;
      lower_min_bucket_ = bucket;
      continue;
    }
    const Queued q = queue.back();
    queue.pop_back();
    const Vec3i l(q.x, q.y, q.z);
    const Cell& c = cell(l);
    if (c.dsq != bucket || !obstacle_valid(l, c)) continue;  // stale entry
    ++stats->cells_lowered;
    lower_from(l, c);
    bucket = std::min(bucket, lower_min_bucket_);
  }
  lower_min_bucket_ = max_dsq_ + 1;
}

double LocalEdf::cell_distance(const Vec3i& local) const {
  const std::int32_t dsq = cell(local).dsq;
  if (dsq > max_dsq_) return max_distance();
  return distance_of_dsq_[static_cast<std::size_t>(dsq)];
}

Vec3 LocalEdf::local_coords(const Vec3& p_world) const {
  Vec3 u = p_world / resolution_m_ - Vec3::Constant(0.5) - origin_.cast<double>();
  for (int a = 0; a < 3; ++a) u[a] = std::clamp(u[a], 0.0, dims_[a] - 1.0);
  return u;
}

// The 8 cell distances around p and p's offset from the lowest of them [voxels, 0..1 per axis].
void LocalEdf::corners(const Vec3& p_world, double d[2][2][2], Vec3* t) const {
  const Vec3 u = local_coords(p_world);
  Vec3i i0;
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::min(static_cast<int>(std::floor(u[a])), dims_[a] - 2);
    (*t)[a] = u[a] - i0[a];
  }
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz) d[dx][dy][dz] = cell_distance(i0 + Vec3i(dx, dy, dz));
}

double LocalEdf::interpolate(const double d[2][2][2], const Vec3& t) {
  double out = 0.0;
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz) {
        const double w =
            (dx ? t.x() : 1.0 - t.x()) * (dy ? t.y() : 1.0 - t.y()) * (dz ? t.z() : 1.0 - t.z());
        out += w * d[dx][dy][dz];
      }
  return out;
}

Vec3 LocalEdf::interpolate_gradient(const double d[2][2][2], const Vec3& t) const {
  // Weights of the lower (0) and upper (1) corner along each axis.
  const double wx[2] = {1.0 - t.x(), t.x()}, wy[2] = {1.0 - t.y(), t.y()},
               wz[2] = {1.0 - t.z(), t.z()};
  Vec3 g = Vec3::Zero();
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) {
      g.x() += wy[j] * wz[k] * (d[1][j][k] - d[0][j][k]);
      g.y() += wx[j] * wz[k] * (d[j][1][k] - d[j][0][k]);
      g.z() += wx[j] * wy[k] * (d[j][k][1] - d[j][k][0]);
    }
  return g / resolution_m_;
}

double LocalEdf::distance(const Vec3& p_world) const {
  if (!initialised_) return max_distance();
  double d[2][2][2];
  Vec3 t;
  corners(p_world, d, &t);
  return interpolate(d, t);
}

Vec3 LocalEdf::gradient(const Vec3& p_world) const {
  if (!initialised_) return Vec3::Zero();
  double d[2][2][2];
  Vec3 t;
  corners(p_world, d, &t);
  return interpolate_gradient(d, t);
}

FieldSample LocalEdf::sample(const Vec3& p_world) const {
  if (!initialised_) return {false, max_distance(), Vec3::Zero()};
  double d[2][2][2];
  Vec3 t;
  corners(p_world, d, &t);
  return {is_known(p_world), interpolate(d, t), interpolate_gradient(d, t)};
}

bool LocalEdf::is_known(const Vec3& p_world) const {
  if (!initialised_) return false;
  const Vec3 v = p_world / resolution_m_;
  const Vec3i l(static_cast<int>(std::floor(v.x())) - origin_.x(),
                static_cast<int>(std::floor(v.y())) - origin_.y(),
                static_cast<int>(std::floor(v.z())) - origin_.z());
  return inside(l) && cell(l).state != VoxelState::kUnknown;
}

Vec3 LocalEdf::box_min_world() const { return origin_.cast<double>() * resolution_m_; }

Vec3 LocalEdf::box_max_world() const { return (origin_ + dims_).cast<double>() * resolution_m_; }

}  // namespace tunnelfly::mapping
