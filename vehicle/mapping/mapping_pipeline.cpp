#include "vehicle/mapping/mapping_pipeline.h"

#include <chrono>
#include <utility>

namespace tunnelfly::mapping {

MappingPipeline::MappingPipeline(const MapperConfig& config)
    : mapper_(config),
      published_(config.edf, config.map.resolution_m),
      threaded_(config.worker_thread != 0) {
  if (threaded_) worker_ = std::thread([this] { run_worker(); });
}

MappingPipeline::~MappingPipeline() {
  if (!threaded_) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

bool MappingPipeline::frame_due(double t_s, const Vec3& p_world_body, const Quat& q_world_body) {
  return mapper_.frame_due(t_s, p_world_body, q_world_body);
}

void MappingPipeline::run_worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
    if (stop_) return;
    Job job = std::move(*job_);
    job_.reset();
    busy_ = true;
    lock.unlock();
    std::exception_ptr error;
    MapperTimings t;
    try {
      t = mapper_.insert(job.frame, job.p_world_body, job.q_world_body);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error) {
      error_ = error;
    } else {
      done_timings_.push_back(t);
    }
    busy_ = false;
    wake_.notify_all();
  }
}

void MappingPipeline::settle() {
  if (threaded_) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [this] { return !busy_ && !job_.has_value(); });
  }
  // The worker is idle: error_ and done_timings_ are this thread's until the next submit.
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void MappingPipeline::submit(DepthFrame frame, const Vec3& p_world_body, const Quat& q_world_body) {
  hand_over();
  in_flight_ = true;
  ticks_in_flight_ = 0;
  if (!threaded_) {  // the same bookkeeping as the worker's, so errors surface at hand-over too
    try {
      done_timings_.push_back(mapper_.insert(frame, p_world_body, q_world_body));
    } catch (...) {
      error_ = std::current_exception();
    }
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    job_ = Job{std::move(frame), p_world_body, q_world_body};
  }
  wake_.notify_all();
}

void MappingPipeline::idle_tick() {
  if (in_flight_ && ++ticks_in_flight_ >= kMaxTicksInFlight) hand_over();
}

void MappingPipeline::hand_over() {
  if (!in_flight_) return;
  const auto t0 = std::chrono::steady_clock::now();
  in_flight_ = false;
  settle();
  published_.copy_field_from(mapper_.local_edf());
  for (const MapperTimings& t : done_timings_) handed_timings_.push_back(t);
  stats_.frames += static_cast<int>(done_timings_.size());
  done_timings_.clear();
  stats_.handover_wall_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<MapperTimings> MappingPipeline::take_timings() {
  std::vector<MapperTimings> out;
  out.swap(handed_timings_);
  return out;
}

map_codec::MapUpdate MappingPipeline::next_map_update(bool force_full) {
  settle();
  return mapper_.next_map_update(force_full);
}

const Mapper& MappingPipeline::settled_mapper() {
  settle();
  return mapper_;
}

}  // namespace tunnelfly::mapping
