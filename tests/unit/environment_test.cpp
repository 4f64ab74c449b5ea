// Environment maps (scene/environment.h): the lat-long mapping and its rotation, importance
// sampling against its pdf (chi-square), and the integrals that set the light's power.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/core.h>

#include "chi_square.h"
#include "core/rng.h"
#include "scene/environment.h"
#include "test_util.h"

namespace plc {
namespace {

using test::chiSquareLimit;

// A 48x24 map of random texels with a hot spot (1000 times brighter: the kind of map that
// needs importance sampling), a black band, and the z-up rotation of scenes/envmap.
EnvironmentLight testMap() {
  EnvironmentLight env;
  env.width = 48;
  env.height = 24;
  env.radiance = RGB{1.f, 0.8f, 0.6f};
  Pcg32 rng = makeRng(3, 9);
  for (int y = 0; y < env.height; ++y)
    for (int x = 0; x < env.width; ++x) {
      RGB c{rng.next(), rng.next(), rng.next()};
      if (y == 15) c = RGB{};
      if (y == 6 && (x == 30 || x == 31)) c = c * 1000.f;
      env.texels.push_back(c);
    }
  env.axes[0] = Vec3f{1, 0, 0};
  env.axes[1] = Vec3f{0, 0, 1};
  env.axes[2] = Vec3f{0, -1, 0};
  env.finalize();
  return env;
}

TEST(EnvironmentMap, UvAndDirectionsRoundTripInMitsubasConvention) {
  Pcg32 rng = makeRng(1, 2);
  for (int i = 0; i < 1000; ++i) {
    Vec2f uv{rng.next(), 0.01f + 0.98f * rng.next()};
    Vec3f d = EnvironmentLight::uvToDirection(uv);
    EXPECT_NEAR(length(d), 1.f, 1e-5f);
    Vec2f back = EnvironmentLight::directionToUv(d);
    EXPECT_NEAR(back.x, uv.x, 1e-4f);
    EXPECT_NEAR(back.y, uv.y, 1e-4f);
  }
  // Local +y is the top row; u = 0 looks along -z, u = 1/4 along +x.
  EXPECT_NEAR(EnvironmentLight::directionToUv(Vec3f{0, 1, 0}).y, 0.f, 1e-6f);
  EXPECT_NEAR(EnvironmentLight::directionToUv(Vec3f{0, 0, -1}).x, 0.f, 1e-6f);
  EXPECT_NEAR(EnvironmentLight::directionToUv(Vec3f{1, 0, 0}).x, 0.25f, 1e-6f);
  // The rotation: world +z (the map's +y) sees the top row, world -y the map's +z.
  EnvironmentLight env = testMap();
  RGB top = env.eval(Vec3f{0, 0, 1}), expect = env.radiance * env.texels[size_t(env.width / 2)];
  EXPECT_NEAR(top.g, expect.g, 1e-6f);
  Vec3f mapZ = env.toLocal(Vec3f{0, -1, 0});
  EXPECT_NEAR(mapZ.z, 1.f, 1e-6f);
}

// Chi-square over the map's own texels, where the pdf is constant in (u, v): the expected
// count of a texel is exact (n times its share of the distribution), so the map's sharp
// edges cost the test nothing. The Jacobian to solid angle is the next test's.
TEST(EnvironmentMap, ImportanceSamplingMatchesItsPdfChiSquare) {
  EnvironmentLight env = testMap();
  const int n = 500000;
  std::vector<double> observed(env.texels.size(), 0.0), expected(env.texels.size(), 0.0);
  double total = 0;
  for (size_t i = 0; i < env.texels.size(); ++i) total += env.distribution.func[i];
  for (size_t i = 0; i < env.texels.size(); ++i) expected[i] = n * env.distribution.func[i] / total;
  Pcg32 rng = makeRng(7, 1);
  for (int i = 0; i < n; ++i) {
    Vec3f w;
    float pdf, a = rng.next(), b = rng.next();
    ASSERT_TRUE(env.sample(a, b, w, pdf));
    EXPECT_FALSE(isBlack(env.eval(w)));  // nothing is sampled where the map is black
    Vec2f uv = EnvironmentLight::directionToUv(env.toLocal(w));
    int x = std::min(env.width - 1, int(uv.x * env.width)), y = std::min(env.height - 1, int(uv.y * env.height));
    observed[size_t(y * env.width + x)] += 1;
  }
  double chi2 = 0, pooledObs = 0, pooledExp = 0;
  int cells = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5) {
      pooledObs += observed[i];
      pooledExp += expected[i];
      continue;
    }
    chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++cells;
  }
  if (pooledExp >= 5) chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp, ++cells;
  int dof = cells - 1;
  EXPECT_LT(chi2, chiSquareLimit(dof)) << "dof " << dof;
  ::testing::Test::RecordProperty("envmap", fmt::format("chi2 {:.1f}, dof {}, limit {:.1f}", chi2, dof, chiSquareLimit(dof)));
}

// The pdf integrates to 1 over the sphere, and L / pdf estimates the integral of L that the
// light's power is set from, without bias.
TEST(EnvironmentMap, PdfIntegratesToOneAndSamplesEstimateTheIntegral) {
  EnvironmentLight env = testMap();
  Pcg32 rng = makeRng(5, 5);
  const int n = 400000;
  double pdfSum = 0;
  std::vector<double> est;
  for (int i = 0; i < n; ++i) {
    pdfSum += env.pdf(sampleUniformSphere(rng.next(), rng.next())) * 4.0 * M_PI;
    Vec3f w;
    float pdf, a = rng.next(), b = rng.next();
    est.push_back(env.sample(a, b, w, pdf) ? luminance(env.eval(w)) / pdf : 0.0);
  }
  // Uniform samples of a pdf with a 1000x spot: a loose but meaningful bound.
  EXPECT_NEAR(pdfSum / n, 1.0, 0.03);
  test::MeanSe m = test::meanAndStandardError(est);
  double exact = env.luminanceIntegral();
  EXPECT_NEAR(m.mean, exact, 4.0 * m.se + 1e-3 * exact);
  EXPECT_LT(m.se, 0.02 * exact) << "importance sampling should make L / pdf nearly constant";
}

// For a constant map the portal integral is pi L and the sphere's 4 pi L.
TEST(EnvironmentMap, IntegralsOfAConstantMapAreExact) {
  EnvironmentLight env;
  env.width = 64;
  env.height = 32;
  env.radiance = rgb(2.f);
  env.texels.assign(size_t(64 * 32), rgb(0.5f));
  env.finalize();
  EXPECT_NEAR(env.luminanceIntegral(), 4.0 * M_PI, 1e-4);
  for (Vec3f n : {Vec3f{0, 0, 1}, normalize(Vec3f{0.3f, -0.5f, 0.8f})})
    EXPECT_NEAR(env.luminanceThrough(n), M_PI, 2e-3 * M_PI);
  // A constant sky without a map: the same values exactly.
  EnvironmentLight sky;
  sky.radiance = rgb(1.f);
  EXPECT_DOUBLE_EQ(sky.luminanceThrough(Vec3f{0, 0, 1}), double(kPi));
}

}  // namespace
}  // namespace plc
