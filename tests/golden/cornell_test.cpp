// Golden comparison, statistical: a low-spp render of the Cornell box agrees with the
// stored high-spp reference within the noise measured from independent renders.
//
// K independent renders at s spp give, per pixel, a mean m and a sample variance v across
// renders. If the renderer is unbiased, E[(m - ref)^2] = v/K + var(ref), where var(ref) is
// v * s / (K * S_ref) for a reference of S_ref spp. The test checks the measured MSE
// against that prediction, and the mean of the image with a z-test.
#include <gtest/gtest.h>

#include <cmath>

#include "image/image_io.h"
#include "image/metrics.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

// How the reference was made (tests/golden/data/README.md).
constexpr double kReferenceSpp = 16384;

TEST(Golden, CornellBoxLowSppAgreesWithReferenceWithinMeasuredNoise) {
  Image ref = readImage(test::sourcePath("tests/golden/data/cornell-box-128-ref.exr"));
  Scene scene = loadScene(test::sourcePath("scenes/cornell-box/cornell-box.json")).scene;
  scene.camera.width = ref.width;
  scene.camera.height = ref.height;
  const int K = 8, spp = 16;
  std::vector<Image> renders;
  for (int k = 0; k < K; ++k) renders.push_back(test::renderPath(scene, spp, 1, 1000 + uint64_t(k)));

  double mse = 0, predicted = 0, meanDiff = 0, meanVar = 0;
  const size_t n = ref.pixels.size() * 3;
  for (size_t i = 0; i < ref.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double m = 0, v = 0;
      for (const Image& r : renders) m += r.pixels[i][c];
      m /= K;
      for (const Image& r : renders) v += (r.pixels[i][c] - m) * (r.pixels[i][c] - m);
      v /= (K - 1);
      double d = m - ref.pixels[i][c];
      mse += d * d;
      predicted += v / K + v * spp / kReferenceSpp;
      meanDiff += d;
      meanVar += v / K;
    }
  mse /= n;
  predicted /= n;
  meanDiff /= n;
  // Pixels are independent: the variance of the mean difference is the mean variance / n.
  double meanSe = std::sqrt(meanVar / n / n);
  ASSERT_GT(predicted, 0);
  double ratio = mse / predicted;
  RecordProperty("mse", std::to_string(mse));
  RecordProperty("predicted_mse", std::to_string(predicted));
  // A biased image would push the ratio above 1 (bias^2 adds to the MSE); a wrong noise
  // model or a broken reference would push it away from 1 either way.
  EXPECT_GT(ratio, 0.8) << "mse " << mse << " predicted " << predicted;
  EXPECT_LT(ratio, 1.2) << "mse " << mse << " predicted " << predicted;
  EXPECT_LT(std::fabs(meanDiff), 4 * meanSe) << "mean difference " << meanDiff << " se " << meanSe;
}

}  // namespace
}  // namespace plc
