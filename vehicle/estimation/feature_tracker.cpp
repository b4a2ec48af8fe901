#include "vehicle/estimation/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/text/number_format.h"

namespace tunnelfly::estimation {
namespace {

// VINS-Mono tunes min_dist for its 752x480 MT9V034 images and runs the fundamental-matrix RANSAC
// on points re-projected into a virtual camera of focal length 460 px, so its 1 px threshold
// means the same angle whatever the real lens and resolution are.
constexpr double kReferenceWidthPx = 752.0;
constexpr double kVirtualFocalPx = 460.0;
constexpr int kMinRansacPoints = 8;      // eight-point algorithm
constexpr float kBorderPx = 1.0f;        // VINS-Mono BORDER_SIZE
constexpr double kClaheClipLimit = 3.0;  // VINS-Mono createCLAHE(3.0, 8x8)
constexpr int kClaheTiles = 8;

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Features of the current frame in processing-resolution pixels, kept as parallel arrays so the
// OpenCV calls can take the point vector directly.
struct Tracks {
  std::vector<cv::Point2f> points;
  std::vector<int64_t> ids;
  std::vector<int> lengths;

  size_t size() const { return points.size(); }
  // Keeps entries whose flag is non-zero, in order; applied to the side vector too if given.
  void keep(const std::vector<uchar>& flags, std::vector<cv::Point2f>* side = nullptr) {
    size_t j = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      if (!flags[i]) continue;
      points[j] = points[i];
      ids[j] = ids[i];
      lengths[j] = lengths[i];
      if (side) (*side)[j] = (*side)[i];
      ++j;
    }
    points.resize(j);
    ids.resize(j);
    lengths.resize(j);
    if (side) side->resize(j);
  }
};

}  // namespace

void declare_params(ParamSet& p, FeatureTrackerConfig& c) {
  const std::string k = "estimation.features.";
  p.add_int(&c.max_features, {k + "max_features", 8, 2000, "1",
                              "Features kept per frame; VINS-Mono max_cnt 150. At least 8 so the "
                              "fundamental-matrix RANSAC can run."});
  p.add(&c.min_distance_ref_px,
        {k + "min_distance", 1.0, 200.0, "px",
         "Minimum spacing of features at a 752 px wide image (VINS-Mono min_dist 30 for its "
         "752x480 camera); scaled by processed width / 752 (25.5 px at 640, 12.8 px at 320)."});
  p.add_int(
      &c.klt_window_ref_px,
      {k + "klt_window", 5, 61, "px",
       "Side of the pyramidal KLT window at a 752 px wide image (VINS-Mono 21x21), scaled by "
       "processed width / 752 to the nearest odd side (9 px at 320), so that it covers the "
       "angle VINS-Mono's does. Unscaled, 21 px at 320 covers 2.3x that angle, and on a wall "
       "seen at a grazing angle the flow varies across it: the window's mean flow is not its "
       "centre's, a bias that drifts the estimate with every tracked frame (straight tunnel "
       "at 1 m/s, 6 seeds: drift p50 0.76 % at 21 px, 0.47 % at 9 px; at 30 Hz 1.08 / 0.55 %)."});
  p.add_int(&c.pyramid_levels,
            {k + "pyramid_levels", 0, 6, "1",
             "KLT max pyramid level (VINS-Mono 3): reaches ~2^3 x half-window of motion beyond the "
             "window's prediction, 32 px at 320 px wide (80 px at 752)."});
  p.add(&c.corner_quality,
        {k + "corner_quality", 1e-4, 0.5, "1",
         "goodFeaturesToTrack quality level, fraction of the best corner's min eigenvalue "
         "(VINS-Mono 0.01): low enough to keep weak wall texture in a dim tunnel."});
  p.add(&c.ransac_threshold_px,
        {k + "ransac_threshold", 0.1, 10.0, "px",
         "Fundamental-matrix RANSAC inlier distance in a 460 px focal virtual camera "
         "(VINS-Mono F_THRESHOLD 1.0), independent of the real lens and resolution."});
  p.add(&c.ransac_confidence,
        {k + "ransac_confidence", 0.5, 0.9999, "1", "RANSAC confidence (VINS-Mono 0.99)."});
  p.add_int(&c.flow_back, {k + "flow_back", 0, 1, "1",
                           "1: forward-backward KLT check (VINS-Fusion flow_back; VINS-Mono has "
                           "none): rejects tracks on blur, noise and unrelated texture."});
  p.add(&c.flow_back_max_px, {k + "flow_back_max", 0.05, 5.0, "px",
                              "Largest forward-backward round-trip error kept, full-resolution "
                              "pixels (VINS-Fusion 0.5)."});
  p.add_int(&c.equalize, {k + "equalize", 0, 1, "1",
                          "1: CLAHE (clip 3, 8x8 tiles) before tracking, as VINS-Mono's equalize "
                          "option; evens out the LED hot spot and the dark far tunnel."});
  p.add_int(&c.downscale, {k + "downscale", 1, 4, "1",
                           "Track on the image shrunk by this integer factor (INTER_AREA) to save "
                           "CPU; positions and flow are reported at full resolution."});
}

void validate(const FeatureTrackerConfig& config) {
  // The ranges live once, in declare_params(): declare on a scratch copy, restore the values,
  // then check each against its spec.
  ParamSet params;
  FeatureTrackerConfig scratch;
  declare_params(params, scratch);
  scratch = config;
  for (const ParamSpec& spec : params.specs()) {
    const double v = params.get(spec.key);
    if (!std::isfinite(v) || v < spec.min_value || v > spec.max_value) {
      fail("FeatureTrackerConfig: " + spec.key + " = " + text::significant3(v) + " is outside [" +
           text::significant3(spec.min_value) + ", " + text::significant3(spec.max_value) + "] " +
           spec.unit);
    }
  }
}

int klt_window_px(int reference_px, int processed_width) {
  const double scaled = reference_px * processed_width / kReferenceWidthPx;
  return std::max(5, 2 * static_cast<int>(std::lround((scaled - 1.0) / 2.0)) + 1);
}

struct FeatureTracker::Impl {
  FeatureTrackerConfig config;
  cv::Ptr<cv::CLAHE> clahe;
  bool has_previous = false;
  int width = 0, height = 0;  // full-resolution size of the previous frame
  double previous_t_s = 0.0;
  std::vector<cv::Mat> previous_pyramid;
  Tracks tracks;
  std::vector<TrackedFeature> published;
  int64_t next_id = 0;

  void check_frame(const GreyFrame& frame) const;
  cv::Mat prepare(const GreyFrame& frame) const;
  std::vector<cv::Mat> pyramid(const cv::Mat& image) const;
  std::vector<cv::Point2f> seed_points(const std::vector<FeaturePrediction>& predictions,
                                       const cv::Size& size) const;
  std::vector<cv::Point2f> track_klt(const std::vector<cv::Mat>& current, const cv::Size& size,
                                     const std::vector<FeaturePrediction>& predictions);
  void reject_with_fundamental(std::vector<cv::Point2f>* previous_points,
                               const CameraIntrinsics& intrinsics);
  void prune_crowded(const cv::Size& size, double min_distance_px, cv::Mat* free_mask);
  int detect_new(const cv::Mat& image, const cv::Mat& free_mask, double min_distance_px);
  void publish();
  double downscale() const { return static_cast<double>(config.downscale); }
};

void FeatureTracker::Impl::check_frame(const GreyFrame& frame) const {
  const CameraIntrinsics& k = frame.intrinsics;
  if (k.width <= 0 || k.height <= 0 || frame.pixels.empty()) {
    fail("FeatureTracker::track: empty frame (intrinsics " + size_text(k.width, k.height) + ", " +
         std::to_string(frame.pixels.size()) + " pixels); expected a non-empty image");
  }
  const size_t expected = static_cast<size_t>(k.width) * static_cast<size_t>(k.height);
  if (frame.pixels.size() != expected) {
    fail("FeatureTracker::track: frame.pixels has " + std::to_string(frame.pixels.size()) +
         " bytes but intrinsics " + size_text(k.width, k.height) + " need " +
         std::to_string(expected));
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0)) {
    fail("FeatureTracker::track: frame.intrinsics fx = " + text::significant3(k.fx) +
         ", fy = " + text::significant3(k.fy) + " must be > 0 (used by the RANSAC)");
  }
  const int processed_w = k.width / config.downscale, processed_h = k.height / config.downscale;
  const int window = klt_window_px(config.klt_window_ref_px, processed_w);
  if (processed_w < window || processed_h < window) {
    fail("FeatureTracker::track: frame " + size_text(k.width, k.height) + " at downscale " +
         std::to_string(config.downscale) + " is " + size_text(processed_w, processed_h) +
         ", smaller than the KLT window of " + std::to_string(window) +
         " px (estimation.features.klt_window = " + std::to_string(config.klt_window_ref_px) +
         " at 752 px)");
  }
  if (!std::isfinite(frame.t_s)) fail("FeatureTracker::track: frame.t_s is not finite");
  if (!has_previous) return;
  if (k.width != width || k.height != height) {
    fail("FeatureTracker::track: frame size " + size_text(k.width, k.height) +
         " differs from the previous frame's " + size_text(width, height) +
         " (call reset() when the camera changes)");
  }
  if (!(frame.t_s > previous_t_s)) {
    fail("FeatureTracker::track: frame.t_s = " + text::significant3(frame.t_s) +
         " s is not after the previous frame's " + text::significant3(previous_t_s) + " s");
  }
}

cv::Mat FeatureTracker::Impl::prepare(const GreyFrame& frame) const {
  const cv::Mat full(frame.intrinsics.height, frame.intrinsics.width, CV_8UC1,
                     const_cast<uint8_t*>(frame.pixels.data()));
  cv::Mat image = full;
  if (config.downscale > 1) {
    cv::resize(full, image, cv::Size(full.cols / config.downscale, full.rows / config.downscale),
               0.0, 0.0, cv::INTER_AREA);
  }
  cv::Mat out;
  if (config.equalize) {
    clahe->apply(image, out);
  } else {
    out = image.clone();  // the caller's buffer must not be kept
  }
  return out;
}

std::vector<cv::Mat> FeatureTracker::Impl::pyramid(const cv::Mat& image) const {
  // Built once per frame and reused as the next frame's previous pyramid.
  std::vector<cv::Mat> levels;
  const int side = klt_window_px(config.klt_window_ref_px, image.cols);
  cv::buildOpticalFlowPyramid(image, levels, cv::Size(side, side), config.pyramid_levels, true);
  return levels;
}

// KLT's starting points in the current image: each feature's prediction where there is one inside
// the image, else where it was.
std::vector<cv::Point2f> FeatureTracker::Impl::seed_points(
    const std::vector<FeaturePrediction>& predictions, const cv::Size& size) const {
  std::vector<cv::Point2f> seeds = tracks.points;
  if (predictions.empty()) return seeds;
  std::unordered_map<int64_t, cv::Point2f> by_id;
  for (const FeaturePrediction& p : predictions) {
    const cv::Point2f q(static_cast<float>(p.u_px / downscale()),
                        static_cast<float>(p.v_px / downscale()));
    if (q.x >= 0.0f && q.y >= 0.0f && q.x < size.width && q.y < size.height) by_id[p.id] = q;
  }
  for (size_t i = 0; i < tracks.size(); ++i) {
    const auto it = by_id.find(tracks.ids[i]);
    if (it != by_id.end()) seeds[i] = it->second;
  }
  return seeds;
}

// KLT from the previous pyramid into the current one; drops lost and out-of-border features and
// returns the previous positions of the survivors.
std::vector<cv::Point2f> FeatureTracker::Impl::track_klt(
    const std::vector<cv::Mat>& current, const cv::Size& size,
    const std::vector<FeaturePrediction>& predictions) {
  std::vector<cv::Point2f> previous_points = tracks.points;
  if (tracks.size() == 0) return previous_points;
  std::vector<cv::Point2f> current_points = seed_points(predictions, size);
  std::vector<uchar> status;
  std::vector<float> error;
  const int side = klt_window_px(config.klt_window_ref_px, size.width);
  const cv::Size window(side, side);
  cv::calcOpticalFlowPyrLK(
      previous_pyramid, current, previous_points, current_points, status, error, window,
      config.pyramid_levels,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01),
      cv::OPTFLOW_USE_INITIAL_FLOW);
  if (config.flow_back) {
    // VINS-Fusion's forward-backward check: a feature must track back to where it came from,
    // which rejects KLT "successes" on blur, noise and unrelated texture.
    std::vector<cv::Point2f> back_points = previous_points;
    std::vector<uchar> back_status;
    cv::calcOpticalFlowPyrLK(
        current, previous_pyramid, current_points, back_points, back_status, error, window,
        config.pyramid_levels,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01),
        cv::OPTFLOW_USE_INITIAL_FLOW);
    const double max_sq =
        config.flow_back_max_px / downscale() * config.flow_back_max_px / downscale();
    for (size_t i = 0; i < status.size(); ++i) {
      const cv::Point2f d = back_points[i] - previous_points[i];
      status[i] = status[i] && back_status[i] && d.dot(d) <= max_sq;
    }
  }
  for (size_t i = 0; i < status.size(); ++i) {
    const cv::Point2f& p = current_points[i];
    const bool inside = p.x >= kBorderPx && p.y >= kBorderPx && p.x < size.width - kBorderPx &&
                        p.y < size.height - kBorderPx;
    status[i] = status[i] && inside;
  }
  tracks.points = current_points;
  tracks.keep(status, &previous_points);
  return previous_points;
}

// Fundamental-matrix RANSAC on both point sets re-projected into the virtual camera.
// cv::findFundamentalMat(FM_RANSAC) seeds its own local cv::RNG with a fixed state on each call
// (OpenCV 4 calib3d ptsetreg.cpp), so the inlier set is reproducible.
void FeatureTracker::Impl::reject_with_fundamental(std::vector<cv::Point2f>* previous_points,
                                                   const CameraIntrinsics& intrinsics) {
  if (tracks.size() < static_cast<size_t>(kMinRansacPoints)) return;
  const double s = 1.0 / downscale();
  const double fx = intrinsics.fx * s, fy = intrinsics.fy * s;
  // Processed pixel centre i sits at full-resolution (i + 0.5) * downscale - 0.5.
  const double cx = (intrinsics.cx + 0.5) * s - 0.5, cy = (intrinsics.cy + 0.5) * s - 0.5;
  const auto to_virtual = [&](const std::vector<cv::Point2f>& in) {
    std::vector<cv::Point2f> out(in.size());
    for (size_t i = 0; i < in.size(); ++i) {
      out[i].x = static_cast<float>(kVirtualFocalPx * (in[i].x - cx) / fx);
      out[i].y = static_cast<float>(kVirtualFocalPx * (in[i].y - cy) / fy);
    }
    return out;
  };
  std::vector<uchar> inlier;
  const cv::Mat F =
      cv::findFundamentalMat(to_virtual(*previous_points), to_virtual(tracks.points), cv::FM_RANSAC,
                             config.ransac_threshold_px, config.ransac_confidence, inlier);
  if (F.empty() || inlier.size() != tracks.size()) return;  // degenerate: keep the KLT result
  tracks.keep(inlier, previous_points);
}

// VINS-Mono setMask, in two steps. Pruning: the longest tracks claim their place first and a
// feature that has drifted within half the minimum distance of an older one (two tracks
// collapsing onto the same texture) is dropped; VINS uses the full distance, which also drops
// features that sub-pixel rounding moved just inside it. Then *free_mask blocks a disc of the
// full minimum distance around every kept feature, where no new corner may go.
void FeatureTracker::Impl::prune_crowded(const cv::Size& size, double min_distance_px,
                                         cv::Mat* free_mask) {
  std::vector<size_t> order(tracks.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return tracks.lengths[a] > tracks.lengths[b]; });
  const double prune_sq = 0.25 * min_distance_px * min_distance_px;
  std::vector<uchar> kept(tracks.size(), 0);
  std::vector<cv::Point2f> claimed;
  for (size_t i : order) {
    const cv::Point2f& p = tracks.points[i];
    const bool crowded = std::any_of(claimed.begin(), claimed.end(), [&](const cv::Point2f& q) {
      return (p - q).dot(p - q) < prune_sq;
    });
    if (crowded) continue;
    kept[i] = 1;
    claimed.push_back(p);
  }
  tracks.keep(kept);
  *free_mask = cv::Mat(size, CV_8UC1, cv::Scalar(255));
  const int radius = std::max(1, static_cast<int>(std::lround(min_distance_px)));
  for (const cv::Point2f& p : tracks.points) {
    cv::circle(*free_mask, cv::Point(cvRound(p.x), cvRound(p.y)), radius, cv::Scalar(0),
               cv::FILLED);
  }
}

int FeatureTracker::Impl::detect_new(const cv::Mat& image, const cv::Mat& free_mask,
                                     double min_distance_px) {
  const int wanted = config.max_features - static_cast<int>(tracks.size());
  if (wanted <= 0) return 0;
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(image, corners, wanted, config.corner_quality, min_distance_px,
                          free_mask);
  for (const cv::Point2f& c : corners) {
    tracks.points.push_back(c);
    tracks.ids.push_back(next_id++);
    tracks.lengths.push_back(1);
  }
  return static_cast<int>(corners.size());
}

void FeatureTracker::Impl::publish() {
  published.resize(tracks.size());
  const double ds = downscale();
  for (size_t i = 0; i < tracks.size(); ++i) {
    published[i].id = tracks.ids[i];
    published[i].u_px = (tracks.points[i].x + 0.5) * ds - 0.5;
    published[i].v_px = (tracks.points[i].y + 0.5) * ds - 0.5;
    published[i].track_length = tracks.lengths[i];
  }
}

FeatureTracker::FeatureTracker(const FeatureTrackerConfig& config)
    : impl_(std::make_unique<Impl>()) {
  validate(config);
  impl_->config = config;
  impl_->clahe = cv::createCLAHE(kClaheClipLimit, cv::Size(kClaheTiles, kClaheTiles));
}

FeatureTracker::~FeatureTracker() = default;
FeatureTracker::FeatureTracker(FeatureTracker&&) noexcept = default;
FeatureTracker& FeatureTracker::operator=(FeatureTracker&&) noexcept = default;

FeatureTrackResult FeatureTracker::track(const GreyFrame& frame,
                                         const std::vector<FeaturePrediction>& predictions) {
  Impl& s = *impl_;
  s.check_frame(frame);
  const cv::Mat image = s.prepare(frame);
  std::vector<cv::Mat> current = s.pyramid(image);
  const double min_distance_px =
      std::max(1.0, s.config.min_distance_ref_px * image.cols / kReferenceWidthPx);

  FeatureTrackResult result;
  result.t_s = frame.t_s;
  if (s.has_previous) {
    std::vector<cv::Point2f> previous_points = s.track_klt(current, image.size(), predictions);
    s.reject_with_fundamental(&previous_points, frame.intrinsics);
    double flow_sum = 0.0;
    for (size_t i = 0; i < s.tracks.size(); ++i) {
      ++s.tracks.lengths[i];
      flow_sum += cv::norm(s.tracks.points[i] - previous_points[i]);
    }
    cv::Mat free_mask;
    s.prune_crowded(image.size(), min_distance_px, &free_mask);
    result.tracked = static_cast<int>(s.tracks.size());
    // Mean over every KLT + RANSAC survivor, pruned or not: it describes the image motion.
    if (!previous_points.empty()) {
      result.mean_flow_px = flow_sum / previous_points.size() * s.downscale();
    }
    result.detected_new = s.detect_new(image, free_mask, min_distance_px);
  } else {
    const cv::Mat free_mask(image.size(), CV_8UC1, cv::Scalar(255));
    result.detected_new = s.detect_new(image, free_mask, min_distance_px);
  }
  result.total = static_cast<int>(s.tracks.size());
  if (result.total > 0) {
    result.mean_track_length =
        std::accumulate(s.tracks.lengths.begin(), s.tracks.lengths.end(), 0.0) / result.total;
  }
  s.previous_pyramid = std::move(current);
  s.has_previous = true;
  s.width = frame.intrinsics.width;
  s.height = frame.intrinsics.height;
  s.previous_t_s = frame.t_s;
  s.publish();
  return result;
}

void FeatureTracker::reset() {
  Impl& s = *impl_;
  s.has_previous = false;
  s.previous_pyramid.clear();
  s.tracks = Tracks{};
  s.published.clear();
}

const std::vector<TrackedFeature>& FeatureTracker::features() const { return impl_->published; }
const FeatureTrackerConfig& FeatureTracker::config() const { return impl_->config; }

}  // namespace tunnelfly::estimation
