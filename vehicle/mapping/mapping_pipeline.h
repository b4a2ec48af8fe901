#pragma once
// The onboard mapping thread: Mapper::insert runs beside the control/planning loop with exactly one
// frame in flight, and planning reads a snapshot of the EDF that changes only at hand-over.
//
// Timeline (deterministic, simulated time only): a frame submitted at camera tick k is inserted
// while the main loop flies on. It is handed over (waited for if need be, its EDF published) when
// the next frame is submitted, or at the second camera tick without one (idle_tick()), whichever
// comes first: planning sees each frame 1-2 camera periods (33-67 ms) after its capture, and the
// main loop keeps simulating (physics, control, the next render) while the worker inserts. The
// inline mode (worker_thread = 0) inserts during submit() but publishes at the same hand-over, so
// it flies the same flight.
#include <condition_variable>
#include <cstdint>
#include <exception>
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

  // Mapper::frame_due: the rate grid and keyframe gate. It touches only the gate's members, never
  // what insert() changes, so it may run while the worker inserts.
  bool frame_due(double t_s, const Vec3& p_world_body, const Quat& q_world_body);

  // Hands the frame to the mapper; a frame still in flight is handed over first.
  void submit(DepthFrame frame, const Vec3& p_world_body, const Quat& q_world_body);
  // A camera tick without a frame for the mapper: hands the frame in flight over once it has
  // been in flight for kMaxTicksInFlight ticks.
  void idle_tick();
  // Waits for the frame in flight and publishes its EDF. No-op when idle. An exception the insert
  // threw (a malformed frame) is rethrown here, on the caller's thread, in both modes.
  void hand_over();
  static constexpr int kMaxTicksInFlight = 2;

  // The published snapshot (changes only in hand_over()).
  const DistanceField& distance_field() const { return published_; }

  // Per-frame costs of the frames handed over since the last call.
  std::vector<MapperTimings> take_timings();
  const MappingPipelineStats& stats() const { return stats_; }

  // Transport update of everything submitted so far (waits for the frame in flight; the snapshot
  // planning reads is not touched). Rethrows an insert error like hand_over().
  map_codec::MapUpdate next_map_update(bool force_full);
  // The mapper with every submitted frame inserted (waits; rethrows), for export and tests.
  const Mapper& settled_mapper();

 private:
  struct Job {
    DepthFrame frame;
    Vec3 p_world_body;
    Quat q_world_body;
  };
  void run_worker();
  // Main thread: waits until no job is pending or running, then rethrows what an insert threw.
  void settle();

  Mapper mapper_;
  LocalEdf published_;
  bool in_flight_ = false;   // a frame was submitted and not yet handed over
  int ticks_in_flight_ = 0;  // camera ticks since that submit
  std::vector<MapperTimings> done_timings_;
  std::vector<MapperTimings> handed_timings_;
  MappingPipelineStats stats_;

  bool threaded_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> job_;  // guarded by mutex_
  bool busy_ = false;       // guarded by mutex_: job_ taken and being inserted
  bool stop_ = false;       // guarded by mutex_
  // What the last insert threw: written by the worker under mutex_, read by the main thread in
  // settle() once the worker is idle (nothing in flight, so no lock needed then).
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace tunnelfly::mapping
