// Progressive lightcuts is consistent with clamping relaxation. In the furnace (radiance
// Le/(1-rho) everywhere; its corners are the geometry term's weak singularity), the RMS error
// of the running average keeps falling with alpha = 2/3 and stops falling with alpha = 0,
// whose clamping bias never goes away.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/tracer.h"
#include "render/film.h"
#include "render/lightcuts_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

struct Curve {
  std::vector<double> iterations, rms;
};

Curve furnaceConvergence(float alpha, int iterations) {
  Scene s = loadScene(test::sourcePath("scenes/furnace/furnace.json")).scene;
  for (Material& m : s.materials) {
    m.kd = rgb(0.8f);
    m.ke = rgb(1.f);
  }
  s.camera.width = s.camera.height = 16;
  s.finalize();
  const double expected = 5.0;
  Tracer tracer(s);
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.clamp = 1.f;  // a tight b_1: its bias is about 10% of the radiance
  ls.alpha = alpha;
  ls.seed = 21;
  ls.maxCut = 64;  // cheap iterations; lightcuts stays unbiased at any cut size
  LightcutsRenderer r(s, tracer, ls);
  Film film(16, 16);
  Curve c;
  for (int i = 1; i <= iterations; ++i) {
    film.addPass(r.renderPass(i - 1).image);
    if (i >= 4 && (i & (i - 1)) == 0) {  // powers of two
      Image avg = film.average();
      double se = 0;
      for (const RGB& p : avg.pixels)
        for (int ch = 0; ch < 3; ++ch) se += (p[ch] - expected) * (p[ch] - expected);
      c.iterations.push_back(i);
      c.rms.push_back(std::sqrt(se / double(avg.pixels.size() * 3)));
    }
  }
  return c;
}

// Least-squares slope of log rms against log iterations over points [from, end).
double logSlope(const Curve& c, size_t from) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  double n = double(c.rms.size() - from);
  for (size_t i = from; i < c.rms.size(); ++i) {
    double x = std::log(c.iterations[i]), y = std::log(c.rms[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Progressive, RelaxedClampingConvergesAndFixedClampingPlateaus) {
  const int iterations = 512;
  Curve relaxed = furnaceConvergence(2.f / 3.f, iterations);
  Curve fixed = furnaceConvergence(0.f, iterations);
  // Late half: iterations 32..512.
  double sRelaxed = logSlope(relaxed, 3), sFixed = logSlope(fixed, 3);
  RecordProperty("slope_alpha_2_3", std::to_string(sRelaxed));
  RecordProperty("slope_alpha_0", std::to_string(sFixed));
  RecordProperty("rms_end_alpha_2_3", std::to_string(relaxed.rms.back()));
  RecordProperty("rms_end_alpha_0", std::to_string(fixed.rms.back()));
  EXPECT_LT(sRelaxed, -0.15) << "alpha 2/3 must keep converging";
  EXPECT_GT(sFixed, -0.08) << "alpha 0 must plateau at its clamping bias";
  EXPECT_LT(relaxed.rms.back(), 0.5 * fixed.rms.back());
}

}  // namespace
}  // namespace plc
