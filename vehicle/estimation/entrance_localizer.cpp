#include "vehicle/estimation/entrance_localizer.h"

#include <algorithm>

namespace tunnelfly::estimation {
namespace {

bool is_expected(int id, const std::array<int, 4>& expected_ids) {
  return std::find(expected_ids.begin(), expected_ids.end(), id) != expected_ids.end();
}

Vec3 grey_to_world(const Vec3& p_grey, const CameraExtrinsics& grey, const Vec3& p_world_body,
                   const Mat3& R_world_body) {
  return R_world_body * (grey.R_body_cam * p_grey + grey.p_body_cam) + p_world_body;
}

}  // namespace

EntranceLocalizer::EntranceLocalizer(const EntranceLocalizerConfig& config)
    : config_((validate(config), config)), detector_(config.detector) {}

EntranceLocalizer::~EntranceLocalizer() = default;

void EntranceLocalizer::reset() {
  window_.clear();
  last_frame_ = FrameDetections{};
}

void EntranceLocalizer::add_frames(const GreyFrame& grey, const DepthFrame& depth,
                                   const Vec3& p_world_body, const Quat& q_world_body) {
  const Mat3 R_world_body = q_world_body.normalized().toRotationMatrix();
  const std::vector<MarkerDetection2d> detections = detector_.detect(grey);
  FrameDetections frame;
  frame.t_s = grey.t_s;
  frame.p_world_cam = R_world_body * grey.extrinsics.p_body_cam + p_world_body;
  if (!detections.empty()) {
    const RegisteredDepth registered =
        register_depth(depth, grey.intrinsics, grey.extrinsics, config_.lift);
    for (const auto& detection : detections) {
      frame.markers.push_back(
          lift_to_world(detection, registered, grey, p_world_body, R_world_body));
    }
  }
  last_frame_ = frame;
  window_.push_back(std::move(frame));
  while (static_cast<int>(window_.size()) > config_.max_frames) window_.pop_front();
}

FrameMarker EntranceLocalizer::lift_to_world(const MarkerDetection2d& detection,
                                             const RegisteredDepth& depth, const GreyFrame& grey,
                                             const Vec3& p_world_body,
                                             const Mat3& R_world_body) const {
  FrameMarker marker;
  marker.id = detection.id;
  marker.corners_px = detection.corners_px;
  marker.expected = is_expected(detection.id, config_.expected_ids);
  if (!marker.expected) {
    marker.reason = "not expected";
    return marker;
  }
  const MarkerLift lift = lift_marker(detection.corners_px, depth, grey.intrinsics, config_.lift);
  marker.depth_points = lift.depth_points;
  marker.plane_rms_m = lift.plane_rms_m;
  marker.lifted = lift.ok;
  marker.reason = lift.reason;
  if (!lift.ok) return marker;
  marker.p_world_center =
      grey_to_world(lift.p_grey_center, grey.extrinsics, p_world_body, R_world_body);
  for (int c = 0; c < 4; ++c) {
    marker.p_world_corners[c] =
        grey_to_world(lift.p_grey_corners[c], grey.extrinsics, p_world_body, R_world_body);
  }
  return marker;
}

EntranceEstimate EntranceLocalizer::estimate() const { return estimate_entrance(window_, config_); }

}  // namespace tunnelfly::estimation
