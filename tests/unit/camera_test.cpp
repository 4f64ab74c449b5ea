#include <gtest/gtest.h>

#include "scene/camera.h"

#include <algorithm>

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

// A thin lens: every ray of a pixel point leaves the aperture disk and meets the pinhole ray
// of that point on the plane in focus; a radius of 0 is the pinhole, drawing no numbers.
TEST(Camera, ThinLensRaysMeetOnThePlaneInFocus) {
  Camera c = Camera::lookAt(Vec3f{0, -4, 0}, Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, 45.f, 200, 100);
  Ray pin = c.pixelRay(30, 70, Vec2f{0.25f, 0.75f});
  Pcg32 a = makeRng(3, 1), b = makeRng(3, 1);
  Ray same = c.pixelRay(30, 70, Vec2f{0.25f, 0.75f}, a);
  EXPECT_EQ(same.d.x, pin.d.x);
  EXPECT_EQ(a.next(), b.next());  // the pinhole drew nothing
  c.lensRadius = 0.2f;
  c.focusDistance = 3.f;
  Vec3f focus = pin.o + pin.d * (3.f / dot(pin.d, c.forward));
  Pcg32 rng = makeRng(4, 1);
  float widest = 0.f;
  for (int i = 0; i < 1000; ++i) {
    Ray r = c.pixelRay(30, 70, Vec2f{0.25f, 0.75f}, rng);
    Vec3f off = r.o - c.eye;
    EXPECT_LE(length(off), 0.2f * (1 + 1e-5f));
    EXPECT_NEAR(dot(off, c.forward), 0.f, 1e-6f);  // on the aperture's plane
    widest = std::max(widest, length(off));
    // The ray reaches the focal point: its distance from the ray is 0.
    Vec3f v = focus - r.o;
    EXPECT_NEAR(length(v - r.d * dot(v, r.d)), 0.f, 2e-5f);
  }
  EXPECT_GT(widest, 0.18f);
}

}  // namespace
}  // namespace plc
