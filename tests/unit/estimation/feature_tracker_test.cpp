// GIVEN a seeded value-noise texture rendered analytically at known sub-pixel offsets WHEN the
// VINS-Mono-style tracker follows it THEN nearly every feature survives and the measured flow is
// the applied shift; blurred, dark or unrelated images keep fewer (or no) features; bad frames and
// configs are rejected with messages that name the input and the limit.
#include "vehicle/estimation/feature_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace tunnelfly::estimation {
namespace {

constexpr int kWidth = 320, kHeight = 240;

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double lattice(int64_t i, int64_t j, uint64_t seed) {
  const uint64_t h = splitmix(seed ^ splitmix(static_cast<uint64_t>(i) * 73856093ull ^
                                              static_cast<uint64_t>(j) * 19349663ull));
  return static_cast<double>(h >> 11) / static_cast<double>(1ull << 53);
}

// Smooth value noise in [0, 1] with cells of `cell` px: continuous, so any sub-pixel offset of
// the texture can be rendered exactly.
double value_noise(double x, double y, double cell, uint64_t seed) {
  const double gx = x / cell, gy = y / cell;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const auto i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy);
  const auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double tx = smooth(gx - fx), ty = smooth(gy - fy);
  const double top = lattice(i, j, seed) * (1 - tx) + lattice(i + 1, j, seed) * tx;
  const double bottom = lattice(i, j + 1, seed) * (1 - tx) + lattice(i + 1, j + 1, seed) * tx;
  return top * (1 - ty) + bottom * ty;
}

double texture(double x, double y, uint64_t seed) {
  return 0.6 * value_noise(x, y, 11.0, seed) + 0.4 * value_noise(x, y, 4.5, seed + 1);
}

GreyFrame make_frame(double t_s, int width, int height) {
  GreyFrame f;
  f.t_s = t_s;
  f.intrinsics = {width, height, 0.78 * width, 0.78 * width, (width - 1) / 2.0, (height - 1) / 2.0};
  f.pixels.assign(static_cast<size_t>(width) * height, 0);
  return f;
}

// The texture moved by (dx, dy) px in the image: pixel (u, v) shows texture(u - dx, v - dy).
// `gain` scales the brightness (dark images), noise_dn adds seeded Gaussian read noise.
GreyFrame textured(double t_s, double dx, double dy, uint64_t seed = 7, double gain = 1.0,
                   double noise_dn = 0.0, int width = kWidth, int height = kHeight) {
  GreyFrame f = make_frame(t_s, width, height);
  std::mt19937_64 rng(seed * 977 + static_cast<uint64_t>(t_s * 1000.0));
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double dn = gain * (25.0 + 200.0 * texture(u - dx, v - dy, seed));
      if (noise_dn > 0.0) dn += noise_dn * noise(rng);
      f.pixels[static_cast<size_t>(v) * width + u] =
          static_cast<uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
    }
  }
  return f;
}

// Horizontal box motion blur over `length_px` (what a fast sideways camera sees).
GreyFrame blurred(const GreyFrame& in, int length_px) {
  GreyFrame out = in;
  const int w = in.intrinsics.width, h = in.intrinsics.height;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      int sum = 0, n = 0;
      for (int k = -length_px / 2; k <= length_px / 2; ++k) {
        const int uu = std::clamp(u + k, 0, w - 1);
        sum += in.pixels[static_cast<size_t>(v) * w + uu];
        ++n;
      }
      out.pixels[static_cast<size_t>(v) * w + u] = static_cast<uint8_t>(sum / n);
    }
  }
  return out;
}

std::map<int64_t, TrackedFeature> by_id(const std::vector<TrackedFeature>& features) {
  std::map<int64_t, TrackedFeature> m;
  for (const auto& f : features) m[f.id] = f;
  return m;
}

// Tracks frame a then frame b with a fresh default tracker; returns b's result and a's total.
FeatureTrackResult pair_result(const GreyFrame& a, const GreyFrame& b, int* first_total) {
  FeatureTracker tracker(FeatureTrackerConfig{});
  *first_total = tracker.track(a).total;
  return tracker.track(b);
}

TEST(FeatureTracker, FirstFrameOnlyDetectsUpToMaxFeatures) {
  FeatureTracker tracker(FeatureTrackerConfig{});
  const FeatureTrackResult r = tracker.track(textured(0.0, 0.0, 0.0));
  EXPECT_EQ(r.tracked, 0);
  EXPECT_EQ(r.total, r.detected_new);
  EXPECT_GE(r.total, 140);  // a richly textured 320x240 image fills the 150 budget
  EXPECT_LE(r.total, 150);
  EXPECT_DOUBLE_EQ(r.mean_track_length, 1.0);
  EXPECT_EQ(tracker.features().size(), static_cast<size_t>(r.total));
}

TEST(FeatureTracker, SubPixelTranslationKeepsNearlyAllFeaturesAndMeasuresTheShift) {
  FeatureTracker tracker(FeatureTrackerConfig{});
  const double step_u = 0.35, step_v = -0.22;  // px per frame
  int previous_total = tracker.track(textured(0.0, 0.0, 0.0)).total;
  double error_sum = 0.0, max_error = 0.0;
  int comparisons = 0;
  for (int i = 1; i <= 10; ++i) {
    const auto before = by_id(tracker.features());
    const FeatureTrackResult r = tracker.track(textured(i / 30.0, i * step_u, i * step_v));
    EXPECT_GE(r.tracked, static_cast<int>(0.95 * previous_total)) << "frame " << i;
    EXPECT_NEAR(r.mean_flow_px, std::hypot(step_u, step_v), 0.05) << "frame " << i;
    EXPECT_EQ(r.total, r.tracked + r.detected_new);
    int compared = 0;
    for (const auto& f : tracker.features()) {
      const auto it = before.find(f.id);
      if (it == before.end()) continue;
      const double error =
          std::hypot(f.u_px - it->second.u_px - step_u, f.v_px - it->second.v_px - step_v);
      error_sum += error;
      max_error = std::max(max_error, error);
      EXPECT_EQ(f.track_length, it->second.track_length + 1);
      ++compared;
    }
    EXPECT_EQ(compared, r.tracked);
    comparisons += compared;
    previous_total = r.total;
  }
  // Per-feature motion error: CLAHE's fixed tiles and 8-bit rounding make each frame's intensities
  // differ slightly from a pure shift. The 9 px window (VINS-Mono's 21 px scaled to 320 px) sums
  // 81 pixels, so single features err by up to ~0.35 px (~0.2 px over the unscaled 21 px window's
  // 441: the scaled window trades this noise for less bias on slanted walls, docs/estimation.md).
  const double mean_error = error_sum / comparisons;
  std::printf("per-feature shift error: mean %.3f px, max %.3f px over %d tracks\n", mean_error,
              max_error, comparisons);
  EXPECT_LT(mean_error, 0.05);
  EXPECT_LT(max_error, 0.4);
  // Ten frames of survivors: the average feature has been seen for most of the run.
  EXPECT_GT(tracker.features().front().track_length, 10);
}

TEST(FeatureTracker, DownscaledTrackingReportsFullResolutionFlow) {
  FeatureTrackerConfig config;
  config.downscale = 2;
  FeatureTracker tracker(config);
  tracker.track(textured(0.0, 0.0, 0.0, 7, 1.0, 0.0, 640, 480));
  const FeatureTrackResult r = tracker.track(textured(0.05, 1.2, 0.8, 7, 1.0, 0.0, 640, 480));
  EXPECT_GE(r.tracked, 130);
  EXPECT_NEAR(r.mean_flow_px, std::hypot(1.2, 0.8), 0.1);
}

// A jump beyond KLT's reach (pyramid level 3 with the 9 px window reaches ~32 px; 150 px is lost)
// is tracked when the estimator predicts where each feature went, and only then.
TEST(FeatureTracker, APredictedJumpBeyondTheSearchRangeIsTracked) {
  const double jump_px = 150.0;
  FeatureTracker blind(FeatureTrackerConfig{}), seeded(FeatureTrackerConfig{});
  const int first = blind.track(textured(0.0, 0.0, 0.0)).total;
  seeded.track(textured(0.0, 0.0, 0.0));
  std::vector<FeaturePrediction> predictions;
  for (const TrackedFeature& f : seeded.features()) {
    predictions.push_back({f.id, f.u_px + jump_px, f.v_px});
  }
  const GreyFrame moved = textured(1.0 / 30.0, jump_px, 0.0);
  const FeatureTrackResult without = blind.track(moved);
  const FeatureTrackResult with = seeded.track(moved, predictions);
  std::printf("jump %.0f px: tracked %d without a prediction, %d with, of %d\n", jump_px,
              without.tracked, with.tracked, first);
  EXPECT_LT(without.tracked, first / 10);
  // Features that moved out of the image cannot be tracked: about 150 / 320 of them left.
  EXPECT_GT(with.tracked, first / 3);
  // Each feature predicted inside the image is found where it went. (One predicted outside is
  // searched where it was and can lock onto other texture, a false track left to the RANSAC and
  // the window; dropping those measured worse in flight, docs/estimation.md.)
  std::unordered_map<int64_t, double> predicted_u;
  for (const FeaturePrediction& p : predictions) predicted_u[p.id] = p.u_px;
  // Within a pixel each (a false lock is tens of pixels off), a quarter of one typically (the
  // 9 px window over CLAHE tiles and 8-bit rounding measures 0.1 px).
  std::vector<double> errors;
  for (const TrackedFeature& f : seeded.features()) {
    const auto it = predicted_u.find(f.id);
    if (it == predicted_u.end() || it->second >= moved.intrinsics.width) continue;
    errors.push_back(std::abs(f.u_px - it->second));
    EXPECT_LT(errors.back(), 1.0) << "feature " << f.id << " at u = " << f.u_px;
  }
  ASSERT_GT(static_cast<int>(errors.size()), first / 3);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.25);
}

TEST(FeatureTracker, MotionBlurTracksFewerThanASharpFrame) {
  int first = 0;
  const GreyFrame a = textured(0.0, 0.0, 0.0);
  const FeatureTrackResult sharp = pair_result(a, textured(0.1, 6.0, 0.0), &first);
  const FeatureTrackResult blur = pair_result(a, blurred(textured(0.1, 6.0, 0.0), 15), &first);
  std::printf("sharp %d tracked, 15 px motion blur %d tracked (of %d)\n", sharp.tracked,
              blur.tracked, first);
  EXPECT_GE(sharp.tracked, static_cast<int>(0.9 * first));
  EXPECT_LT(blur.tracked, static_cast<int>(0.7 * sharp.tracked));
}

TEST(FeatureTracker, DarkNoisyFrameTracksFewerThanABrightOne) {
  int first = 0;
  // Same scene, same 2 DN read noise; the dark frame has 1/20 of the light.
  const GreyFrame a_bright = textured(0.0, 0.0, 0.0, 7, 1.0, 2.0);
  const GreyFrame a_dark = textured(0.0, 0.0, 0.0, 7, 0.05, 2.0);
  const FeatureTrackResult bright =
      pair_result(a_bright, textured(0.1, 0.6, 0.3, 7, 1.0, 2.0), &first);
  int first_dark = 0;
  const FeatureTrackResult dark =
      pair_result(a_dark, textured(0.1, 0.6, 0.3, 7, 0.05, 2.0), &first_dark);
  std::printf("bright %d/%d tracked, dark %d/%d tracked\n", bright.tracked, first, dark.tracked,
              first_dark);
  EXPECT_GE(bright.tracked, static_cast<int>(0.9 * first));
  EXPECT_LT(dark.tracked, static_cast<int>(0.7 * bright.tracked));
}

TEST(FeatureTracker, UnrelatedImageTracksAlmostNothing) {
  int first = 0;
  const FeatureTrackResult r =
      pair_result(textured(0.0, 0.0, 0.0, 7), textured(0.1, 0.0, 0.0, 12345), &first);
  std::printf("unrelated image: %d of %d tracked, %d new\n", r.tracked, first, r.detected_new);
  EXPECT_LE(r.tracked, first / 20);
  EXPECT_GE(r.detected_new, 100);  // the budget is refilled from the new image
}

TEST(FeatureTracker, ForwardBackwardCheckRejectsKltFalseMatchesRansacAloneKeeps) {
  FeatureTrackerConfig config;
  config.flow_back = 0;  // KLT + RANSAC only, as VINS-Mono
  FeatureTracker tracker(config);
  const int first = tracker.track(textured(0.0, 0.0, 0.0, 7)).total;
  const FeatureTrackResult r = tracker.track(textured(0.1, 0.0, 0.0, 12345));
  std::printf("unrelated image without flow_back: %d of %d tracked\n", r.tracked, first);
  // A 7-point fundamental matrix always explains its own sample, so RANSAC keeps a handful.
  EXPECT_GE(r.tracked, 7);
  EXPECT_LE(r.tracked, first / 5);
}

TEST(FeatureTracker, SameFramesGiveTheSameResult) {
  std::vector<GreyFrame> frames;
  for (int i = 0; i < 6; ++i) frames.push_back(textured(i / 30.0, 1.3 * i, 0.4 * i, 7, 1.0, 3.0));
  FeatureTracker a(FeatureTrackerConfig{}), b(FeatureTrackerConfig{});
  for (const auto& f : frames) {
    const FeatureTrackResult ra = a.track(f), rb = b.track(f);
    EXPECT_EQ(ra.tracked, rb.tracked);
    EXPECT_EQ(ra.detected_new, rb.detected_new);
    EXPECT_DOUBLE_EQ(ra.mean_flow_px, rb.mean_flow_px);
  }
  ASSERT_EQ(a.features().size(), b.features().size());
  for (size_t i = 0; i < a.features().size(); ++i) {
    EXPECT_EQ(a.features()[i].id, b.features()[i].id);
    EXPECT_DOUBLE_EQ(a.features()[i].u_px, b.features()[i].u_px);
  }
}

TEST(FeatureTracker, ResetStartsOverWithoutTracks) {
  FeatureTracker tracker(FeatureTrackerConfig{});
  tracker.track(textured(0.0, 0.0, 0.0));
  tracker.reset();
  EXPECT_TRUE(tracker.features().empty());
  const FeatureTrackResult r = tracker.track(textured(0.0, 0.5, 0.0, 7, 1.0, 0.0, 200, 150));
  EXPECT_EQ(r.tracked, 0);  // a new size and an earlier time are fine after reset()
  EXPECT_GT(r.detected_new, 0);
}

std::string track_error(FeatureTracker& tracker, const GreyFrame& frame) {
  try {
    tracker.track(frame);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FeatureTracker, RejectsBadFramesNamingTheProblem) {
  FeatureTracker tracker(FeatureTrackerConfig{});
  EXPECT_NE(track_error(tracker, GreyFrame{}).find("empty frame"), std::string::npos);

  GreyFrame short_buffer = textured(0.0, 0.0, 0.0);
  short_buffer.pixels.resize(100);
  EXPECT_NE(
      track_error(tracker, short_buffer).find("has 100 bytes but intrinsics 320x240 need 76800"),
      std::string::npos);

  GreyFrame no_focal = textured(0.0, 0.0, 0.0);
  no_focal.intrinsics.fx = 0.0;
  EXPECT_NE(track_error(tracker, no_focal).find("fx = 0"), std::string::npos);

  EXPECT_NE(track_error(tracker, make_frame(0.0, 4, 4))
                .find("smaller than the KLT window of 5 px (estimation.features.klt_window = 21"),
            std::string::npos);

  ASSERT_EQ(track_error(tracker, textured(1.0, 0.0, 0.0)), "");
  EXPECT_NE(track_error(tracker, textured(2.0, 0.0, 0.0, 7, 1.0, 0.0, 160, 120))
                .find("160x120 differs from the previous frame's 320x240"),
            std::string::npos);
  EXPECT_NE(track_error(tracker, textured(1.0, 0.0, 0.0)).find("not after the previous"),
            std::string::npos);
  // The failed calls changed nothing: tracking carries on.
  EXPECT_GT(tracker.track(textured(1.1, 0.3, 0.0)).tracked, 100);
}

// VINS-Mono's 21 px window is for a 752 px image: the tracker scales it with the processed width
// to the nearest odd side, so it covers the same angle at any resolution.
TEST(FeatureTrackerConfig, KltWindowScalesWithTheImageWidthToAnOddSide) {
  EXPECT_EQ(klt_window_px(21, 752), 21);
  EXPECT_EQ(klt_window_px(21, 320), 9);    // 8.94
  EXPECT_EQ(klt_window_px(21, 640), 17);   // 17.9
  EXPECT_EQ(klt_window_px(21, 1128), 31);  // 31.5
  EXPECT_EQ(klt_window_px(21, 160), 5);    // 4.5, and never below 5
  for (int width = 16; width <= 2048; width += 7) {
    EXPECT_EQ(klt_window_px(21, width) % 2, 1) << width;
  }
}

std::string config_error(const FeatureTrackerConfig& config) {
  try {
    FeatureTracker tracker(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(FeatureTrackerConfig, DeclaresEveryKeyAndRejectsOutOfRange) {
  ParamSet params;
  FeatureTrackerConfig config;  // its member initialisers are the defaults
  declare_params(params, config);
  EXPECT_EQ(params.get("estimation.features.max_features"), 150.0);
  for (const auto& spec : params.specs()) {
    EXPECT_EQ(spec.key.rfind("estimation.features.", 0), 0u) << spec.key;
    EXPECT_FALSE(spec.description.empty()) << spec.key;
  }
  EXPECT_EQ(params.get("estimation.features.klt_window"), 21.0);
  EXPECT_EQ(params.get("estimation.features.pyramid_levels"), 3.0);
  EXPECT_EQ(params.get("estimation.features.ransac_threshold"), 1.0);

  FeatureTrackerConfig bad;
  bad.max_features = 0;
  EXPECT_NE(config_error(bad).find("estimation.features.max_features = 0 is outside [8, 2e+03]"),
            std::string::npos)
      << config_error(bad);
  bad = FeatureTrackerConfig{};
  bad.klt_window_ref_px = 62;
  EXPECT_NE(config_error(bad).find("klt_window = 62 is outside [5, 61]"), std::string::npos);
  bad = FeatureTrackerConfig{};
  bad.downscale = 8;
  EXPECT_NE(config_error(bad).find("downscale = 8"), std::string::npos);
  EXPECT_EQ(config_error(FeatureTrackerConfig{}), "");
}

}  // namespace
}  // namespace tunnelfly::estimation
