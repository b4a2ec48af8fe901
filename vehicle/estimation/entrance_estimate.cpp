// estimate_entrance(): robust per-marker statistics over the frame window, the entrance centre and
// normal from the four marker centres, and a status that names every reason for distrust.
#include <algorithm>
#include <cmath>
#include <map>

#include "common/math/plane_fit.h"
#include "common/text/number_format.h"
#include "vehicle/estimation/entrance_localizer.h"
#include "vehicle/estimation/robust_stats.h"

namespace tunnelfly::estimation {
namespace {

constexpr int kMarkers = 4;

// Everything the window says about one expected marker.
struct MarkerSamples {
  int id = -1;
  int seen = 0;  // frames in which it was detected, lifted or not
  std::vector<Vec3> centers;
  std::array<std::vector<Vec3>, 4> corners;
  std::map<std::string, int> not_lifted;  // reason -> frames
};

struct WindowSamples {
  std::array<MarkerSamples, kMarkers> markers;
  std::map<int, int> unexpected;  // id -> frames seen
  int frames_used = 0;            // frames with at least one lifted expected marker
  Vec3 p_world_cam_mean = Vec3::Zero();
};

std::string fmt(double v) { return text::significant3(v); }

std::string id_list(const std::array<int, 4>& ids) {
  std::string out;
  for (int id : ids) {
    if (!out.empty()) out += ',';
    out += std::to_string(id);
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const auto& p : parts) {
    if (!out.empty()) out += separator;
    out += p;
  }
  return out;
}

void add_marker(const FrameMarker& m, const std::array<int, 4>& ids, WindowSamples* w, bool* used) {
  if (!m.expected) {
    ++w->unexpected[m.id];
    return;
  }
  const auto slot = std::find(ids.begin(), ids.end(), m.id) - ids.begin();
  MarkerSamples& s = w->markers[slot];
  ++s.seen;
  if (!m.lifted) {
    ++s.not_lifted[m.reason];
    return;
  }
  s.centers.push_back(m.p_world_center);
  for (int c = 0; c < 4; ++c) s.corners[c].push_back(m.p_world_corners[c]);
  *used = true;
}

WindowSamples collect(const std::deque<FrameDetections>& frames, const std::array<int, 4>& ids) {
  WindowSamples w;
  for (int i = 0; i < kMarkers; ++i) w.markers[i].id = ids[i];
  Vec3 cam_sum = Vec3::Zero();
  for (const auto& frame : frames) {
    bool used = false;
    for (const auto& m : frame.markers) add_marker(m, ids, &w, &used);
    if (!used) continue;
    ++w.frames_used;
    cam_sum += frame.p_world_cam;
  }
  if (w.frames_used > 0) w.p_world_cam_mean = cam_sum / w.frames_used;
  return w;
}

std::string most_common_reason(const std::map<std::string, int>& reasons) {
  const auto it =
      std::max_element(reasons.begin(), reasons.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  return it == reasons.end() ? std::string() : it->first;
}

// Missing, unexpected and too-rarely lifted markers.
std::vector<std::string> presence_problems(const WindowSamples& w,
                                           const EntranceLocalizerConfig& config) {
  std::vector<std::string> problems;
  std::vector<std::string> missing;
  for (const auto& m : w.markers) {
    if (m.seen == 0) missing.push_back("id " + std::to_string(m.id) + " missing");
  }
  if (!missing.empty()) {
    problems.push_back(std::to_string(kMarkers - static_cast<int>(missing.size())) + " of " +
                       std::to_string(kMarkers) + " markers: " + join(missing, ", "));
  }
  // Unexpected ids do not block: the four expected markers, each lifted consistently, define the
  // entrance whatever else decodes (ArUco finds ids in wall texture now and then; measured: a
  // generated world's texture decoded as id 17 in every frame). They are named, see ignored_note.
  for (const auto& m : w.markers) {
    const int lifted = static_cast<int>(m.centers.size());
    if (m.seen == 0 || lifted >= config.min_detections_per_marker) continue;
    std::string p = "id " + std::to_string(m.id) + ": " + std::to_string(lifted) + " of " +
                    std::to_string(config.min_detections_per_marker) + " detections";
    const int not_lifted = m.seen - lifted;
    if (not_lifted > 0) {
      p += " (" + std::to_string(not_lifted) + " not lifted: " + most_common_reason(m.not_lifted) +
           ")";
    }
    problems.push_back(p);
  }
  return problems;
}

std::string ignored_note(const WindowSamples& w, const EntranceLocalizerConfig& config) {
  std::vector<std::string> ignored;
  for (const auto& [id, frames] : w.unexpected) {
    ignored.push_back("id " + std::to_string(id) + " not expected (expected " +
                      id_list(config.expected_ids) + ", " + std::to_string(frames) + " frames)");
  }
  return ignored.empty() ? std::string() : "; ignored " + join(ignored, ", ");
}

struct MarkerResult {
  MarkerObservation observation;
  std::array<Vec3, 4> corners;
};

MarkerResult robust_marker(const MarkerSamples& s, const EntranceLocalizerConfig& config) {
  MarkerResult r;
  const RobustPoint center = robust_mean(s.centers, config.outlier_k_mad, config.outlier_floor_m);
  r.observation.id = s.id;
  r.observation.p_world = center.mean;
  r.observation.detections = center.inliers;
  r.observation.spread_m = center.spread_m;
  std::vector<Vec3> kept_centers;  // time order: the correlation is between successive frames
  for (size_t i = 0; i < s.centers.size(); ++i) {
    if (center.is_inlier[i]) kept_centers.push_back(s.centers[i]);
  }
  r.observation.standard_error_m =
      center.spread_m / std::sqrt(effective_sample_count(kept_centers));
  for (int c = 0; c < 4; ++c) {
    // The corners of the frames whose centre was an inlier: one outlier decision per frame.
    std::vector<Vec3> kept;
    for (size_t i = 0; i < s.corners[c].size(); ++i) {
      if (center.is_inlier[i]) kept.push_back(s.corners[c][i]);
    }
    r.corners[c] = robust_mean(kept, config.outlier_k_mad, config.outlier_floor_m).mean;
  }
  return r;
}

std::vector<std::string> marker_problems(const std::vector<MarkerResult>& results,
                                         const EntranceLocalizerConfig& config) {
  std::vector<std::string> problems;
  for (const auto& r : results) {
    const MarkerObservation& o = r.observation;
    if (o.detections < config.min_detections_per_marker) {
      problems.push_back("id " + std::to_string(o.id) + ": " + std::to_string(o.detections) +
                         " of " + std::to_string(config.min_detections_per_marker) +
                         " detections after outlier rejection");
    }
    if (o.spread_m > config.max_spread_m) {
      problems.push_back("id " + std::to_string(o.id) + ": spread " + fmt(o.spread_m) + " m > " +
                         fmt(config.max_spread_m) + " m");
    }
  }
  return problems;
}

PlaneFit marker_plane(const std::vector<MarkerResult>& results,
                      const EntranceLocalizerConfig& config) {
  std::vector<Vec3> points;
  for (const auto& r : results) {
    points.push_back(r.observation.p_world);
    if (config.normal_from_corners == 0) continue;
    points.insert(points.end(), r.corners.begin(), r.corners.end());
  }
  return fit_plane(points);
}

std::vector<std::string> plane_problems(const PlaneFit& plane,
                                        const EntranceLocalizerConfig& config) {
  std::vector<std::string> problems;
  if (plane.conditioning < config.min_plane_conditioning || !plane.ok) {
    problems.push_back("plane ill-conditioned (" + fmt(plane.conditioning) + " < " +
                       fmt(config.min_plane_conditioning) + ")");
  }
  if (plane.rms_residual > config.max_plane_rms_m) {
    problems.push_back("plane rms " + fmt(plane.rms_residual) + " m > " +
                       fmt(config.max_plane_rms_m) + " m");
  }
  return problems;
}

// [0,1]: enough detections (saturating at twice the minimum), a small standard error of the
// estimate (not of single frames: more frames make the mean better, see effective_sample_count),
// flat layout.
double confidence_of(const EntranceEstimate& e, const EntranceLocalizerConfig& config) {
  double count = 1.0;
  for (const auto& m : e.markers) {
    count = std::min(count, m.detections / (2.0 * config.min_detections_per_marker));
  }
  const double spread = std::max(0.0, 1.0 - e.standard_error_m / config.max_standard_error_m);
  const double rms = std::max(0.0, 1.0 - e.plane_rms_m / config.max_plane_rms_m);
  return std::clamp(count * spread * rms, 0.0, 1.0);
}

}  // namespace

EntranceEstimate estimate_entrance(const std::deque<FrameDetections>& frames,
                                   const EntranceLocalizerConfig& config) {
  EntranceEstimate e;
  const WindowSamples w = collect(frames, config.expected_ids);
  e.detections = w.frames_used;
  std::vector<std::string> problems = presence_problems(w, config);
  std::vector<MarkerResult> results;
  for (const auto& s : w.markers) {
    if (s.centers.empty()) continue;
    results.push_back(robust_marker(s, config));
    e.markers.push_back(results.back().observation);
    e.spread_m = std::max(e.spread_m, results.back().observation.spread_m);
    e.standard_error_m = std::max(e.standard_error_m, results.back().observation.standard_error_m);
  }
  if (!problems.empty()) {
    e.status = join(problems, "; ") + ignored_note(w, config);
    return e;
  }
  problems = marker_problems(results, config);
  Vec3 center_sum = Vec3::Zero();
  for (const auto& r : results) center_sum += r.observation.p_world;
  e.center_world = center_sum / kMarkers;
  const PlaneFit plane = marker_plane(results, config);
  e.plane_rms_m = plane.rms_residual;
  const std::vector<std::string> plane_issues = plane_problems(plane, config);
  problems.insert(problems.end(), plane_issues.begin(), plane_issues.end());
  // Into the tunnel: away from where the cameras stood when they saw the markers.
  e.normal_world = plane.normal;
  if (e.normal_world.dot(e.center_world - w.p_world_cam_mean) < 0.0) e.normal_world *= -1.0;
  if (!problems.empty()) {
    e.status = join(problems, "; ");
    return e;
  }
  e.valid = true;
  e.confidence = confidence_of(e, config);
  e.status = "ok: 4 markers, " + std::to_string(e.detections) + " frames, spread " +
             fmt(e.spread_m) + " m, standard error " + fmt(e.standard_error_m) + " m, plane rms " +
             fmt(e.plane_rms_m) + " m" + ignored_note(w, config);
  return e;
}

}  // namespace tunnelfly::estimation
