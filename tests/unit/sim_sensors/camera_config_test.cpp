#include "vehicle/sim/sensors/camera_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tunnelfly::sim {
namespace {

TEST(CameraConfig, EveryDefaultLiesInItsRange) {
  ParamSet params;
  RgbdCameraConfig config;
  declare_params(params, config);
  EXPECT_GT(params.specs().size(), 40u);
  for (const ParamSpec& s : params.specs()) {
    EXPECT_GE(s.default_value, s.min_value) << s.key;
    EXPECT_LE(s.default_value, s.max_value) << s.key;
    EXPECT_FALSE(s.unit.empty()) << s.key;
    EXPECT_FALSE(s.description.empty()) << s.key;
  }
  EXPECT_NO_THROW(validate(config));
  EXPECT_EQ(config.depth.image.width, 320);
  EXPECT_EQ(config.grey.image.width, 320);
  EXPECT_DOUBLE_EQ(config.depth.min_range_m, 0.25);
}

TEST(CameraConfig, ParamsBindToTheConfigFields) {
  ParamSet params;
  RgbdCameraConfig config;
  declare_params(params, config);
  params.set("camera.depth.max_range", 5.0);
  params.set("camera.grey.blur_subframes", 5);
  EXPECT_DOUBLE_EQ(config.depth.max_range_m, 5.0);
  EXPECT_EQ(config.grey.blur_subframes, 5);
  EXPECT_THROW(params.set("camera.depth.min_range", 3.0), std::invalid_argument);
}

TEST(CameraConfig, ValidateNamesTheKeysOfAnInconsistentPair) {
  RgbdCameraConfig config;
  config.depth.min_range_m = 2.0;
  config.depth.max_range_m = 1.0;
  try {
    validate(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.depth.min_range"), std::string::npos);
  }
}

TEST(CameraConfig, IntrinsicsSpanTheFieldOfView) {
  PinholeConfig image;
  image.width = 320;
  image.height = 240;
  image.hfov_rad = 70.0 * M_PI / 180.0;
  const CameraIntrinsics k = make_intrinsics(image);
  // The outer pixel edges (-0.5 and W-0.5) sit at +-hfov/2.
  EXPECT_NEAR(2.0 * std::atan((k.width - 0.5 - k.cx) / k.fx), image.hfov_rad, 1e-12);
  EXPECT_DOUBLE_EQ(k.cx, 159.5);
  EXPECT_DOUBLE_EQ(k.cy, 119.5);
}

TEST(CameraConfig, DefaultMountLooksForwardAlongBodyX) {
  const CameraExtrinsics e = make_extrinsics(CameraMountConfig{});
  EXPECT_TRUE(e.R_body_cam.col(2).isApprox(Vec3::UnitX()));   // optical z = body forward
  EXPECT_TRUE(e.R_body_cam.col(0).isApprox(-Vec3::UnitY()));  // optical x = body right
  EXPECT_TRUE(e.R_body_cam.col(1).isApprox(-Vec3::UnitZ()));  // optical y = body down
  EXPECT_NEAR(e.R_body_cam.determinant(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.p_body_cam.x(), 0.10);
}

TEST(CameraConfig, PitchDownTiltsTheOpticalAxisBelowTheHorizon) {
  CameraMountConfig mount;
  mount.pitch_down_rad = 0.3;
  const Vec3 z_body = make_extrinsics(mount).R_body_cam.col(2);
  EXPECT_NEAR(z_body.z(), -std::sin(0.3), 1e-12);
  EXPECT_NEAR(z_body.x(), std::cos(0.3), 1e-12);
}

}  // namespace
}  // namespace tunnelfly::sim
