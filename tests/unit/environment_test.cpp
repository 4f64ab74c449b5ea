// Environment maps (scene/environment.h): the lat-long mapping and its rotation, importance
// sampling against its pdf (chi-square), and the integrals that set the light's power; and
// the daylight model that bakes a sky into one (scene/sky.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "chi_square.h"
#include "core/rng.h"
#include "scene/environment.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "scene/sky.h"
#include "image/image_io.h"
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
  int dof;
  double chi2 = test::chiSquareOfCounts(observed, expected, &dof);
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

// The daylight model (scene/sky.h): Preetham's zenith luminance, and the physical trends a
// sky and sun must show, in Mitsuba's units (radiance per nm).
SkySettings sunAt(float elevationDeg, float turbidity = 3.f) {
  SkySettings s;
  float e = elevationDeg * kPi / 180.f;
  s.toSun = Vec3f{std::cos(e), 0.f, std::sin(e)};
  s.turbidity = turbidity;
  return s;
}

// The sky's horizontal illuminance (luminance times cosine over the upper hemisphere).
double skyIrradiance(const SkySettings& s) {
  EnvironmentLight env;
  bakeSky(s, env);
  double e = 0;
  for (int y = 0; y < env.height; ++y)
    for (int x = 0; x < env.width; ++x) {
      Vec3f w = env.toWorld(
          EnvironmentLight::uvToDirection(Vec2f{(x + 0.5f) / float(env.width), (y + 0.5f) / float(env.height)}));
      if (w.z > 0.f) e += luminance(env.texels[size_t(y * env.width + x)]) * w.z * env.texelSolidAngle(y);
    }
  return e;
}

TEST(Sky, ZenithLuminanceIsPreethams) {
  // Preetham's zenith luminance for T = 3 and the sun 30 degrees from the zenith, kcd/m^2,
  // in radiance per nm of a flat spectrum.
  double T = 3, ts = 30 * M_PI / 180, chi = (4.0 / 9 - T / 120) * (M_PI - 2 * ts);
  double yz = (4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192;
  RGB z = preethamSky(sunAt(60.f), Vec3f{0, 0, 1});
  EXPECT_NEAR(luminance(z), yz * 1000 / (683 * 106.857), 2e-3 * luminance(z));
  EXPECT_GT(z.b, z.r);  // the zenith is blue
  EXPECT_TRUE(isBlack(preethamSky(sunAt(60.f), normalize(Vec3f{1, 0, -0.1f}))));  // black below the horizon
}

TEST(Sky, SunAndSkyFollowTheAtmosphere) {
  // A clear noon sun gives about 1 (W m^-2 nm^-1: 75 to 100 klux), reddening and dimming
  // as it sets; a hazier sky takes more of the light.
  DirectionalLight noon = makeSun(sunAt(89.f)), low = makeSun(sunAt(10.f));
  EXPECT_GT(luminance(noon.irradiance), 1.0);
  EXPECT_LT(luminance(noon.irradiance), 1.5);
  EXPECT_LT(luminance(low.irradiance), 0.5 * luminance(noon.irradiance));
  EXPECT_GT(low.irradiance.r / low.irradiance.b, 1.5 * noon.irradiance.r / noon.irradiance.b);
  double clear = skyIrradiance(sunAt(60.f, 2.f)) / (luminance(makeSun(sunAt(60.f, 2.f)).irradiance) * std::sin(kPi / 3));
  double hazy = skyIrradiance(sunAt(60.f, 8.f)) / (luminance(makeSun(sunAt(60.f, 8.f)).irradiance) * std::sin(kPi / 3));
  EXPECT_GT(clear, 0.05);
  EXPECT_GT(hazy, 1.5 * clear);
  // Scaling the disk keeps the sun's irradiance (Mitsuba's sunRadiusScale).
  SkySettings big = sunAt(60.f);
  big.sunRadiusScale = 20.f;
  DirectionalLight a = makeSun(sunAt(60.f)), b = makeSun(big);
  EXPECT_FLOAT_EQ(a.irradiance.g, b.irradiance.g);
  EXPECT_NEAR(std::acos(double(b.cosRadius)), 20.0 * kSunRadius, 1e-3 * 20.0 * kSunRadius);
}

// The JSON forms: a map with a scale and a rotation, and a sunsky (a baked sky map and a sun
// with Mitsuba's parameters).
TEST(EnvironmentJson, MapAndSunskyLoad) {
  test::TempDir dir;
  Image img(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) img.at(x, y) = rgb(float(y + 1));
  writeImage(dir.file("sky.pfm"), img);
  test::writeFile(dir.file("m.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::string head = R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.obj"}], "lights": [)";
  test::writeFile(dir.file("map.json"), head + R"({"type": "environment", "map": "sky.pfm", "scale": [2, 2, 2],
    "to_world": [[1,0,0],[0,0,-1],[0,1,0]]}]})");
  LoadedScene a = loadScene(dir.file("map.json"));
  ASSERT_TRUE(a.scene.environment.hasMap());
  EXPECT_FLOAT_EQ(a.scene.environment.eval(Vec3f{0, 0, 1}).g, 2.f);   // world up: the top row (1) times 2
  EXPECT_FLOAT_EQ(a.scene.environment.eval(Vec3f{0, 0, -1}).g, 8.f);  // down: the bottom row (4) times 2
  EXPECT_NE(std::find(a.files.begin(), a.files.end(), dir.file("sky.pfm")), a.files.end());
  test::writeFile(dir.file("sunsky.json"), head + R"({"type": "sunsky", "sun_direction": [0, 1, 1],
    "turbidity": 4, "sky_scale": 6, "sun_scale": 10, "sun_radius_scale": 5, "resolution": 64}]})");
  LoadedScene b = loadScene(dir.file("sunsky.json"));
  const Scene& s = b.scene;
  ASSERT_TRUE(s.environment.hasMap());
  EXPECT_EQ(s.environment.width, 64);
  ASSERT_EQ(s.directionalLights.size(), 1u);
  SkySettings k;
  k.toSun = normalize(Vec3f{0, 1, 1});
  k.turbidity = 4.f;
  RGB zenith = preethamSky(k, Vec3f{0, 0, 1}) * 6.f;
  EXPECT_NEAR(s.environment.eval(Vec3f{0, 0, 1}).b, zenith.b, 0.05f * zenith.b);  // the top row, near the zenith
  k.sunScale = 10.f;
  EXPECT_FLOAT_EQ(s.directionalLights[0].irradiance.g, makeSun(k).irradiance.g);
  EXPECT_NEAR(std::acos(double(s.directionalLights[0].cosRadius)), 5.0 * kSunRadius, 2e-3 * 5.0 * kSunRadius);
  EXPECT_NEAR(s.directionalLights[0].direction.y, -std::sqrt(0.5f), 1e-6f);
}

}  // namespace
}  // namespace plc
