// Lightcuts is an unbiased estimate of the VPL sum: for one VPL set and fixed shading points,
// the mean of lightcuts over many tree builds (fresh random representatives) is the
// brute-force sum. The shading points, the VPLs and the brute-force values are computed once;
// only the trees change from sample to sample. A tree's representatives serve every pixel,
// so the pixels' errors are correlated within one tree: standard errors come from the
// spread of the per-tree image means, which are independent.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "accel/tracer.h"
#include "lightcuts/light_tree_builder.h"
#include "lightcuts/lightcut.h"
#include "render/surface.h"
#include "scene/scene_loader.h"
#include "test_util.h"
#include "vpl/vpl_generator.h"

namespace plc {
namespace {

struct CutFixture {
  Scene scene;
  std::unique_ptr<Tracer> tracer;
  VplSet vpls;
  std::vector<ShadingPoint> points;
  std::vector<double> brute;  // luminance of the brute-force sum per point
};

CutFixture prepare(const std::string& scenePath, int size, size_t vplCount, float clamp) {
  CutFixture s;
  s.scene = loadScene(test::sourcePath(scenePath)).scene;
  s.tracer = std::make_unique<Tracer>(s.scene);
  VplSettings vs;
  vs.count = vplCount;
  vs.seed = 77;
  s.vpls = generateVpls(s.scene, *s.tracer, vs);
  const Camera& cam = s.scene.camera;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      float px = (float(x) + 0.5f) * float(cam.width) / float(size), py = (float(y) + 0.5f) * float(cam.height) / float(size);
      Ray ray{cam.eye, cam.direction(px, py), kInfinity};
      Hit hit;
      if (!s.tracer->intersect(ray, hit)) continue;
      SurfacePoint surf = surfacePoint(s.scene, ray, hit);
      ShadingPoint sp = shadingPoint(s.scene, surf, hit, ray);
      if (!sp.bsdf.isZero()) s.points.push_back(sp);
    }
  // Brute force over one tree's light arrays (the same lights, in leaf order).
  LightTrees trees = buildLightTrees(VplSet(s.vpls), 0);
  const LightTreeView* views = trees.view;
  auto visible = [&](const Ray& r) { return !s.tracer->occluded(r); };
  for (const ShadingPoint& sp : s.points) s.brute.push_back(luminance(bruteForceVpls(views, kLightKinds, sp, clamp, visible).radiance));
  return s;
}

struct Estimate {
  double meanDiff = 0, se = 0;  // image mean of lightcut - brute force, over trees
  double meanRelError = 0;      // mean over points and trees of |lightcut - brute| / brute
};

// shareOffset > 0: point i is shaded by shadeCut() with the cut chosen at point i + shareOffset
// (mod the count), as cut sharing does with a neighbour's.
// sampled: glossy clusters shaded by lights drawn at the point (CutWorkspace::repRng).
Estimate lightcutMinusBrute(const CutFixture& s, float errorRatio, float clamp, int treeCount, bool independent,
                            size_t shareOffset = 0, bool sampled = false) {
  CutSettings cs;
  cs.errorRatio = errorRatio;
  cs.clamp = clamp;
  cs.independentShadingReps = independent;
  auto visible = [&](const Ray& r) { return !s.tracer->occluded(r); };
  std::vector<double> perTree(size_t(treeCount), 0.0), relSums(size_t(treeCount), 0.0);
  std::vector<size_t> relCounts(size_t(treeCount), 0);
  // Trees in parallel, each result in its own slot: the same numbers for any thread count.
  tbb::parallel_for(0, treeCount, [&](int t) {
    std::vector<CutEntry> heap(size_t(cs.maxCut + 8));
    std::vector<int32_t> cutTrees(heap.size());
    std::vector<NodeRef> cutRefs(heap.size());
    int cutCount = 0;
    CutWorkspace ws{heap.data(), int(heap.size())};
    CutWorkspace rec{heap.data(), int(heap.size()), cutTrees.data(), cutRefs.data(), &cutCount};
    Pcg32 rng = makeRng(5, uint64_t(t));
    if (sampled) ws.repRng = rec.repRng = &rng;
    LightTrees trees = buildLightTrees(VplSet(s.vpls), uint64_t(1000 + t));
    const LightTreeView* views = trees.view;
    double diff = 0;
    for (size_t i = 0; i < s.points.size(); ++i) {
      double lc;
      if (shareOffset > 0) {
        lightcut(views, kLightKinds, s.points[(i + shareOffset) % s.points.size()], cs, rec, visible);
        lc = luminance(
            shadeCut(views, cutTrees.data(), cutRefs.data(), cutCount, s.points[i], clamp, visible, ws.repRng).radiance);
      } else {
        lc = luminance(lightcut(views, kLightKinds, s.points[i], cs, ws, visible).radiance);
      }
      diff += lc - s.brute[i];
      if (s.brute[i] > 1e-3) {
        relSums[size_t(t)] += std::fabs(lc - s.brute[i]) / s.brute[i];
        ++relCounts[size_t(t)];
      }
    }
    perTree[size_t(t)] = diff / double(s.points.size());
  });
  double relSum = 0;
  size_t relCount = 0;
  for (int t = 0; t < treeCount; ++t) {
    relSum += relSums[size_t(t)];
    relCount += relCounts[size_t(t)];
  }
  Estimate e;
  test::MeanSe m = test::meanAndStandardError(perTree);
  e.meanDiff = m.mean;
  e.se = m.se;
  e.meanRelError = relCount ? relSum / double(relCount) : 0.0;
  return e;
}

std::string describe(const Estimate& e) {
  return std::to_string(e.meanDiff) + " se " + std::to_string(e.se) + " (" + std::to_string(e.meanDiff / e.se) + " se)";
}

double imageMean(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return m / double(v.size());
}

TEST(Lightcuts, MeanOverFreshTreesIsTheBruteForceSum) {
  // Error ratio 1 makes cuts small and the estimate noisy: a sharper test of bias.
  const float clamp = 50.f;
  CutFixture s = prepare("scenes/cornell-box/cornell-box.json", 24, 4000, clamp);
  ASSERT_GT(s.points.size(), 400u);
  for (float err : {0.02f, 1.f}) {
    Estimate e = lightcutMinusBrute(s, err, clamp, err < 0.1f ? 100 : 800, true);
    RecordProperty("fresh_mean_diff_err" + std::to_string(err), describe(e));
    EXPECT_LT(std::fabs(e.meanDiff), 4.0 * e.se) << "error " << err << ": " << describe(e);
    // The test has power: a bias of 1% of the image would show.
    EXPECT_LT(e.se, 0.01 / 4 * imageMean(s.brute)) << "error " << err;
  }
}

TEST(Lightcuts, ACutChosenAtAnotherPointShadesWithoutBias) {
  // Cut sharing (LightcutsSettings::cutShare) shades a neighbour's cut; here the cut of a point
  // beside it in a 24 x 24 grid of the image (about 20 pixels away), in the glossy box:
  // oriented and glossy VPLs, diffuse and glossy receivers.
  const float clamp = 50.f;
  CutFixture s = prepare("scenes/cornell-glossy/cornell-glossy.json", 24, 4000, clamp);
  ASSERT_GT(s.points.size(), 400u);
  Estimate e = lightcutMinusBrute(s, 0.02f, clamp, 100, true, 1);
  RecordProperty("shared_mean_diff", describe(e));
  EXPECT_LT(std::fabs(e.meanDiff), 4.0 * e.se) << describe(e);
  // Power: a bias of 1% of the image would show.
  EXPECT_LT(e.se, 0.01 / 4 * imageMean(s.brute));
}

TEST(Lightcuts, GlossyClustersShadedByLightsDrawnAtThePointStayUnbiased) {
  // --sampled-reps: the glossy box's glossy clusters shaded by a light drawn at each point
  // down the tree by the children's bounds, weighted by I_j / P(j), in lightcut() (small cuts,
  // error ratio 1: a sharp test) and in a neighbour's cut shaded by shadeCut().
  const float clamp = 50.f;
  CutFixture s = prepare("scenes/cornell-glossy/cornell-glossy.json", 24, 4000, clamp);
  ASSERT_GT(s.points.size(), 400u);
  Estimate own = lightcutMinusBrute(s, 1.f, clamp, 400, true, 0, true);
  Estimate shared = lightcutMinusBrute(s, 0.02f, clamp, 100, true, 1, true);
  Estimate build = lightcutMinusBrute(s, 1.f, clamp, 400, true, 0, false);
  RecordProperty("sampled_mean_diff", describe(own));
  RecordProperty("sampled_shared_mean_diff", describe(shared));
  RecordProperty("build_time_mean_diff", describe(build));
  for (const Estimate* e : {&own, &shared}) {
    EXPECT_LT(std::fabs(e->meanDiff), 4.0 * e->se) << describe(*e);
    EXPECT_LT(e->se, 0.01 / 4 * imageMean(s.brute));  // power: a bias of 1% of the image would show
  }
  // What it is for: the image mean of one tree's cuts varies less than with the build-time
  // representatives, and single cuts are closer to the brute-force sum.
  EXPECT_LT(own.se, build.se) << describe(own) << " against " << describe(build);
  EXPECT_LT(own.meanRelError, build.meanRelError);
}

TEST(Lightcuts, ShadingTheCutWithItsOwnRepresentativesIsBiasedUpward) {
  // Walter 2005's shading reuses the representatives that chose the cut: measurably
  // biased (which is why plc shades with independent ones by default).
  const float clamp = 50.f;
  CutFixture s = prepare("scenes/cornell-box/cornell-box.json", 24, 4000, clamp);
  Estimate e = lightcutMinusBrute(s, 1.f, clamp, 400, false);
  RecordProperty("walter_mean_diff", describe(e));
  EXPECT_GT(e.meanDiff, 4.0 * e.se) << describe(e);
}

TEST(Lightcuts, SingleCutsStayNearTheErrorRatio) {
  // Per pixel, a lightcut is within about the error ratio of the brute-force VPL sum.
  const float clamp = 50.f;
  CutFixture s = prepare("scenes/cornell-glossy/cornell-glossy.json", 24, 4000, clamp);
  Estimate e = lightcutMinusBrute(s, 0.02f, clamp, 4, true);
  RecordProperty("mean_rel_error", std::to_string(e.meanRelError));
  EXPECT_LT(e.meanRelError, 0.02);
}

}  // namespace
}  // namespace plc
