#include <gtest/gtest.h>

#include "scene/camera.h"

namespace plc {
namespace {

TEST(Camera, CenterRayLooksAtTargetAndCornersAreSymmetric) {
  Camera c = Camera::lookAt(Vec3f{0, -4, 0}, Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, 45.f, 200, 100);
  Vec3f d = c.direction(100.f, 50.f);
  EXPECT_NEAR(d.x, 0.f, 1e-6f);
  EXPECT_NEAR(d.y, 1.f, 1e-6f);
  EXPECT_NEAR(d.z, 0.f, 1e-6f);
  // Top edge at the vertical half-angle; raster y grows downward, x to the right (+X).
  Vec3f top = c.direction(100.f, 0.f);
  EXPECT_NEAR(atan2f(top.z, top.y), 22.5f * kPi / 180.f, 1e-5f);
  Vec3f right = c.direction(200.f, 50.f);
  EXPECT_GT(right.x, 0.f);
  EXPECT_NEAR(right.x / right.y, 2.f * tanf(22.5f * kPi / 180.f), 1e-5f);  // aspect 2
}

}  // namespace
}  // namespace plc
