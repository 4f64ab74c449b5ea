// Light types beyond point, directional and the uniform sky (issue 11): spot lights, whose
// VPL integrators start light paths in the cutoff cone while the path tracer samples the spot
// by next-event estimation, two independent estimates of the same image; suns with a disk;
// and environment maps, by importance in every integrator.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "scene/scene_loader.h"
#include "scene/sky.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

// Progressive lightcuts as every test here runs it: 2000 VPLs, max cut 50, the scene-scale
// clamp relaxed with alpha 2/3 and compensation; VPL or sampled direct light.
LightcutsSettings lightcuts(uint64_t seed, bool sampledDirect = false) {
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.seed = seed;
  ls.maxCut = 50;
  ls.compensate = true;
  if (sampledDirect) ls.direct = LightcutsSettings::Direct::Sample;
  return ls;
}

// The point-lit Cornell box with its lamp turned into a spot aimed at the floor's right half:
// a disk of full light, a soft rim, and the rest of the box lit by bounces only.
Scene spotBox(float cutoffDeg, float beamDeg) {
  Scene s = loadScene(test::sourcePath("scenes/cornell-point/cornell-point.json")).scene;
  s.camera.width = s.camera.height = 32;
  PointLight& pl = s.pointLights.at(0);
  pl.spotAxis = normalize(Vec3f{0.4f, 0.2f, -1.f});
  pl.cutoff = quantizeSpotAngle(cutoffDeg * kPi / 180.f);
  pl.beam = quantizeSpotAngle(beamDeg * kPi / 180.f);
  pl.intensity = pl.intensity * 4.f;
  s.finalize();
  return s;
}

TEST(SpotLight, FalloffIsFullInTheBeamAndLinearInAngleToTheCutoff) {
  Vec3f axis{0, 0, 1};
  float cutoff = quantizeSpotAngle(0.6f), beam = quantizeSpotAngle(0.4f);
  auto at = [&](float angle) { return spotFalloff(axis, cutoff, beam, Vec3f{std::sin(angle), 0.f, std::cos(angle)}); };
  EXPECT_EQ(at(0.f), 1.f);
  EXPECT_EQ(at(0.39f), 1.f);
  EXPECT_NEAR(at(0.5f), (cutoff - 0.5f) / (cutoff - beam), 1e-4f);
  EXPECT_EQ(at(0.61f), 0.f);
  EXPECT_EQ(at(2.f), 0.f);
  // The packed VPL form gives the same angles.
  uint32_t packed = packSpot(cutoff, beam);
  EXPECT_EQ(spotCutoff(packed), cutoff);
  EXPECT_EQ(spotBeam(packed), beam);
}

TEST(SpotLight, LightcutsMatchesThePathTracer) {
  for (auto [cutoff, beam] : {std::pair{35.f, 25.f}, std::pair{60.f, 0.f}}) {
    Scene s = spotBox(cutoff, beam);
    LightcutsSettings ls = lightcuts(31);
    std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
    std::vector<MeanSe> lc = lightcutsStats(s, ls, 200);
    expectAgreement(("spot, cutoff " + std::to_string(int(cutoff)) + " beam " + std::to_string(int(beam))).c_str(), lc,
                    pt, 0.015);
    // The spot really is one: the box is darker than under the full point light.
    Scene point = loadScene(test::sourcePath("scenes/cornell-point/cornell-point.json")).scene;
    point.camera.width = point.camera.height = 32;
    point.pointLights[0].intensity = point.pointLights[0].intensity * 4.f;
    point.finalize();
    EXPECT_LT(pt[0].mean, 0.8 * pathStats(point, 8, 4, 4)[0].mean);
  }
}

// A sun with a disk: averaged over its cone, it gives a surface facing it exactly the
// irradiance E (and E cos theta, near enough, at an angle).
TEST(SunDisk, ConeSamplesAverageToTheIrradiance) {
  DirectionalLight dl{normalize(Vec3f{0.2f, -0.3f, -1.f}), RGB{3.f, 2.f, 1.f}};
  dl.cosRadius = std::cos(5.f * kPi / 180.f);
  Pcg32 rng = makeRng(4, 4);
  double facing = 0, tilted = 0;
  Vec3f n = -dl.direction, m = Frame::fromNormal(n).toWorld(Vec3f{std::sin(1.f), 0.f, std::cos(1.f)});
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    RGB e;
    float a = rng.next(), b = rng.next();
    Vec3f d = dl.sampleDirection(a, b, e);
    EXPECT_GE(dot(d, dl.direction), dl.cosRadius - 1e-6f);
    facing += e.r * std::max(0.f, -dot(d, n));
    tilted += e.r * std::max(0.f, -dot(d, m));
  }
  EXPECT_NEAR(facing / count, 3.0, 3.0 * 2e-3);  // cos within 5 degrees of 1
  EXPECT_NEAR(tilted / count, 3.0 * std::cos(1.0), 3.0 * 2e-3);
}

// The Cornell box lit through its open front by a sun with a 3-degree disk: its soft shadows
// from per-iteration (VPL) or per-sample (sampled direct light) directions converge to the
// path tracer's.
TEST(SunDisk, LightcutsMatchesThePathTracer) {
  Scene s = loadScene(test::sourcePath("scenes/cornell-box/cornell-box.json")).scene;
  s.camera.width = s.camera.height = 32;
  DirectionalLight dl{normalize(Vec3f{0.35f, 1.f, -0.45f}), rgb(3.f)};
  dl.cosRadius = std::cos(3.f * kPi / 180.f);
  double without = pathStats(s, 8, 4, 5)[0].mean;
  s.directionalLights.push_back(dl);
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  EXPECT_GT(pt[0].mean, 1.2 * without) << "the sun must light the box";
  for (bool sampled : {false, true}) {
    LightcutsSettings ls = lightcuts(37, sampled);
    expectAgreement(sampled ? "sun disk, sampled direct light" : "sun disk, VPLs", lightcutsStats(s, ls, 200), pt, 0.015);
  }
}

// The sun's caustics: the box with two spheres, the left one a mirror, lit through its open
// front by a sun with a 10-degree disk. The light that the mirror throws on the walls and the
// floor reaches the path tracer only along camera paths that leave the mirror within the disk
// (Scene::sunRadiance), and lightcuts through VPLs on the light paths that pass the mirror.
// Before the path tracer saw the disk after a delta bounce, it missed that light.
TEST(SunDisk, ItsCausticsThroughAMirrorMatchLightcuts) {
  Scene s = loadScene(test::sourcePath("scenes/cornell-materials/cornell-materials.json")).scene;
  s.camera.width = s.camera.height = 32;
  for (size_t i = 0; i < s.materials.size(); ++i)
    if (s.materialNames[i] == "sphere_left") {
      BsdfParams& p = s.materials[i];
      p = BsdfParams{};
      p.type = BsdfType::Conductor;
      p.etaC = RGB{0.155f, 0.117f, 0.138f};  // silver
      p.kC = RGB{4.83f, 3.12f, 2.15f};
      p.ks = rgb(1.f);
      p.alpha = 0.f;
    }
  DirectionalLight dl{normalize(Vec3f{0.3f, 1.f, -0.5f}), rgb(4.f)};
  dl.cosRadius = std::cos(10.f * kPi / 180.f);
  s.directionalLights.push_back(dl);
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  LightcutsSettings ls = lightcuts(41, true);
  expectAgreement("sun caustics through a mirror", lightcutsStats(s, ls, 200), pt, 0.015);
}

// scenes/envmap (a ground, three spheres, an HDR sky with a small sun) at 48x27: 6x3 blocks.
Scene envScene() {
  Scene s = loadScene(test::sourcePath("scenes/envmap/envmap.json")).scene;
  s.camera.width = 48;
  s.camera.height = 27;
  return s;
}

// The path tracer's three ways to find the map's light (light samples by its importance,
// BSDF samples, both with MIS) estimate the same image.
TEST(EnvironmentMap, PathTracerSamplingStrategiesAgree) {
  Scene s = envScene();
  std::vector<MeanSe> mis = pathStats(s, 32, 24, 3);
  PathSettings light, bsdf;
  light.bsdfSampling = false;
  bsdf.lightSampling = false;
  expectAgreement("envmap, light samples only", pathStats(s, 64, 24, 4, light), mis, 0.01);
  expectAgreement("envmap, BSDF samples only", pathStats(s, 64, 24, 5, bsdf), mis, 0.01);
}

// Lightcuts with the map's direct light as directional VPLs by importance, or sampled per
// shading point, against the path tracer.
TEST(EnvironmentMap, LightcutsMatchesThePathTracer) {
  Scene s = envScene();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  for (bool sampled : {false, true}) {
    LightcutsSettings ls = lightcuts(41, sampled);
    expectAgreement(sampled ? "envmap, sampled direct light" : "envmap, VPLs", lightcutsStats(s, ls, 150), pt, 0.01);
  }
}

// The map through a window: scenes/sunpatch with its sun and constant sky replaced by the
// envmap scene's sky (its sun shines through the portal). Light paths start on the portal
// from directions by the map's importance; the direct light is directional VPLs.
TEST(EnvironmentMap, ThroughAPortalLightcutsMatchesThePathTracer) {
  Scene s = loadScene(test::sourcePath("scenes/sunpatch/sunpatch.json")).scene;
  s.camera.width = s.camera.height = 32;
  Scene env = envScene();
  s.directionalLights.clear();
  s.environment = env.environment;
  s.finalize();
  ASSERT_FALSE(s.skyOnPortals());
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  // VPL direct light here (sampled direct light through portals: EnvironmentMap's other test
  // samples the map, Portal.* the portals).
  for (bool sampled : {false}) {
    LightcutsSettings ls = lightcuts(43, sampled);
    expectAgreement(sampled ? "envmap through a portal, sampled direct light" : "envmap through a portal, VPLs",
                    lightcutsStats(s, ls, 120), pt, 0.015);
  }
}

// Daylight through a window: scenes/sunpatch lit by a sunsky (scene/sky.h) instead, its sun
// where the scene's is, with a 5x disk: a baked sky map and a soft sun, the classroom's setup.
TEST(Sunsky, ThroughAPortalLightcutsMatchesThePathTracer) {
  Scene s = loadScene(test::sourcePath("scenes/sunpatch/sunpatch.json")).scene;
  s.camera.width = s.camera.height = 32;
  SkySettings sky;
  sky.toSun = -s.directionalLights.at(0).direction;
  sky.turbidity = 3.f;
  sky.skyScale = 6.f;
  sky.sunScale = 10.f;
  sky.sunRadiusScale = 5.f;
  sky.resolution = 128;
  s.directionalLights = {makeSun(sky)};
  bakeSky(sky, s.environment);
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  LightcutsSettings ls = lightcuts(47);
  expectAgreement("sunsky through a portal", lightcutsStats(s, ls, 120), pt, 0.015);
}

}  // namespace
}  // namespace plc
