// GIVEN the mapping pipeline (mapper on its own thread, one frame in flight) WHEN frames of a
// square tube are submitted THEN planning sees a frame only after the next hand-over, the threaded
// and inline modes publish identical fields, and transport updates include the frame in flight.
#include "vehicle/mapping/mapping_pipeline.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "tests/unit/mapping/synthetic_depth.h"

namespace tunnelfly::mapping {
namespace {

using testing::depth_intrinsics_320x240;
using testing::forward_camera;
using testing::render_depth;
using testing::square_tube;
using testing::yaw_pitch;

constexpr double kHalfWidth = 0.37;

void submit_at(MappingPipeline* pipeline, double x, double yaw) {
  const Vec3 p(x, 0.0, 0.0);
  const Quat q = yaw_pitch(yaw, 0.0);
  pipeline->submit(render_depth(square_tube(kHalfWidth, -1.0, 7.0), depth_intrinsics_320x240(),
                                forward_camera(), p, q),
                   p, q);
}

MapperConfig with_worker(int worker_thread) {
  MapperConfig c;
  c.worker_thread = worker_thread;
  return c;
}

TEST(MappingPipeline, PlanningSeesAFrameOnlyAfterTheNextHandOver) {
  MappingPipeline pipeline(with_worker(1));
  const Vec3 probe(1.0, 0.0, 0.0);  // on the tube axis, 0.37 m from every wall
  submit_at(&pipeline, 0.0, 0.0);
  EXPECT_FALSE(pipeline.distance_field().is_known(probe)) << "published before the hand-over";
  pipeline.hand_over();
  ASSERT_TRUE(pipeline.distance_field().is_known(probe));
  EXPECT_NEAR(pipeline.distance_field().distance(probe), kHalfWidth, 0.05);
  EXPECT_EQ(pipeline.take_timings().size(), 1u);
  EXPECT_TRUE(pipeline.take_timings().empty()) << "timings are handed out once";
  pipeline.hand_over();  // idle: no-op
  EXPECT_EQ(pipeline.stats().frames, 1);
}

TEST(MappingPipeline, AFrameIsHandedOverAtTheNextSubmitOrTheSecondIdleTick) {
  MappingPipeline pipeline(with_worker(1));
  const Vec3 probe(1.0, 0.0, 0.0);
  submit_at(&pipeline, 0.0, 0.0);
  pipeline.idle_tick();
  EXPECT_FALSE(pipeline.distance_field().is_known(probe)) << "handed over after one idle tick";
  pipeline.idle_tick();
  EXPECT_TRUE(pipeline.distance_field().is_known(probe));
  EXPECT_EQ(pipeline.stats().frames, 1);
  submit_at(&pipeline, 0.1, 0.0);
  submit_at(&pipeline, 0.2, 0.0);  // hands the second frame over before taking the third
  EXPECT_EQ(pipeline.stats().frames, 2);
}

// Compares the two published fields on a grid across the tube.
void expect_same_field(const MappingPipeline& a, const MappingPipeline& b, int frame) {
  for (double x = 0.0; x < 3.0; x += 0.13) {
    for (double y = -0.3; y <= 0.3; y += 0.07) {
      const Vec3 p(x, y, 0.05);
      ASSERT_EQ(a.distance_field().is_known(p), b.distance_field().is_known(p)) << frame;
      ASSERT_EQ(a.distance_field().distance(p), b.distance_field().distance(p))
          << "frame " << frame << " at " << p.transpose();
    }
  }
}

TEST(MappingPipeline, ThreadedAndInlineModesPublishTheSameFieldAtEveryStep) {
  MappingPipeline threaded(with_worker(1));
  MappingPipeline inline_mode(with_worker(0));
  for (int i = 0; i < 6; ++i) {
    for (MappingPipeline* p : {&threaded, &inline_mode}) submit_at(p, 0.1 * i, 0.03 * (i % 3 - 1));
    expect_same_field(threaded, inline_mode, i);  // inline must not publish at submit either
    if (i % 2 == 1) {
      for (MappingPipeline* p : {&threaded, &inline_mode}) p->idle_tick();
      expect_same_field(threaded, inline_mode, i);
    }
  }
  threaded.hand_over();
  inline_mode.hand_over();
  expect_same_field(threaded, inline_mode, 6);
  EXPECT_TRUE(threaded.distance_field().is_known(Vec3(1.0, 0.0, 0.0)));
}

// GIVEN a malformed frame (fewer depth values than pixels) WHEN it is inserted, on the worker or
// inline, THEN the error naming the input reaches the caller at the hand-over (not at submit, in
// either mode), and the pipeline still works.
TEST(MappingPipeline, AnInsertErrorIsRethrownAtTheHandOverInBothModes) {
  for (int worker : {1, 0}) {
    MappingPipeline pipeline(with_worker(worker));
    DepthFrame bad = render_depth(square_tube(kHalfWidth, -1.0, 7.0), depth_intrinsics_320x240(),
                                  forward_camera(), Vec3::Zero(), Quat::Identity());
    bad.depth_m.resize(10);
    EXPECT_NO_THROW(pipeline.submit(std::move(bad), Vec3::Zero(), Quat::Identity())) << worker;
    try {
      pipeline.hand_over();
      ADD_FAILURE() << "no error, worker_thread " << worker;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("depth_m"), std::string::npos) << e.what();
    }
    submit_at(&pipeline, 0.0, 0.0);
    pipeline.hand_over();
    EXPECT_TRUE(pipeline.distance_field().is_known(Vec3(1.0, 0.0, 0.0))) << worker;
  }
}

TEST(MappingPipeline, TransportUpdatesIncludeTheFrameInFlight) {
  MappingPipeline pipeline(with_worker(1));
  submit_at(&pipeline, 0.0, 0.0);
  const map_codec::MapUpdate update = pipeline.next_map_update(false);
  EXPECT_TRUE(update.full);
  EXPECT_FALSE(pipeline.settled_mapper().occupied_centers().empty());
  EXPECT_FALSE(pipeline.distance_field().is_known(Vec3(1.0, 0.0, 0.0)))
      << "a transport update must not publish the planning snapshot";
}

}  // namespace
}  // namespace tunnelfly::mapping
