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

// The mean count (chooseSpp): per pixel, an iteration's variance V_c + s^2 / n and cost
// A + n C; the image's (V_c + S / K) (A + K C) is least at K = sqrt(S A / (V_c C)).
struct ChoiceInput {
  std::vector<PilotPixel> pilot = uniformPilot(2.f, 6.f);  // s^2 = 2, C = 6 + 4 a sample
  // Cut parts of luminance 1 and 1.5: V_c = 0.5^2 / 2 = 0.125; the first's 100 rays are A.
  std::vector<CutPilot> first = std::vector<CutPilot>(size_t(kW * kH), CutPilot{1.f, 100.f});
  std::vector<CutPilot> second = std::vector<CutPilot>(size_t(kW * kH), CutPilot{1.5f, 70.f});
  std::vector<uint16_t> counts = std::vector<uint16_t>(size_t(kW * kH), 8);
  ChoiceInput() {
    for (PilotPixel& q : pilot) q.luminance = 1.f;
  }
  SppChoice choose(double fixed = 0.0, float brightness = 0.f, int lo = 1, int hi = 64) const {
    return chooseSpp(pilot, first, second, counts, 8, kW, kH, brightness, fixed, lo, hi);
  }
};

TEST(ChosenSpp, LeastVarianceTimesCost) {
  const double n = double(kW * kH);
  ChoiceInput in;
  SppChoice c = in.choose();
  EXPECT_NEAR(c.cutVariance, 0.125 * n, 1e-6 * n);
  EXPECT_NEAR(c.sampleVariance, 2.0 * n, 1e-6 * n);
  EXPECT_NEAR(c.fixedCost, 100.0 * n, 1e-6 * n);
  EXPECT_NEAR(c.sampleCost, 10.0 * n, 1e-6 * n);
  // sqrt(2 * 100 / (0.125 * 10)) = 12.65; of the integers, 13 has the least variance times cost.
  EXPECT_EQ(c.spp, 13);
  auto objective = [](double k, double fixed) { return (0.125 + 2.0 / k) * (100.0 + fixed + 10.0 * k); };
  for (int k = 1; k <= 64; ++k) EXPECT_LE(objective(13, 0), objective(k, 0)) << k;
  // The VPLs' and trees' cost adds to the cuts': sqrt(2 * 400 / 1.25) = 25.3.
  SppChoice f = in.choose(300.0 * n);
  EXPECT_EQ(f.spp, 25);
  for (int k = 1; k <= 64; ++k) EXPECT_LE(objective(25, 300), objective(k, 300)) << k;
  // A uniform brightness weighs both parts alike: the same count.
  EXPECT_EQ(in.choose(0.0, 1.f).spp, 13);
  // Within the bounds.
  EXPECT_EQ(in.choose(0.0, 0.f, 16, 64).spp, 16);
  EXPECT_EQ(in.choose(0.0, 0.f, 1, 10).spp, 10);
}

// The samples' variance counts at the pilot's allocation: a pixel that had twice the mean count
// has half its sample variance per unit of K, and costs twice as much per unit.
TEST(ChosenSpp, TheAllocationsShapeIsCounted) {
  const double n = double(kW * kH);
  ChoiceInput in;
  for (size_t i = 0; i < in.counts.size(); ++i) in.counts[i] = i % 2 ? 16 : 4;  // u = 2 and 0.5
  SppChoice c = in.choose();
  EXPECT_NEAR(c.sampleVariance, n / 2 * (2.0 / 2.0 + 2.0 / 0.5), 1e-6 * n);
  EXPECT_NEAR(c.sampleCost, n / 2 * (10.0 * 2.0 + 10.0 * 0.5), 1e-6 * n);
  EXPECT_EQ(c.spp, int(std::lround(std::sqrt(c.sampleVariance * c.fixedCost / (c.cutVariance * c.sampleCost)))));
}

// Where the cut never varies the samples are all the noise (the most); where the samples never
// vary, the cuts are (the fewest). A pixel whose cut is not finite counts for nothing.
TEST(ChosenSpp, OnePartWithoutVariance) {
  ChoiceInput still;
  for (CutPilot& c : still.second) c.luminance = 1.f;
  EXPECT_EQ(still.choose(0.0, 0.f, 4, 64).spp, 64);
  ChoiceInput quiet;
  for (PilotPixel& q : quiet.pilot) q.variance = 0.f;
  EXPECT_EQ(quiet.choose(0.0, 0.f, 4, 64).spp, 4);
  ChoiceInput odd;
  odd.second[7].luminance = NAN;
  odd.pilot[9].variance = INFINITY;
  SppChoice c = odd.choose();
  EXPECT_TRUE(std::isfinite(c.cutVariance) && std::isfinite(c.sampleVariance));
  EXPECT_EQ(c.spp, 13);
  // Inputs of the wrong size: the pilot's count, within the bounds.
  EXPECT_EQ(chooseSpp({}, {}, {}, {}, 8, kW, kH, 0.f, 0.0, 4, 64).spp, 8);
  // Where the sum is out of range, the bound: Vc near 0 is the largest count, as Vc = 0 is.
  ChoiceInput tiny;
  for (CutPilot& c : tiny.first) c.luminance = 0.f;
  for (CutPilot& c : tiny.second) c.luminance = 1e-20f;  // K about 1e30
  for (PilotPixel& q : tiny.pilot) q.variance = 1e19f;
  EXPECT_EQ(tiny.choose(0.0, 0.f, 4, 64).spp, 64);
}

// The compensation rays chosen with the count: per sample, s^2 = 2 at the pilot's 2 rays, of
// which v / 2 is what more rays average away; one more ray takes r rays, at the sample's cost
// per ray (10 / 6). (K, Kc) is the pair of least (V_c + S / K) (A + K C), S = 2 - v / 2 + v / Kc,
// C = 10 + (Kc - 2) r 10 / 6.
TEST(ChosenSpp, CompensationRaysWithTheCount) {
  ChoiceInput in;
  auto choose = [&in](float v, float r, int lo = 1, int hi = 8, float cov = 0.f) {
    std::vector<CompPilot> comp(in.pilot.size(), CompPilot{v, cov, r});
    CompChoiceInput c;
    c.pixels = &comp;
    c.kp = 2;
    c.lo = lo;
    c.hi = hi;
    return chooseSpp(in.pilot, in.first, in.second, in.counts, 8, kW, kH, 0.f, 0.0, 1, 64, c);
  };
  auto objective = [](int k, int kc, double v, double r) {
    const double S = std::max(0.0, 2.0 - v / 2.0) + v / kc, C = 10.0 + (kc - 2) * r * 10.0 / 6.0;
    return (0.125 + S / k) * (100.0 + k * C);
  };
  // Most of a sample's variance is its compensation's and a ray costs an eighth of a sample:
  // 5 rays, 7 samples, the least of every integer pair.
  SppChoice c = choose(3.2f, 1.2f);
  EXPECT_EQ(c.compensationSamples, 5);
  EXPECT_EQ(c.spp, 7);
  for (int k = 1; k <= 64; ++k)
    for (int kc = 1; kc <= 8; ++kc) EXPECT_LE(objective(7, 5, 3.2, 1.2), objective(k, kc, 3.2, 1.2) + 1e-9) << k << " " << kc;
  // A dear ray, half a sample, and a smaller share: one ray, and more samples instead (21).
  SppChoice dear = choose(1.6f, 3.f);
  EXPECT_EQ(dear.compensationSamples, 1);
  EXPECT_EQ(dear.spp, 21);
  // Nothing to average away: one ray. Within the bounds.
  EXPECT_EQ(choose(0.f, 1.2f).compensationSamples, 1);
  EXPECT_EQ(choose(3.2f, 1.2f, 1, 3).compensationSamples, 3);
  EXPECT_EQ(choose(1.6f, 3.f, 2, 8).compensationSamples, 2);
  // A compensation variance above the sample's (a noisy pilot) leaves no negative rest: S =
  // 100 / Kc, the most rays (8) and sqrt(12.5 * 100 / (0.125 * 22)) = 21 samples. (A negative
  // rest would make fewer rays look better: 3 rays and 1 sample.)
  SppChoice over = choose(100.f, 1.2f);
  EXPECT_EQ(over.compensationSamples, 8);
  EXPECT_EQ(over.spp, 21);
  // Without compensation measurements, nothing is chosen for it; the count is as before.
  SppChoice none = in.choose();
  EXPECT_EQ(none.compensationSamples, 0);
  EXPECT_EQ(none.spp, 13);
  // The first ray's covariance with the rest of the sample counts twice, divided by Kc as the
  // variance is: v = 2.4 with covariance 0.4 is v = 3.2 without; a negative one, -1.2 with v
  // = 2.4 (nothing left for more rays to average), gives one ray.
  SppChoice withCov = choose(2.4f, 1.2f, 1, 8, 0.4f);
  EXPECT_EQ(withCov.compensationSamples, c.compensationSamples);
  EXPECT_EQ(withCov.spp, c.spp);
  EXPECT_EQ(choose(2.4f, 1.2f, 1, 8, -1.2f).compensationSamples, 1);
  // v + 2 Cov below 0 (more rays would add variance): the rest is 2 + 1.6 / 2, one ray, and
  // sqrt(1.2 * 100 / (0.125 * 8)) = 11 samples.
  SppChoice negative = choose(2.4f, 1.2f, 1, 8, -2.f);
  EXPECT_EQ(negative.compensationSamples, 1);
  EXPECT_EQ(negative.spp, 11);
  // The reported sample variance and cost are those at the chosen pair.
  EXPECT_NEAR(c.sampleVariance, double(kW * kH) * (2.0 - 1.6 + 3.2 / 5.0), 1e-4 * double(kW * kH));
  EXPECT_NEAR(c.sampleCost, double(kW * kH) * (10.0 + 3.0 * 1.2 * 10.0 / 6.0), 1e-4 * double(kW * kH));
  // At the pilot's allocation (half the pixels took twice the mean count, half half of it),
  // the compensation sums weigh as the samples' do: the same pair as the sums' closed form.
  ChoiceInput shaped;
  for (size_t i = 0; i < shaped.counts.size(); ++i) shaped.counts[i] = i % 2 ? 16 : 4;
  std::vector<CompPilot> sc(shaped.pilot.size(), CompPilot{3.2f, 0.f, 1.2f});
  CompChoiceInput shapedIn;
  shapedIn.pixels = &sc;
  SppChoice sh = chooseSpp(shaped.pilot, shaped.first, shaped.second, shaped.counts, 8, kW, kH, 0.f, 0.0, 1, 64, shapedIn);
  {
    const double n = double(kW * kH) / 2, S0 = n * (2.0 / 2.0 + 2.0 / 0.5), V = n * (3.2 / 2.0 + 3.2 / 0.5);
    const double C0 = n * (10.0 * 2.0 + 10.0 * 0.5), R = n * (2.0 + 0.5) * 1.2 * 10.0 / 6.0, A = 100.0 * 2 * n,
                 Vc = 0.125 * 2 * n;
    double least = 1e300;
    int bestK = 0, bestKc = 0;
    for (int kc = 1; kc <= 8; ++kc) {
      const double S = std::max(0.0, S0 - V / 2.0) + V / kc, C = C0 + (kc - 2) * R;
      const int k = int(std::lround(std::clamp(std::sqrt(S * A / (Vc * C)), 1.0, 64.0)));
      const double f = (Vc + S / k) * (A + k * C);
      if (f < least) least = f, bestK = k, bestKc = kc;
    }
    EXPECT_EQ(sh.compensationSamples, bestKc);
    EXPECT_EQ(sh.spp, bestK);
  }
  // Non-finite measurements count for nothing.
  std::vector<CompPilot> odd(in.pilot.size(), CompPilot{3.2f, 0.f, 1.2f});
  odd[3].variance = NAN;
  odd[5].rays = INFINITY;
  CompChoiceInput oc;
  oc.pixels = &odd;
  SppChoice o = chooseSpp(in.pilot, in.first, in.second, in.counts, 8, kW, kH, 0.f, 0.0, 1, 64, oc);
  EXPECT_EQ(o.compensationSamples, 5);
}

}  // namespace
}  // namespace plc
