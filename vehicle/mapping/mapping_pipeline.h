#pragma once
// The onboard mapping thread: Mapper::insert runs beside the control/planning loop with exactly one
// frame in flight, and planning reads a snapshot of the EDF that changes only at hand-over.
//
// Timeline (deterministic): a frame submitted at camera tick k is inserted while the main loop
// flies on; at tick k + 1 hand_over() waits for it (if it is not done yet) and publishes its EDF.
// So planning always sees the map of the frame before last, one camera period (33 ms at 30 Hz)
// old, whether or not the worker thread is used: the inline mode (worker_thread = 0) inserts
// during submit() but publishes at the same hand-over, and flies the same flight.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "common/map_codec/map_encoder.h"
#include "common/types/sensor.h"
#include "vehicle/mapping/mapper.h"

namespace tunnelfly::mapping {

struct MappingPipelineStats {
  double handover_wall_s = 0.0;  // main thread: waiting for the worker + copying the snapshot
  int frames = 0;
};

class MappingPipeline {
 public:
  // Validates config like Mapper; starts the worker thread when config.worker_thread is 1.
  explicit MappingPipeline(const MapperConfig& config);
  ~MappingPipeline();
  MappingPipeline(const MappingPipeline&) = delete;
  MappingPipeline& operator=(const MappingPipeline&) = delete;

  // Mapper::frame_due: the rate grid and keyframe gate (main thread state only).
  bool frame_due(double t_s, const Vec3& p_world_body, const Quat& q_world_body);

  // Hands the frame to the mapper; a frame still in flight is handed over first.
  void submit(DepthFrame frame, const Vec3& p_world_body, const Quat& q_world_body);
  // At every camera tick: waits for the frame in flight and publishes its EDF. No-op when idle.
  void hand_over();

  // The published snapshot (changes only in hand_over()).
  const DistanceField& distance_field() const { return published_; }
  const LocalEdf& local_edf() const { return published_; }

  // Per-frame costs of the frames handed over since the last call.
  std::vector<MapperTimings> take_timings();
  const MappingPipelineStats& stats() const { return stats_; }

  // Transport update of everything submitted so far (waits for the frame in flight; the snapshot
  // planning reads is not touched).
  map_codec::MapUpdate next_map_update(bool force_full);
  // The mapper with every submitted frame inserted (waits), for export and tests.
  const Mapper& settled_mapper();

 private:
  struct Job {
    DepthFrame frame;
    Vec3 p_world_body;
    Quat q_world_body;
  };
  void run_worker();
  void wait_idle();  // main thread: until no job is pending or running

  Mapper mapper_;
  LocalEdf published_;
  bool in_flight_ = false;  // a frame was submitted and not yet handed over
  std::vector<MapperTimings> done_timings_;
  std::vector<MapperTimings> handed_timings_;
  MappingPipelineStats stats_;

  bool threaded_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> job_;  // guarded by mutex_
  bool busy_ = false;       // guarded by mutex_: job_ taken and being inserted
  bool stop_ = false;       // guarded by mutex_
  std::thread worker_;
};

}  // namespace tunnelfly::mapping
