// The path tracer is unbiased: furnaces (Le/(1-rho) everywhere), closed-form radiance
// for each light type, and agreement between its independent estimators (MIS, light
// sampling only, BSDF sampling only).
#include <gtest/gtest.h>

#include <cmath>

#include "image/metrics.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

using test::renderPath;

Scene furnace(float albedo) {
  Scene s = loadScene(test::sourcePath("scenes/furnace/furnace.json")).scene;
  for (Material& m : s.materials) {
    m.kd = rgb(albedo);
    m.ke = rgb(1.f);
  }
  s.finalize();
  return s;
}

using test::MeanSe;

// Mean over a set of images of the per-image mean, and its standard error.
MeanSe meanOfPasses(const Scene& scene, int spp, int passes, uint64_t seed, PathSettings settings = {}) {
  std::vector<double> m;
  for (int i = 0; i < passes; ++i) m.push_back(imageMean(renderPath(scene, spp, 1, seed * 1000 + uint64_t(i), settings)));
  return test::meanAndStandardError(m);
}

// The furnace's image mean is Le/(1-rho) within 1%, with a standard error small enough that
// the 1% check spans over 3 of them. 64x64 pixels x passes x spp samples.
void checkFurnaceMean(float rho, int spp, uint64_t seed) {
  Scene s = furnace(rho);
  MeanSe m = meanOfPasses(s, spp, 8, seed);
  double expected = 1.0 / (1.0 - rho);
  ::testing::Test::RecordProperty("mean", std::to_string(m.mean) + " se " + std::to_string(m.se));
  EXPECT_NEAR(m.mean, expected, 0.01 * expected) << "se " << m.se;
  EXPECT_LT(m.se, 0.003 * expected);
}

TEST(Furnace, Albedo03MeanWithinOnePercent) { checkFurnaceMean(0.3f, 8, 1); }

// Longer paths, more variance: 128 spp.
TEST(Furnace, Albedo08MeanWithinOnePercent) { checkFurnaceMean(0.8f, 16, 2); }

TEST(Furnace, MaxDepthTruncatesTheNeumannSeries) {
  // With at most D bounces the radiance is sum_{k<=D} rho^k Le: a check of --max-depth.
  Scene s = furnace(0.5f);
  for (int depth : {0, 1, 3}) {
    PathSettings ps;
    ps.maxDepth = depth;
    double expected = (1.0 - std::pow(0.5, depth + 1)) / 0.5;
    MeanSe m = meanOfPasses(s, 4, 4, 10 + uint64_t(depth), ps);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected) << "depth " << depth;
  }
}

// The path tracer's three estimators: MIS, light sampling only, BSDF sampling only.
std::vector<PathSettings> allEstimators() {
  PathSettings nee, bsdf;
  nee.bsdfSampling = false;
  bsdf.lightSampling = false;
  return {PathSettings{}, nee, bsdf};
}

// A 200 m square plane at z = 0 seen from above through a narrow field of view.
Scene plane(RGB kd, RGB ks = {}, float ns = 1.f, float fovDegrees = 2.f) {
  Scene s;
  const float r = 100.f;
  s.positions = {{-r, -r, 0}, {r, -r, 0}, {r, r, 0}, {-r, r, 0}};
  s.indices = {0, 1, 2, 0, 2, 3};
  s.triMaterial = {0, 0};
  s.cornerNormals.assign(6, Vec3f{});
  s.cornerUVs.assign(6, Vec2f{});
  Material m;
  m.kd = kd;
  m.ks = ks;
  m.ns = ns;
  s.materials = {m};
  s.materialNames = {"plane"};
  s.camera = Camera::lookAt(Vec3f{0, 0, 1}, Vec3f{0, 0, 0}, Vec3f{0, 1, 0}, fovDegrees, 16, 16);
  return s;
}

TEST(LightTypes, DirectionalLightOnLambertianPlaneIsExact) {
  Scene s = plane(RGB{0.5f, 0.25f, 0.8f});
  Vec3f dir = normalize(Vec3f{0.3f, 0.f, -1.f});
  s.directionalLights.push_back({dir, rgb(2.f)});
  s.finalize();
  RGB mean = imageMeanRGB(renderPath(s, 4, 1, 1));
  float cosTheta = -dir.z;
  EXPECT_NEAR(mean.r, 0.5f / kPi * 2.f * cosTheta, 1e-4f);
  EXPECT_NEAR(mean.g, 0.25f / kPi * 2.f * cosTheta, 1e-4f);
  EXPECT_NEAR(mean.b, 0.8f / kPi * 2.f * cosTheta, 1e-4f);
}

TEST(LightTypes, DirectionalLightOnPhongPlaneMatchesTheBsdf) {
  // A tiny field of view: wo is the same for every pixel.
  Scene s = plane(rgb(0.2f), rgb(0.6f), 8.f, 0.05f);
  Vec3f eye = s.camera.eye;
  Vec3f dir = normalize(Vec3f{0.1f, 0.05f, -1.f});
  s.directionalLights.push_back({dir, rgb(1.f)});
  s.finalize();
  RGB mean = imageMeanRGB(renderPath(s, 2, 1, 1));
  Bsdf bsdf = Bsdf::make(Vec3f{0, 0, 1}, rgb(0.2f), rgb(0.6f), 8.f);
  Vec3f wo = normalize(eye - Vec3f{0, 0, 0});
  float expected = bsdf.eval(wo, -dir).r * (-dir.z);
  EXPECT_NEAR(mean.r, expected, 1e-3f * expected);
}

TEST(LightTypes, PointLightOnPlaneMatchesInverseSquareLaw) {
  Scene s = plane(rgb(0.7f));
  Vec3f pos{0.3f, 0.2f, 2.f};
  s.pointLights.push_back({pos, rgb(5.f)});
  s.finalize();
  Image img = renderPath(s, 64, 1, 3);
  // The camera sees points within about 0.02 of the origin: evaluate there.
  float d2 = lengthSquared(pos), cosT = pos.z / sqrtf(d2);
  float expected = 0.7f / kPi * 5.f * cosT / d2;
  EXPECT_NEAR(imageMean(img), expected, 2e-3 * expected);
}

TEST(LightTypes, EnvironmentOnPlaneIsAlbedoTimesSky) {
  // The plane sees the upper hemisphere of a uniform sky: L = rho * Le, with all three
  // estimators (MIS, light sampling only, BSDF sampling only).
  Scene s = plane(rgb(0.6f), rgb(0.2f), 10.f);
  s.hasEnvironment = true;
  s.environment.radiance = rgb(1.5f);
  s.finalize();
  // The Phong lobe's albedo is below Ks near grazing angles; near the normal (the camera
  // looks straight down) it is within a fraction of a percent of it.
  double expected = (0.6 + 0.2) * 1.5;
  for (PathSettings ps : allEstimators()) {
    MeanSe m = meanOfPasses(s, 64, 8, 5, ps);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected) << "light " << ps.lightSampling << " bsdf " << ps.bsdfSampling;
  }
}

TEST(LightTypes, SquareAreaLightMatchesTheFormFactor) {
  // An emitting square of side a at height h, facing down, centered over the origin.
  Scene s = plane(rgb(0.5f));
  const float a = 0.8f, h = 1.5f, le = 3.f;
  uint32_t base = uint32_t(s.positions.size());
  float x = a / 2;
  s.positions.insert(s.positions.end(), {{-x, -x, h}, {x, -x, h}, {x, x, h}, {-x, x, h}});
  // Clockwise seen from above, so the front face looks down.
  s.indices.insert(s.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
  s.triMaterial.insert(s.triMaterial.end(), {1, 1});
  s.cornerNormals.assign(12, Vec3f{});
  s.cornerUVs.assign(12, Vec2f{});
  Material light;
  light.kd = RGB{};
  light.ke = rgb(le);
  s.materials.push_back(light);
  s.materialNames.push_back("light");
  s.camera = Camera::lookAt(Vec3f{0, 0, 1}, Vec3f{0, 0, 0}, Vec3f{0, 1, 0}, 2.f, 16, 16);
  s.finalize();
  // Differential area to a parallel rectangle (corner form, four quadrants of a/2 x a/2).
  double A = (a / 2) / h, B = (a / 2) / h;
  double fq = 1.0 / (2 * M_PI) *
              (A / std::sqrt(1 + A * A) * std::atan(B / std::sqrt(1 + A * A)) +
               B / std::sqrt(1 + B * B) * std::atan(A / std::sqrt(1 + B * B)));
  double irradiance = M_PI * le * 4 * fq;
  double expected = 0.5 / M_PI * irradiance;
  for (PathSettings ps : allEstimators()) {
    MeanSe m = meanOfPasses(s, 64, 8, 9, ps);
    EXPECT_NEAR(m.mean, expected, 0.01 * expected) << "light " << ps.lightSampling << " bsdf " << ps.bsdfSampling;
  }
}

}  // namespace
}  // namespace plc
