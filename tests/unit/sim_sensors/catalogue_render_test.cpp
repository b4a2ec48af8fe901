// Every built-in world renders: the camera builds its scene from any World mesh.
#include <gtest/gtest.h>

#include "tests/unit/sim_sensors/sensor_test_util.h"

namespace tunnelfly::sim {
namespace {

TEST(CatalogueRender, EveryBuiltInWorldGivesDepthAndImageFromItsStartPose) {
  RgbdCameraConfig config;
  config.grey.blur_subframes = 1;
  config.grey.image.width = 320;  // smaller images: this test is about coverage, not detail
  config.grey.image.height = 240;
  config.grey.wall_texel_m = 0.02;  // coarse wall cache: quick to build
  for (const std::string& name : catalogue_names()) {
    SCOPED_TRACE(name);
    const World world(resolve_world(name));
    RgbdCamera camera(world, config, 1);
    const RigidBodyState start =
        test::body_at(world.spec().start_position, world.spec().start_yaw_rad);
    const DepthFrame depth = camera.render_depth(start, 0.0);
    const GreyFrame grey = camera.render_grey({start}, 0.0);
    size_t valid = 0;
    for (float z : depth.depth_m) valid += z > 0.0f;
    EXPECT_GT(valid, depth.depth_m.size() / 4);  // ground and (for tunnels) the entrance face
    double mean = 0;
    for (uint8_t p : grey.pixels) mean += p;
    mean /= double(grey.pixels.size());
    EXPECT_GT(mean, 20.0);
    EXPECT_LT(mean, 235.0);
  }
}

}  // namespace
}  // namespace tunnelfly::sim
