#pragma once
// Local Euclidean distance field over a moving window of the occupancy map (FIESTA-style:
// incremental brushfire with raise and lower waves, Lau et al. 2013, on a dense ring buffer).
//
// Window: an axis-aligned box of n_xy x n_xy x n_z voxels centred on p_body + R_yaw * (ahead -
// behind) / 2 * x. n_xy covers the diagonal of the heading box [-behind, ahead] x [-lateral,
// lateral], so the heading box fits at any yaw without reallocating: 4.25 x 4.25 x 2.0 m with the
// defaults (86 x 86 x 41 voxels at 0.05 m). Re-centring copies the overlapping part of the grid to
// its new place in z runs (obstacle pointers are relative, so they stay valid), raises the cells
// whose nearest obstacle left, and reads the entering slabs from the map by iterating only the
// map's known leaves there (unknown space costs nothing), then lets the kept layer next to each
// slab lower into it. The first window is built the same way, so its cost follows the observed
// volume, not the 300k-cell box (bench_mapping reports both).
//
// Unknown space: treated as free by the distance transform (so distances are not shortened by
// unobserved space), but is_known() is false in unknown voxels and outside the window, so the
// centre-line search stops at the map frontier. Distances are between voxel centres, saturated at
// max_distance, and trilinearly interpolated between voxel centres; gradient() is the analytic
// derivative of that interpolant (piecewise bilinear, continuous within a cell). Points outside the
// window are clamped to its outermost voxel centres. Not thread-safe: update and query from one
// thread.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/math/types.h"
#include "vehicle/mapping/distance_field.h"
#include "vehicle/mapping/mapping_config.h"
#include "vehicle/mapping/occupancy_map.h"

namespace tunnelfly::mapping {

struct EdfUpdateStats {
  bool shifted = false;
  int cells_loaded = 0;   // entered the window (their known voxels were read from the map)
  int cells_raised = 0;   // lost their nearest obstacle
  int cells_lowered = 0;  // lower-wave pops
};

class LocalEdf final : public DistanceField {
 public:
  // Throws std::invalid_argument when the config fails validate(config, resolution_m).
  LocalEdf(const LocalEdfConfig& config, double resolution_m);

  // Re-centres the window on the body pose if needed, then applies the map's changed voxels.
  EdfUpdateStats update(const OccupancyMap& map, const std::vector<VoxelChange>& changes,
                        const Vec3& p_world_body, const Quat& q_world_body);

  double distance(const Vec3& p_world) const override;
  Vec3 gradient(const Vec3& p_world) const override;
  bool is_known(const Vec3& p_world) const override;
  FieldSample sample(const Vec3& p_world) const override;  // one 8-cell fetch for all three
  double max_distance() const override { return max_voxels_ * resolution_m_; }

  // Copies what the queries read (window placement and cells), not the update's scratch grid and
  // queues: the snapshot planning reads while another thread keeps updating the original. Both
  // must come from the same config.
  void copy_field_from(const LocalEdf& other);

  bool initialised() const { return initialised_; }
  Vec3 box_min_world() const;
  Vec3 box_max_world() const;
  Eigen::Vector3i dims() const { return dims_; }

 private:
  struct Cell {
    std::int32_t dsq;     // squared distance to the nearest obstacle [voxel^2]; > max: none
    std::int8_t obst[3];  // offset to that obstacle [voxels]
    VoxelState state;
    std::uint8_t raise;  // queued in the raise wave
  };
  struct Queued {
    std::int16_t x, y, z;
  };

  Eigen::Vector3i ideal_origin(const Vec3& p_world_body, const Quat& q_world_body) const;
  void shift_to(const OccupancyMap& map, const Eigen::Vector3i& origin, EdfUpdateStats* stats);
  void copy_overlap(const Eigen::Vector3i& shift, const Eigen::Vector3i& keep_lo,
                    const Eigen::Vector3i& keep_hi);
  void push_layer(int axis, int at, const Eigen::Vector3i& keep_lo, const Eigen::Vector3i& keep_hi);
  void apply_change(const VoxelChange& change);
  void run_raise(EdfUpdateStats* stats);
  void run_lower(EdfUpdateStats* stats);

  bool inside(const Eigen::Vector3i& local) const {
    return (local.array() >= 0).all() && (local.array() < dims_.array()).all();
  }
  bool interior(const Eigen::Vector3i& local) const {
    return (local.array() >= 1).all() && (local.array() < dims_.array() - 1).all();
  }
  std::ptrdiff_t linear(const Eigen::Vector3i& local) const {
    return (static_cast<std::ptrdiff_t>(local.x()) * dims_.y() + local.y()) * dims_.z() + local.z();
  }
  Cell& cell(const Eigen::Vector3i& local) {
    return cells_[static_cast<std::size_t>(linear(local))];
  }
  const Cell& cell(const Eigen::Vector3i& local) const {
    return cells_[static_cast<std::size_t>(linear(local))];
  }
  void push_raise(const Eigen::Vector3i& local, Cell& c);
  void lower_from(const Eigen::Vector3i& local, const Cell& c);
  bool obstacle_valid(const Eigen::Vector3i& local, const Cell& c) const;
  void clear_cell(Cell& c);
  void set_obstacle(const Eigen::Vector3i& local, Cell& c);
  void push_lower(const Eigen::Vector3i& local, std::int32_t dsq);
  double cell_distance(const Eigen::Vector3i& local) const;
  void corners(const Vec3& p_world, double d[2][2][2], Vec3* t) const;
  static double interpolate(const double d[2][2][2], const Vec3& t);
  Vec3 interpolate_gradient(const double d[2][2][2], const Vec3& t) const;
  // Continuous local coordinates of p (voxel centres at integers), clamped to the window.
  Vec3 local_coords(const Vec3& p_world) const;

  LocalEdfConfig config_;
  double resolution_m_;
  int max_voxels_;
  std::int32_t max_dsq_;
  Eigen::Vector3i dims_;
  Eigen::Vector3i origin_ = Eigen::Vector3i::Zero();  // global index of the window's min voxel
  std::array<std::ptrdiff_t, 26> neighbour_delta_{};  // linear offsets of the 26 neighbours
  bool initialised_ = false;
  std::vector<Cell> cells_;    // x-major, z fastest
  std::vector<Cell> scratch_;  // the previous grid while shifting
  std::vector<Queued> raise_queue_;
  std::vector<std::vector<Queued>> lower_buckets_;  // indexed by squared distance
  int lower_min_bucket_ = 0;
  std::vector<double> distance_of_dsq_;  // [m] by squared voxel distance, 0..max_dsq_
};

}  // namespace tunnelfly::mapping
