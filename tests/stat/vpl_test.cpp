// VPLs carry the right energy: in the furnace (uniform Le, albedo rho, radiance Le/(1-rho)
// everywhere), unclamped instant radiosity through lightcuts is unbiased; clamping loses
// energy, a bias that shrinks as the clamp bound grows.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/tracer.h"
#include "image/metrics.h"
#include "render/film.h"
#include "render/lightcuts_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

Scene furnace(float albedo, int size) {
  Scene s = loadScene(test::sourcePath("scenes/furnace/furnace.json")).scene;
  for (Material& m : s.materials) {
    m.kd = rgb(albedo);
    m.ke = rgb(1.f);
  }
  s.camera.width = s.camera.height = size;
  s.finalize();
  return s;
}

double furnaceMean(const Scene& s, float clamp, int passes, size_t vpls, bool brute = false) {
  LightcutsSettings ls;
  ls.vpls = vpls;
  ls.clamp = clamp;
  ls.bruteForce = brute;
  ls.alpha = 0.f;  // a fixed clamp: these tests measure one bound
  ls.seed = 3;
  return test::meanAndStandardError(test::lightcutsPassMeans(s, ls, passes)).mean;
}

TEST(Vpl, UnclampedFurnaceIsEnergyConserving) {
  for (float rho : {0.3f, 0.8f}) {
    Scene s = furnace(rho, 32);
    double mean = furnaceMean(s, 1e30f, 8, 20000);
    double expected = 1.0 / (1.0 - rho);
    RecordProperty("furnace_rho" + std::to_string(rho), std::to_string(mean) + " expected " + std::to_string(expected));
    // Unclamped VPLs are spiky near the walls' corners: a 3% tolerance over 8 iterations.
    EXPECT_NEAR(mean, expected, 0.03 * expected) << "rho " << rho;
  }
}

// Sampled direct light (next-event estimation with MIS over every emitting triangle) with
// VPLs for the indirect light only, and with a clamp whose loss the compensation gives back:
// the furnace's Le / (1 - rho) again, also when only one of 4 camera samples gets a cut.
TEST(Vpl, SampledDirectLightFurnaceIsEnergyConserving) {
  for (float rho : {0.3f, 0.8f}) {
    Scene s = furnace(rho, 16);
    LightcutsSettings ls = test::sampledDirectSettings(5000, 2.f, 5);
    test::MeanSe m = test::meanAndStandardError(test::lightcutsPassMeans(s, ls, 16));
    double expected = 1.0 / (1.0 - rho);
    RecordProperty("sampled_direct_rho" + std::to_string(rho),
                   std::to_string(m.mean) + " se " + std::to_string(m.se) + " expected " + std::to_string(expected));
    EXPECT_NEAR(m.mean, expected, 4 * m.se + 0.005 * expected) << "rho " << rho;
    EXPECT_LT(m.se, 0.01 * expected);
  }
}

TEST(Vpl, BruteForceAndLightcutsAgreeInTheFurnace) {
  Scene s = furnace(0.5f, 16);
  double lc = furnaceMean(s, 50.f, 4, 3000), bf = furnaceMean(s, 50.f, 4, 3000, true);
  EXPECT_NEAR(lc, bf, 0.01 * bf);
}

TEST(Vpl, ClampingLosesEnergyAndLessWithALargerBound) {
  Scene s = furnace(0.8f, 32);
  double expected = 5.0;
  double tight = furnaceMean(s, 0.5f, 4, 20000), loose = furnaceMean(s, 20.f, 4, 20000);
  RecordProperty("clamped", "b=0.5: " + std::to_string(tight) + " b=20: " + std::to_string(loose));
  EXPECT_LT(tight, 0.97 * expected);
  EXPECT_GT(loose, tight);
  EXPECT_LT(loose, expected * 1.01);
}

}  // namespace
}  // namespace plc
