#include <gtest/gtest.h>

#include "scene/camera.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

// The pixel filters' samples: u on a fine grid mapped by filterOffset must spread like the
// filter's weights (the share in each of 40 bins across its support within 0.2% of the
// filter's own), stay in [-radius, radius] and rise with u; the box is the pixel's area.
TEST(Camera, PixelFilterSamplesFollowTheFilter) {
  struct Case {
    PixelFilter f;
    float param, radius;
  };
  for (Case k : {Case{PixelFilter::Gaussian, 0.5f, 2.f}, Case{PixelFilter::Gaussian, 0.5f, 1.5f},
                 Case{PixelFilter::Tent, 0.f, 1.f}, Case{PixelFilter::Tent, 0.f, 2.5f}}) {
    SCOPED_TRACE(int(k.f) * 100 + int(k.radius * 10));
    Camera c = Camera::lookAt(Vec3f{0, -4, 0}, Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, 45.f, 200, 100);
    setPixelFilter(c, k.f, k.param, k.radius);
    const int bins = 40, n = 400000;
    std::vector<double> got(bins, 0.0), want(bins, 0.0);
    float last = -1e9f;
    for (int i = 0; i < n; ++i) {
      float x = c.filterOffset((float(i) + 0.5f) / float(n));
      ASSERT_GE(x, -k.radius);
      ASSERT_LE(x, k.radius);
      ASSERT_GE(x, last);
      last = x;
      got[size_t(std::min(bins - 1, int((x + k.radius) / (2.f * k.radius) * bins)))] += 1.0 / n;
    }
    double total = 0.0;
    for (int b = 0; b < bins; ++b)
      for (int j = 0; j < 100; ++j) {  // the weights integrated over the bin (midpoints)
        float x = -k.radius + 2.f * k.radius * (float(b) + (float(j) + 0.5f) / 100.f) / float(bins);
        double w = pixelFilterWeight(k.f, k.param, k.radius, x);
        want[size_t(b)] += w;
        total += w;
      }
    for (int b = 0; b < bins; ++b) EXPECT_NEAR(got[size_t(b)], want[size_t(b)] / total, 0.002) << "bin " << b;
  }
  // The box: the point u of the pixel, exactly as before the filters.
  Camera c = Camera::lookAt(Vec3f{0, -4, 0}, Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, 45.f, 200, 100);
  Ray r = c.pixelRay(30, 70, Vec2f{0.25f, 0.75f});
  Vec3f d = c.direction(30.25f, 70.75f);
  EXPECT_EQ(r.d.x, d.x);
  EXPECT_EQ(r.d.z, d.z);
  // A Gaussian's u = 0.5 is the pixel's centre.
  setPixelFilter(c, PixelFilter::Gaussian, 0.5f, 2.f);
  EXPECT_NEAR(c.filterOffset(0.5f), 0.f, 1e-4f);
}

// The filters' formulas by value (Mitsuba's): the Gaussian exp(-x^2 / 2 s^2) less its value at
// 4 s, the tent 1 - |x| / r; the Gaussian's samples spread with a standard deviation of 0.4986
// (its continuous one, s = 0.5 windowed at 2).
TEST(Camera, PixelFilterWeightsAndSpread) {
  EXPECT_NEAR(pixelFilterWeight(PixelFilter::Gaussian, 0.5f, 2.f, 0.5f), std::exp(-0.5) - std::exp(-8.0), 1e-6);
  EXPECT_NEAR(pixelFilterWeight(PixelFilter::Gaussian, 0.5f, 2.f, 0.f), 1.0 - std::exp(-8.0), 1e-6);
  EXPECT_EQ(pixelFilterWeight(PixelFilter::Gaussian, 0.5f, 2.f, 2.1f), 0.f);
  EXPECT_NEAR(pixelFilterWeight(PixelFilter::Tent, 0.f, 1.f, -0.25f), 0.75f, 1e-6f);
  EXPECT_EQ(pixelFilterWeight(PixelFilter::Tent, 0.f, 1.f, 1.5f), 0.f);
  Camera c = Camera::lookAt(Vec3f{0, -4, 0}, Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, 45.f, 200, 100);
  setPixelFilter(c, PixelFilter::Gaussian, 0.5f, 2.f);
  double m2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) m2 += double(sqr(c.filterOffset((float(i) + 0.5f) / float(n)))) / n;
  EXPECT_NEAR(std::sqrt(m2), 0.4986, 0.006);
}

// With samples kept on the film (Mitsuba's default), a pixel near the image's edge draws its
// filter cut off there: pixel 0's samples never leave the film and spread like the filter on
// [-0.5, 2] (bins within 0.003); a pixel farther in than the radius is untouched.
TEST(Camera, PixelFilterStaysOnTheFilmWhereAsked) {
  Camera c = Camera::lookAt(Vec3f{0, -4, 0}, Vec3f{0, 0, 0}, Vec3f{0, 0, 1}, 45.f, 200, 100);
  setPixelFilter(c, PixelFilter::Gaussian, 0.5f, 2.f);
  c.filterInFilm = true;
  const int bins = 25, n = 200000;
  std::vector<double> got(bins, 0.0), want(bins, 0.0);
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    float x = c.filterOffsetOnAxis((float(i) + 0.5f) / float(n), 0.5f, 200);
    ASSERT_GE(x, -0.5f);
    ASSERT_LE(x, 2.f);
    got[size_t(std::min(bins - 1, int((x + 0.5f) / 2.5f * bins)))] += 1.0 / n;
  }
  for (int b = 0; b < bins; ++b)
    for (int j = 0; j < 100; ++j) {
      double w = pixelFilterWeight(c.filter, c.filterParam, c.filterRadius, -0.5f + 2.5f * (float(b) + (float(j) + 0.5f) / 100.f) / bins);
      want[size_t(b)] += w;
      total += w;
    }
  for (int b = 0; b < bins; ++b) EXPECT_NEAR(got[size_t(b)], want[size_t(b)] / total, 0.003) << "bin " << b;
  // The far edge too; inside, the same offsets as without the cut.
  for (float u : {0.01f, 0.3f, 0.99f}) {
    EXPECT_LE(c.filterOffsetOnAxis(u, 199.5f, 200), 0.5f);
    EXPECT_EQ(c.filterOffsetOnAxis(u, 50.5f, 200), c.filterOffset(u));
  }
  c.filterInFilm = false;
  EXPECT_EQ(c.filterOffsetOnAxis(0.01f, 0.5f, 200), c.filterOffset(0.01f));
  EXPECT_LT(c.filterOffset(0.01f), -0.5f);  // leaves the film
}

}  // namespace
}  // namespace plc
