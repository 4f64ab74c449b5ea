// Adaptive camera samples (render/adaptive.h): the per-pixel counts from a pilot's variances
// and costs. Neyman allocation: n proportional to s / sqrt(c), the uniform count's cost kept,
// every count within its bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "render/adaptive.h"

namespace plc {
namespace {

constexpr int kW = 40, kH = 30;

std::vector<PilotPixel> uniformPilot(float variance, float rays) {
  return std::vector<PilotPixel>(size_t(kW * kH), PilotPixel{variance, rays});
}

TEST(AdaptiveSamples, UniformPilotGivesEveryPixelTheMeanCount) {
  SampleAllocation a{8, 2, 64};
  for (float v : {0.f, 0.3f, 7.f}) {
    std::vector<uint16_t> n = allocateSamples(uniformPilot(v, 5.f), kW, kH, a);
    ASSERT_EQ(n.size(), size_t(kW * kH));
    for (uint16_t k : n) EXPECT_EQ(k, 8) << "variance " << v;
  }
  // A pilot of the wrong size (none) leaves the uniform count.
  for (uint16_t k : allocateSamples({}, kW, kH, a)) EXPECT_EQ(k, 8);
}

// The left half has 16 times the right half's variance at the same cost: 4 times the samples
// (away from the seam, where the 3x3 average mixes them), and the cost is the uniform one.
TEST(AdaptiveSamples, SamplesFollowTheStandardDeviation) {
  std::vector<PilotPixel> p = uniformPilot(0.01f, 3.f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW / 2; ++x) p[size_t(y * kW + x)].variance = 0.16f;
  std::vector<uint16_t> n = allocateSamples(p, kW, kH, SampleAllocation{8, 1, 64});
  // n_left = 4 n_right, (n_left + n_right) / 2 = 8 (the seam's columns aside): 12.8 and 3.2.
  EXPECT_EQ(n[size_t(5 * kW + 3)], 13);
  EXPECT_EQ(n[size_t(5 * kW + kW - 3)], 3);
  for (int y = 0; y < kH; ++y) {
    EXPECT_GE(n[size_t(y * kW + kW / 2 - 1)], n[size_t(y * kW + kW / 2)]);  // the seam: averaged, still ordered
  }
}

// At equal variance, a pixel whose samples cost 4 times as much takes half the samples.
TEST(AdaptiveSamples, CostlySamplesTakeFewer) {
  std::vector<PilotPixel> p = uniformPilot(0.2f, 1.f);  // cost 5 (rays + 4)
  for (int y = 0; y < kH / 2; ++y)
    for (int x = 0; x < kW; ++x) p[size_t(y * kW + x)].raysPerSample = 16.f;  // cost 20
  std::vector<uint16_t> n = allocateSamples(p, kW, kH, SampleAllocation{16, 1, 256});
  int top = n[size_t(3 * kW + 10)], bottom = n[size_t((kH - 3) * kW + 10)];
  EXPECT_NEAR(double(bottom) / double(top), 2.0, 0.15) << top << " " << bottom;
}

// At equal variance and cost, a pixel 4 times as bright takes half the samples with the
// default weight (error against the square root of the brightness), as many with brightness 0
// (the mean squared error), a quarter with 2 (relative error).
TEST(AdaptiveSamples, BrightPixelsTakeFewerByTheWeight) {
  std::vector<PilotPixel> p = uniformPilot(0.2f, 6.f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) p[size_t(y * kW + x)].luminance = x < kW / 2 ? 4.f : 1.f;
  for (float power : {0.f, 1.f, 2.f}) {
    SampleAllocation a{16, 1, 256};
    a.brightness = power;
    std::vector<uint16_t> n = allocateSamples(p, kW, kH, a);
    int bright = n[size_t(5 * kW + 3)], dark = n[size_t(5 * kW + kW - 3)];
    // e (1% of the mean luminance, 2.5) moves the ratio by under 1%.
    EXPECT_NEAR(double(bright) / double(dark), std::pow(4.0, -0.5 * power), 0.06) << "power " << power << ": " << bright << " " << dark;
  }
}

// Random pilots: every count within [min, max], and the cost sum_p n_p c_p that of the uniform
// count but for the counts' rounding to integers (0.2% here).
TEST(AdaptiveSamples, BoundsAndBudgetHold) {
  Pcg32 rng;
  rng.seed(7, 3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<PilotPixel> p(size_t(kW * kH));
    for (PilotPixel& q : p) {
      float u = rng.next();
      q.variance = u < 0.3f ? 0.f : std::pow(10.f, 4.f * rng.next() - 3.f);
      q.raysPerSample = 20.f * rng.next();
      q.luminance = rng.next() < 0.5f ? 0.f : std::pow(10.f, 3.f * rng.next() - 2.f);
    }
    if (trial == 0) p[5].variance = NAN;  // ignored, not spread
    SampleAllocation a{8, 2, 64};
    std::vector<uint16_t> n = allocateSamples(p, kW, kH, a);
    double spent = 0.0, uniform = 0.0;
    int lowest = 1 << 20, highest = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      double c = 4.0 + p[i].raysPerSample;
      spent += n[i] * c;
      uniform += a.spp * c;
      lowest = std::min(lowest, int(n[i]));
      highest = std::max(highest, int(n[i]));
    }
    EXPECT_GE(lowest, a.minSpp);
    EXPECT_LE(highest, a.maxSpp);
    EXPECT_LT(lowest, a.spp);
    EXPECT_GT(highest, a.spp);
    EXPECT_NEAR(spent, uniform, 0.005 * uniform) << "trial " << trial;
  }
}

}  // namespace
}  // namespace plc
