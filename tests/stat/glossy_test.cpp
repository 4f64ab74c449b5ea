// Progressive lightcuts converges to the path tracer's image on glossy materials: full-BSDF
// VPLs (glossy light paths are no longer lost), clamping compensation (what the clamp
// removes comes back without bias), and Veach's adjoint correction for shading normals
// (light tracing and path tracing agree on meshes with vertex normals).
//
// Each iteration has a fresh VPL set and fresh trees, so iterations are independent, while
// the pixels of one iteration are not (one VPL set lights them all). The statistics therefore
// use per-iteration means, of the image and of each 8x8 block, as the samples.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/core.h>

#include "accel/tracer.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "render/lightcuts_renderer.h"
#include "render/path_renderer.h"
#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

Scene glossyBox(int size) {
  Scene s = loadScene(test::sourcePath("scenes/cornell-glossy/cornell-glossy.json")).scene;
  s.camera.width = s.camera.height = size;
  s.finalize();
  return s;
}

// The scene-scale default clamp of the glossy box is 534 (a VPL counts as no closer than
// 4 cm); this one (no closer than 1.4 m, in a 2.5 m box) removes a large part of the light.
constexpr float kTightClamp = 0.5f;

class GlossyBox : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene = new Scene(glossyBox(32));
    path = new std::vector<MeanSe>(pathStats(*scene, 64, 24, 5));
  }
  static void TearDownTestSuite() {
    delete path;
    delete scene;
  }
  static LightcutsSettings settings() {
    LightcutsSettings ls;
    ls.vpls = 4000;
    ls.seed = 17;
    ls.maxCut = 60;  // cheap iterations; the cut stays unbiased at any size
    ls.nestedMaxCut = 20;
    return ls;
  }
  static Scene* scene;
  static std::vector<MeanSe>* path;
};
Scene* GlossyBox::scene = nullptr;
std::vector<MeanSe>* GlossyBox::path = nullptr;

// Unclamped, lightcuts over full-BSDF VPLs is an unbiased estimate of the path tracer's
// image (slowly: nothing guards the 1/d^2 singularity).
TEST_F(GlossyBox, UnclampedLightcutsMatchesThePathTracer) {
  LightcutsSettings ls = settings();
  ls.clamp = 1e30f;
  ls.alpha = 0.f;
  expectAgreement("unclamped", lightcutsStats(*scene, ls, 300), *path);
}

// A tight fixed clamp (alpha = 0, so no relaxation helps) with compensation: unbiased too.
TEST_F(GlossyBox, CompensatedFixedClampMatchesThePathTracer) {
  LightcutsSettings ls = settings();
  ls.clamp = kTightClamp;
  ls.alpha = 0.f;
  ls.compensate = true;
  expectAgreement("compensated", lightcutsStats(*scene, ls, 200), *path, 0.015);
}

// Without compensation the same clamp is visibly biased: what the compensation test
// recovers is real.
TEST_F(GlossyBox, FixedClampWithoutCompensationIsBiased) {
  LightcutsSettings ls = settings();
  ls.clamp = kTightClamp;
  ls.alpha = 0.f;
  Agreement g = compare(lightcutsStats(*scene, ls, 100), *path);
  RecordProperty("clamped", fmt::format("image {:+.4f} (z {:+.2f}), worst block {:+.4f} (z {:+.2f})", g.imageRel,
                                        g.imageZ, g.worstBlockRel, g.worstBlockZ));
  EXPECT_LT(g.worstBlockZ, -8.0);
}

// Relaxation makes compensation cheaper: as b_i = b_1 i^alpha grows, fewer gather rays find
// the clamp active (the region d^2 < cos / b shrinks like 1/b).
TEST_F(GlossyBox, CompensationGetsCheaperAsTheClampRelaxes) {
  LightcutsSettings ls = settings();
  ls.clamp = kTightClamp;
  ls.alpha = 2.f / 3.f;
  ls.compensate = true;
  Scene s = glossyBox(64);
  Tracer tracer(s);
  LightcutsRenderer r(s, tracer, ls);
  auto hits = [&](int first, int count) {
    uint64_t h = 0;
    for (int i = first; i < first + count; ++i) {
      r.renderPass(i);
      h += r.lastStats().compensationHits;
    }
    return double(h);
  };
  // Iterations render independently: the 997th needs none of the ones before. By then b has
  // grown 100x, and the reach of the clamp sqrt(cos / b) 10x.
  double early = hits(0, 4), late = hits(996, 4);
  RecordProperty("compensation_hits", fmt::format("iterations 1-4: {}, 997-1000: {}", early, late));
  EXPECT_GT(early, 200.0);
  EXPECT_LT(late, 0.3 * early);
}

// A near-mirror floor (Ns = 1000): its glossy VPLs throw small, bright splotches, at full
// strength since the clamp bounds G and not the lobe. Progressive lightcuts with relaxation
// and compensation still converges to the path tracer's image; the splotches show up as
// variance (recorded: the per-iteration spread of the image mean against Ns = 90).
TEST(GlossyBoxNs1000, RelaxedAndCompensatedLightcutsMatchesThePathTracer) {
  Scene s = glossyBox(32);
  for (Material& m : s.materials)
    if (!isBlack(m.ks)) m.ns = 1000.f;
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 64, 24, 6);
  LightcutsSettings ls;
  ls.vpls = 4000;
  ls.seed = 29;
  ls.maxCut = 60;
  ls.compensate = true;  // the default clamp, relaxed with alpha 2/3
  const int iterations = 160;
  std::vector<MeanSe> lc = lightcutsStats(s, ls, iterations);
  expectAgreement("Ns 1000", lc, pt, 0.015);
  std::vector<MeanSe> lc90 = lightcutsStats(glossyBox(32), ls, iterations);
  // Per-iteration standard deviation of the 8x8 block means, averaged over blocks, relative
  // to the image mean.
  auto blockSpread = [&](const std::vector<MeanSe>& v) {
    double sum = 0;
    for (size_t k = 1; k < v.size(); ++k) sum += v[k].se * std::sqrt(double(iterations));
    return sum / double(v.size() - 1) / v[0].mean;
  };
  RecordProperty("per_iteration_block_sd", fmt::format("Ns 1000: {:.4f}, Ns 90: {:.4f} of the image mean",
                                                       blockSpread(lc), blockSpread(lc90)));
}

// --- Shading normals ------------------------------------------------------------------

// A room whose floor has bumpy vertex normals (tilted up to about 35 degrees), lit by a
// small downward-facing area light; the camera looks up at the ceiling, which only light
// reflected by the floor reaches. Walls are black, so every VPL that lights the ceiling sits
// on the floor, at least 2 m away: unclamped lightcuts has little variance here.
std::string bumpyRoom(const test::TempDir& dir) {
  std::string obj = "mtllib room.mtl\n";
  const int n = 12;
  Pcg32 rng = makeRng(3, 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      obj += fmt::format("v {} {} 0\n", -2.0 + 4.0 * i / n, -2.0 + 4.0 * j / n);
      Vec3f t = sampleUniformSphere(rng.next(), rng.next());
      Vec3f vn = normalize(Vec3f{0, 0, 1} + Vec3f{t.x, t.y, 0.f} * 0.7f);
      obj += fmt::format("vn {} {} {}\n", vn.x, vn.y, vn.z);
    }
  obj += "usemtl floor\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
      obj += fmt::format("f {0}//{0} {1}//{1} {2}//{2}\nf {0}//{0} {2}//{2} {3}//{3}\n", a, b, c, d);
    }
  int v0 = (n + 1) * (n + 1);
  auto quad = [&](const char* mtl, Vec3f p0, Vec3f p1, Vec3f p2, Vec3f p3) {
    for (Vec3f p : {p0, p1, p2, p3}) obj += fmt::format("v {} {} {}\n", p.x, p.y, p.z);
    obj += fmt::format("usemtl {}\nf {} {} {}\nf {} {} {}\n", mtl, v0 + 1, v0 + 2, v0 + 3, v0 + 1, v0 + 3, v0 + 4);
    v0 += 4;
  };
  quad("ceiling", {-2, -2, 2}, {-2, 2, 2}, {2, 2, 2}, {2, -2, 2});     // faces down
  quad("light", {0.6f, -0.3f, 1.9f}, {0.6f, 0.3f, 1.9f}, {1.2f, 0.3f, 1.9f}, {1.2f, -0.3f, 1.9f});  // faces down
  quad("black", {-2, -2, 0}, {2, -2, 0}, {2, -2, 2}, {-2, -2, 2});
  quad("black", {-2, 2, 0}, {-2, 2, 2}, {2, 2, 2}, {2, 2, 0});
  quad("black", {-2, -2, 0}, {-2, -2, 2}, {-2, 2, 2}, {-2, 2, 0});
  quad("black", {2, -2, 0}, {2, 2, 0}, {2, 2, 2}, {2, -2, 2});
  test::writeFile(dir.file("room.obj"), obj);
  test::writeFile(dir.file("room.mtl"),
                  "newmtl floor\nKd 0.8 0.8 0.8\nnewmtl ceiling\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0 0 0\nKe 20 20 20\n"
                  "newmtl black\nKd 0 0 0\n");
  test::writeFile(dir.file("room.json"), R"({
    "camera": {"eye": [-0.6, 0, 0.3], "target": [-0.6, 0, 2], "up": [0, 1, 0], "fov_y": 60, "width": 16, "height": 16},
    "meshes": [{"obj": "room.obj"}]
  })");
  return dir.file("room.json");
}

TEST(ShadingNormals, LightTracingAgreesWithPathTracingOnVertexNormals) {
  test::TempDir dir;
  Scene scene = loadScene(bumpyRoom(dir)).scene;
  std::vector<MeanSe> pt = pathStats(scene, 256, 16, 9);
  LightcutsSettings ls;
  ls.vpls = 4000;
  ls.seed = 23;
  ls.clamp = 1e30f;
  ls.alpha = 0.f;
  std::vector<MeanSe> lc = lightcutsStats(scene, ls, 200);
  Agreement g = compare(lc, pt);
  RecordProperty("agreement", fmt::format("image {:+.4f} (z {:+.2f}), worst block {:+.4f} (z {:+.2f})", g.imageRel,
                                          g.imageZ, g.worstBlockRel, g.worstBlockZ));
  EXPECT_LT(std::fabs(g.imageZ), kImageZ) << "lightcuts " << lc[0].mean << " +- " << lc[0].se << ", path "
                                          << pt[0].mean << " +- " << pt[0].se;
  EXPECT_LT(std::fabs(g.worstBlockZ), kBlockZ);
  EXPECT_LT(lc[0].se, 0.005 * pt[0].mean);
}

}  // namespace
}  // namespace plc
