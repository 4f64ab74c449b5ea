// Light types beyond point, directional and the uniform sky (issue 11): spot lights, whose
// VPL integrators start light paths in the cutoff cone while the path tracer samples the spot
// by next-event estimation, two independent estimates of the same image.
#include <gtest/gtest.h>

#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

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
    LightcutsSettings ls;
    ls.vpls = 2000;
    ls.seed = 31;
    ls.maxCut = 50;
    ls.compensate = true;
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

}  // namespace
}  // namespace plc
