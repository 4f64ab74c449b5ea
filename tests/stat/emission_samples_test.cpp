// Emission samples (LightcutsSettings::emissionSamples): in pixels where the camera sees an
// emitter's or the sky's edge, extra camera rays that count only what they see directly. The
// scene: one emissive square facing a pinhole camera, parallel to the film and nothing else, so
// that a pixel's exact value is Le times the share of the pixel that the square covers (its
// image is a rectangle in raster space), and nothing reflects light. Its sky variant: a black
// square before a uniform sky of radiance Le, the pixel Le times the share it leaves uncovered.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "accel/tracer.h"
#include "render/lightcuts_renderer.h"
#include "render/path_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

constexpr int kSize = 24;
constexpr float kLe = 10.f;
// The square [-h, h]^2 at z = 0, facing the camera at z = d (fov 40 degrees).
constexpr double kHalf = 0.37, kDistance = 3.0, kFovY = 40.0;

std::string emitterScene(const test::TempDir& dir, bool sky = false) {
  test::writeFile(dir.file("sq.obj"), fmt::format("mtllib sq.mtl\nv {0} {0} 0\nv {1} {0} 0\nv {1} {1} 0\nv {0} {1} 0\n"
                                                  "usemtl light\nf 1 2 3\nf 1 3 4\n",
                                                  -kHalf, kHalf));
  test::writeFile(dir.file("sq.mtl"), sky ? "newmtl light\nKd 0 0 0\n" : fmt::format("newmtl light\nKd 0 0 0\nKe {0} {0} {0}\n", kLe));
  test::writeFile(dir.file("sq.json"), fmt::format(R"({{
    "camera": {{"eye": [0.05, 0.02, {}], "target": [0.05, 0.02, 0], "up": [0, 1, 0], "fov_y": {}, "width": {}, "height": {}}},
    "meshes": [{{"obj": "sq.obj"}}]{}
  }})",
                                                   kDistance, kFovY, kSize, kSize,
                                                   sky ? fmt::format(R"(, "lights": [{{"type": "environment", "radiance": [{0}, {0}, {0}]}}])", kLe) : ""));
  return dir.file("sq.json");
}

// The share of pixel (x, y) that the square covers: its raster rectangle (the camera looks down
// -z with +y up, so raster x grows with world x and raster y falls with world y).
double coverage(int x, int y) {
  const double t = std::tan(kFovY * M_PI / 360.0), half = kSize / 2.0;
  auto rx = [&](double wx) { return (wx - 0.05) / (kDistance * t) * half + half; };
  auto ry = [&](double wy) { return half - (wy - 0.02) / (kDistance * t) * half; };
  double x0 = rx(-kHalf), x1 = rx(kHalf), y0 = ry(kHalf), y1 = ry(-kHalf);
  double ox = std::max(0.0, std::min(x1, x + 1.0) - std::max(x0, double(x)));
  double oy = std::max(0.0, std::min(y1, y + 1.0) - std::max(y0, double(y)));
  return ox * oy;
}

struct PixelStats {
  std::vector<double> sum, sum2;
  int n = 0;
};

PixelStats iterate(const Scene& scene, int emissionSamples, int iterations, uint64_t seed,
                   std::vector<uint8_t>* marked = nullptr, int spp = 1) {
  Tracer tracer(scene);
  LightcutsSettings ls;
  ls.vpls = 200;
  ls.spp = spp;
  ls.adaptive = spp > 1;  // as plc render does
  ls.seed = seed;
  ls.emissionSamples = emissionSamples;
  LightcutsRenderer r(scene, tracer, ls);
  if (marked) *marked = r.emissionPixelMask();
  PixelStats p;
  p.sum.assign(kSize * kSize, 0.0);
  p.sum2.assign(kSize * kSize, 0.0);
  for (int i = 0; i < iterations; ++i) {
    Image img = r.renderPass(i).image;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        double v = img.at(x, y).r;
        p.sum[size_t(y * kSize + x)] += v;
        p.sum2[size_t(y * kSize + x)] += v * v;
      }
  }
  p.n = iterations;
  return p;
}

TEST(EmissionSamples, TheEmittersEdgesAreMarkedNotItsInside) {
  test::TempDir dir;
  Scene scene = loadScene(emitterScene(dir)).scene;
  std::vector<uint8_t> marked;
  iterate(scene, 16, 0, 1, &marked);
  ASSERT_EQ(marked.size(), size_t(kSize * kSize));
  int edges = 0, inside = 0;
  auto partial = [](int x, int y) { return coverage(x, y) > 0.0 && coverage(x, y) < 1.0; };
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      // Every pixel the square's edge crosses; none farther than one pixel from such a pixel,
      // inside the square (uniform light: nothing to resolve) or outside.
      bool near = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) near |= partial(x + dx, y + dy);
      if (partial(x, y)) {
        ++edges;
        EXPECT_TRUE(marked[size_t(y * kSize + x)]) << x << " " << y;
      }
      if (!near) {
        EXPECT_FALSE(marked[size_t(y * kSize + x)]) << x << " " << y;
        inside += coverage(x, y) == 1.0;
      }
    }
  EXPECT_GT(edges, 20);
  EXPECT_GT(inside, 10);
}

// Over 512 iterations with and without 32 emission samples, the edge pixels' means against
// their exact value, and their variances. `sky`: the black square before the sky.
void checkEdges(bool sky) {
  test::TempDir dir;
  Scene scene = loadScene(emitterScene(dir, sky)).scene;
  auto exact = [sky](double c) { return kLe * (sky ? 1.0 - c : c); };
  const int iterations = 512;
  PixelStats off = iterate(scene, 0, iterations, 5), on = iterate(scene, 32, iterations, 12);
  double varOff = 0, varOn = 0, chi2 = 0;
  int edges = 0;
  for (int i = 0; i < kSize * kSize; ++i) {
    double c = coverage(i % kSize, i / kSize);
    if (!(c > 0.02 && c < 0.98)) continue;
    ++edges;
    auto var = [&](const PixelStats& p) { return (p.sum2[size_t(i)] - p.sum[size_t(i)] * p.sum[size_t(i)] / p.n) / (p.n - 1); };
    varOff += var(off);
    varOn += var(on);
    // Unbiased: the mean against the exact value, in standard errors.
    double meanOn = on.sum[size_t(i)] / on.n, se = std::sqrt(std::max(var(on), 1e-12) / on.n);
    double z = (meanOn - exact(c)) / se;
    chi2 += z * z;
    EXPECT_LT(std::fabs(z), 5.0) << "pixel " << i % kSize << " " << i / kSize << ": " << meanOn << " against "
                                 << exact(c) << " +- " << se;
  }
  ASSERT_GT(edges, 10);
  testing::Test::RecordProperty(sky ? "sky_edge_variance" : "edge_variance", fmt::format("off {:.4g}, on {:.4g}, chi2/edges {:.3f}", varOff, varOn, chi2 / edges));
  // One camera sample per pixel against 33 (1 + 32, stratified): well over 10 times less.
  EXPECT_LT(varOn * 10.0, varOff);
  // The z-scores' mean square is about one: 0.6 to 1.3 over seeds at this size (and 0.83,
  // 0.97 at 16384 iterations: no bias), its standard deviation about 0.25.
  EXPECT_LT(chi2 / edges, 2.0);
  // Off, the edge pixels converge to the same values (a coarser check: more noise).
  for (int i = 0; i < kSize * kSize; ++i) {
    double c = coverage(i % kSize, i / kSize);
    if (!(c > 0.02 && c < 0.98)) continue;
    double m = off.sum[size_t(i)] / off.n;
    double se = std::sqrt(kLe * kLe * c * (1 - c) / off.n);  // a Bernoulli of coverage c per iteration
    EXPECT_LT(std::fabs(m - exact(c)), 5.0 * se) << i % kSize << " " << i / kSize;
  }
}

TEST(EmissionSamples, EdgesConvergeToTheCoverageWithLessNoise) { checkEdges(false); }

TEST(EmissionSamples, TheSkysEdgesConvergeToTheUncoveredShareWithLessNoise) { checkEdges(true); }

TEST(EmissionSamples, AutomaticCountFollowsTheMarkedShare) {
  // The default: as many samples as camera samples over marked pixels, at most 64. Here the
  // square's edges and their neighbours are about a sixth of the 576 pixels at 1 spp: 576 /
  // marked per pixel.
  test::TempDir dir;
  Scene scene = loadScene(emitterScene(dir)).scene;
  Tracer tracer(scene);
  LightcutsSettings ls;
  ls.vpls = 200;
  LightcutsRenderer r(scene, tracer, ls);
  r.renderPass(0);
  const IterationStats& st = r.lastStats();
  ASSERT_GT(st.emissionPixels, 0u);
  int expected = int(std::min<uint64_t>(64, uint64_t(kSize * kSize) / st.emissionPixels));
  EXPECT_EQ(st.emissionRays, st.emissionPixels * uint64_t(expected));
  ls.emissionSamples = 0;
  LightcutsRenderer none(scene, tracer, ls);
  none.renderPass(0);
  EXPECT_EQ(none.lastStats().emissionRays, 0u);
  EXPECT_TRUE(none.emissionPixelMask().empty());
}

// The share of pixel (x, y)'s filter (the scene camera's) that the square covers: the filter
// is separable and the square a raster rectangle, so it is the product of the two axes'
// shares, integrated here with the filter's weights.
double filteredCoverage(const Camera& cam, int x, int y) {
  const double t = std::tan(kFovY * M_PI / 360.0), half = kSize / 2.0;
  auto rx = [&](double wx) { return (wx - 0.05) / (kDistance * t) * half + half; };
  auto ry = [&](double wy) { return half - (wy - 0.02) / (kDistance * t) * half; };
  auto share = [&](double centre, double lo, double hi) {
    const int n = 4000;
    const double r = cam.filterRadius;
    double in = 0.0, all = 0.0;
    for (int i = 0; i < n; ++i) {
      double o = -r + 2.0 * r * (i + 0.5) / n;
      double w = pixelFilterWeight(cam.filter, cam.filterParam, cam.filterRadius, float(o));
      all += w;
      if (centre + o > lo && centre + o < hi) in += w;
    }
    return in / all;
  };
  return share(x + 0.5, rx(-kHalf), rx(kHalf)) * share(y + 0.5, ry(kHalf), ry(-kHalf));
}

// A Gaussian (Mitsuba's: standard deviation 0.5, to 2 pixels) and a tent of radius 1.5 spread
// the square's edges over the pixels their filters reach: progressive lightcuts (4 camera
// samples a pixel, adaptive, with its emission samples) and the path tracer converge to the filtered coverage in every pixel near
// an edge, and far from the box's coverage, which these images must tell apart.
TEST(PixelFilter, EdgesConvergeToTheFilteredCoverage) {
  test::TempDir dir;
  for (PixelFilter f : {PixelFilter::Gaussian, PixelFilter::Tent}) {
    Scene scene = loadScene(emitterScene(dir)).scene;
    if (f == PixelFilter::Gaussian) setPixelFilter(scene.camera, f, 0.5f, 2.f);
    else setPixelFilter(scene.camera, f, 0.f, 1.5f);
    Tracer tracer(scene);
    const int passes = 256;
    PixelStats lc = iterate(scene, -1, passes, 7, nullptr, 4), pt;  // 4 camera samples, adaptive
    PathRenderer path(scene, tracer, PathSettings{}, 4, 9);
    pt.sum.assign(kSize * kSize, 0.0);
    pt.sum2.assign(kSize * kSize, 0.0);
    pt.n = passes;
    for (int k = 0; k < passes; ++k) {
      Image img = path.renderPass(k).image;
      for (int i = 0; i < kSize * kSize; ++i) {
        double v = img.at(i % kSize, i / kSize).r;
        pt.sum[size_t(i)] += v;
        pt.sum2[size_t(i)] += v * v;
      }
    }
    for (const PixelStats* p : {&lc, &pt}) {
      SCOPED_TRACE(std::string(f == PixelFilter::Gaussian ? "gaussian, " : "tent, ") + (p == &lc ? "lightcuts" : "path"));
      double chi2 = 0.0, chi2Box = 0.0;
      int edges = 0;
      for (int i = 0; i < kSize * kSize; ++i) {
        const int x = i % kSize, y = i / kSize;
        double c = filteredCoverage(scene.camera, x, y);
        if (!(c > 0.02 && c < 0.98)) continue;
        ++edges;
        double mean = p->sum[size_t(i)] / p->n;
        double var = (p->sum2[size_t(i)] - p->sum[size_t(i)] * mean) / (p->n - 1);
        double se = std::sqrt(std::max(var, 1e-12) / p->n);
        double z = (mean - kLe * c) / se, zBox = (mean - kLe * coverage(x, y)) / se;
        chi2 += z * z;
        chi2Box += zBox * zBox;
        EXPECT_LT(std::fabs(z), 5.0) << "pixel " << x << " " << y << ": " << mean << " against " << kLe * c << " +- " << se;
      }
      ASSERT_GT(edges, 20);
      EXPECT_LT(chi2 / edges, 2.0);
      EXPECT_GT(chi2Box / edges, 20.0);  // the box's coverage is far off
    }
  }
}

}  // namespace
}  // namespace plc
