// Lightcuts is an unbiased estimate of the VPL sum: with one VPL set and fresh random
// representatives per tree build, the mean of many lightcut images is the brute-force image.
// Each pass of the two integrators uses the same camera rays (same seed and pass index), so
// the per-pass difference is the lightcut error alone.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/tracer.h"
#include "image/metrics.h"
#include "render/lightcuts_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

struct DiffStats {
  double meanDiff = 0, meanSe = 0;  // over all pixels and channels
  double chi2PerDof = 0;            // per-pixel z^2, averaged
  double meanRelError = 0;          // mean |lightcut - brute| / brute of single passes
};

DiffStats lightcutMinusBrute(const std::string& scenePath, int size, size_t vpls, float errorRatio, int passes,
                             bool fresh = true) {
  Scene scene = loadScene(test::sourcePath(scenePath)).scene;
  scene.camera.width = scene.camera.height = size;
  Tracer tracer(scene);
  LightcutsSettings ls;
  ls.vpls = vpls;
  ls.errorRatio = errorRatio;
  ls.sameVplSet = true;
  ls.freshRepresentatives = fresh;
  ls.seed = 77;
  LightcutsRenderer lc(scene, tracer, ls);
  ls.bruteForce = true;
  LightcutsRenderer bf(scene, tracer, ls);
  const size_t n = size_t(size) * size * 3;
  std::vector<double> sum(n, 0.0), sum2(n, 0.0);
  double relSum = 0;
  size_t relCount = 0;
  Image brute;
  for (int k = 0; k < passes; ++k) {
    Image a = lc.renderPass(k).image;
    Image b = bf.renderPass(k).image;
    for (size_t i = 0; i < a.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        double d = double(a.pixels[i][c]) - double(b.pixels[i][c]);
        sum[3 * i + c] += d;
        sum2[3 * i + c] += d * d;
        if (b.pixels[i][c] > 1e-3f) {
          relSum += std::fabs(d) / b.pixels[i][c];
          ++relCount;
        }
      }
  }
  DiffStats st;
  double varSum = 0;
  size_t dof = 0;
  for (size_t i = 0; i < n; ++i) {
    double m = sum[i] / passes;
    double var = (sum2[i] - passes * m * m) / (passes - 1);
    st.meanDiff += m;
    varSum += var / passes;
    if (var > 1e-12) {
      st.chi2PerDof += m * m / (var / passes);
      ++dof;
    }
  }
  st.meanDiff /= double(n);
  st.meanSe = std::sqrt(varSum) / double(n);
  st.chi2PerDof = dof > 0 ? st.chi2PerDof / double(dof) : 0.0;
  st.meanRelError = relCount > 0 ? relSum / double(relCount) : 0.0;
  return st;
}

TEST(Lightcuts, MeanOverFreshTreesIsTheBruteForceImage) {
  // A loose error ratio makes cuts small and the estimate noisy: a sharper test of bias.
  for (float err : {0.02f, 0.2f}) {
    DiffStats st = lightcutMinusBrute("scenes/cornell-box/cornell-box.json", 24, 4000, err, 48);
    RecordProperty("fresh_mean_diff_err" + std::to_string(err), std::to_string(st.meanDiff) + " se " + std::to_string(st.meanSe) +
                                                                   " chi2/dof " + std::to_string(st.chi2PerDof));
    EXPECT_LT(std::fabs(st.meanDiff), 4.0 * st.meanSe) << "error " << err << " mean " << st.meanDiff << " se " << st.meanSe;
    // With t-distributed z (47 dof), E[z^2] = 47/45; a bias would inflate it.
    EXPECT_LT(st.chi2PerDof, 1.3) << "error " << err;
    EXPECT_GT(st.chi2PerDof, 0.7) << "error " << err;
  }
}

TEST(Lightcuts, ShadingTheCutWithItsOwnRepresentativesIsBiasedUpward) {
  // Walter 2005's shading reuses the representatives that chose the cut: measurably
  // biased (which is why plc draws fresh ones by default).
  DiffStats st = lightcutMinusBrute("scenes/cornell-box/cornell-box.json", 24, 4000, 0.2f, 48, false);
  RecordProperty("walter_mean_diff", std::to_string(st.meanDiff) + " se " + std::to_string(st.meanSe));
  EXPECT_GT(st.meanDiff, 4.0 * st.meanSe) << "mean " << st.meanDiff << " se " << st.meanSe;
}

TEST(Lightcuts, SingleCutsStayNearTheErrorRatio) {
  // Per pixel, a lightcut is within about the error ratio of the brute-force VPL sum.
  DiffStats st = lightcutMinusBrute("scenes/cornell-glossy/cornell-glossy.json", 24, 4000, 0.02f, 2);
  EXPECT_LT(st.meanRelError, 0.02);
}

}  // namespace
}  // namespace plc
