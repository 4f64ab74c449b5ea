// The two real interiors of ../shared/scenes/bitterli (Mitsuba 0.6 XML; not part of the
// project: skipped, saying so, where absent): each loads with nothing unsupported beyond the
// one warning docs/scene-format.md lists, renders without a NaN with the path tracer and with
// progressive lightcuts at low resolution, and lightcuts' image mean agrees with the path
// tracer's within 2% plus its measured noise (several minutes). `make test-slow` (label slow).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/core.h>

#include "accel/tracer.h"
#include "render/lightcuts_renderer.h"
#include "render/path_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

namespace fs = std::filesystem;

struct Mean {
  double value = 0, se = 0;  // the image mean over passes and its standard error
  size_t nonFinite = 0;
};

template <typename Renderer>
Mean meanOver(Renderer& r, int passes) {
  Mean m;
  std::vector<double> means;
  for (int i = 0; i < passes; ++i) {
    Image img = r.renderPass(i).image;
    double sum = 0;
    for (const RGB& c : img.pixels) {
      if (!isFinite(c)) ++m.nonFinite;
      sum += average(c);
    }
    means.push_back(sum / double(img.pixels.size()));
  }
  test::MeanSe ms = test::meanAndStandardError(means);
  m.value = ms.mean;
  m.se = ms.se;
  return m;
}

void checkScene(const std::string& name, int width, int height, size_t allowedWarnings, int iterations) {
  fs::path file = fs::path(test::sourcePath("../shared/scenes/bitterli")) / name / "scene.xml";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (see the shared scenes' README)";
  LoadedScene ls = loadScene(file.string());
  for (const std::string& w : ls.warnings) std::printf("warning: %s\n", w.c_str());
  EXPECT_LE(ls.warnings.size(), allowedWarnings);
  Scene& s = ls.scene;
  s.camera.width = width;
  s.camera.height = height;
  Tracer tracer(s);
  PathRenderer pt(s, tracer, PathSettings{}, 64, 1);
  Mean p = meanOver(pt, 64);
  LightcutsSettings settings;
  settings.vpls = 20000;
  settings.maxCut = 100;
  settings.compensate = true;
  settings.seed = 2;
  LightcutsRenderer lc(s, tracer, settings);
  Mean l = meanOver(lc, iterations);
  EXPECT_EQ(p.nonFinite, 0u);
  EXPECT_EQ(l.nonFinite, 0u);
  double rel = (l.value - p.value) / p.value;
  ::testing::Test::RecordProperty(name, fmt::format("path {:.5f} +- {:.5f}, lightcuts {:.5f} +- {:.5f} ({:+.2f}%)", p.value,
                                                    p.se, l.value, l.se, 100 * rel));
  // Within 2%, plus three of the difference's standard errors: at this size one iteration's
  // image mean swings by about 80% (the few pixels a bright VPL or compensation path lands on
  // weigh heavily in 2304), so the mean of a few hundred iterations is only known to a few
  // percent. The 5-minute renders at 640x360 pin it to under 1% (docs/results.md).
  double se = std::sqrt(p.se * p.se + l.se * l.se) / p.value;
  EXPECT_LT(std::fabs(rel), 0.02 + 3.0 * se) << "path tracer " << p.value << ", lightcuts " << l.value << " (se " << se << ")";
}

TEST(Bitterli, ClassroomLightcutsMatchesThePathTracer) { checkScene("classroom", 64, 36, 0, 400); }
// Rough plastic (GGX 0.1) on most of the staircase makes glossy-to-glossy light paths whose
// VPLs are rare and bright: the estimate's tail is heavy and its mean arrives late (at 64
// iterations it is typically 5-10% low, at 400 within 2.5%), so this one runs longer.
TEST(Bitterli, StaircaseLightcutsMatchesThePathTracer) { checkScene("staircase", 36, 64, 1, 1200); }

}  // namespace
}  // namespace plc
