// The plc command as a user runs it: outputs, errors, determinism across thread counts.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <regex>

#include "image/image_io.h"
#include "image/metrics.h"
#include "test_util.h"

namespace plc {
namespace {

using test::runPlc;
using test::TempDir;

const std::string kFurnace = test::sourcePath("scenes/furnace/furnace.json");
const std::string kCornellBox = test::sourcePath("scenes/cornell-box/cornell-box.json");

TEST(Cli, RenderWritesEveryOutputAndCompareReportsOneLine) {
  TempDir dir;
  auto r = runPlc("render " + kFurnace + " --spp 2 --iterations 2 -q -o " + dir.file("a.exr") + " -o " + dir.file("a.pfm") +
                  " -o " + dir.file("sub/a.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("a.exr")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("a.pfm")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("sub/a.png")));
  auto c = runPlc("compare " + dir.file("a.exr") + " " + dir.file("a.pfm") + " --diff " + dir.file("d.exr"));
  ASSERT_EQ(c.exitCode, 0) << c.err;
  EXPECT_TRUE(std::regex_match(c.out, std::regex("rms=0 relmse=0 mean_a=\\S+ mean_b=\\S+\n"))) << c.out;
  Image d = readImage(dir.file("d.exr"));
  EXPECT_EQ(d.width, 64);
}

TEST(Cli, SameSeedSameImageForAnyThreadCount) {
  TempDir dir;
  std::string common = " render " + kFurnace + " --spp 3 --iterations 2 -q ";
  ASSERT_EQ(runPlc(common + "--threads 1 --seed 9 -o " + dir.file("t1.pfm")).exitCode, 0);
  ASSERT_EQ(runPlc(common + "--threads 2 --seed 9 -o " + dir.file("t2.pfm")).exitCode, 0);
  ASSERT_EQ(runPlc(common + "--threads 2 --seed 10 -o " + dir.file("s10.pfm")).exitCode, 0);
  EXPECT_EQ(test::readFile(dir.file("t1.pfm")), test::readFile(dir.file("t2.pfm")));
  EXPECT_NE(test::readFile(dir.file("t1.pfm")), test::readFile(dir.file("s10.pfm")));
  // Lightcuts too, on the blinds (portal light paths, glossy slats, sun and sky).
  std::string lc = " render " + test::sourcePath("scenes/blinds/blinds.json") +
                   " --integrator lightcuts --vpls 3000 --width 48 --height 48 --iterations 2 -q --seed 4 ";
  ASSERT_EQ(runPlc(lc + "--threads 1 -o " + dir.file("l1.pfm")).exitCode, 0);
  ASSERT_EQ(runPlc(lc + "--threads 2 -o " + dir.file("l2.pfm")).exitCode, 0);
  EXPECT_EQ(test::readFile(dir.file("l1.pfm")), test::readFile(dir.file("l2.pfm")));
  // And with clamping compensation (its gather rays and nested cuts draw from the pixel's
  // random stream), through the blinds' portal.
  ASSERT_EQ(runPlc(lc + "--compensate --clamp 20 --threads 1 -o " + dir.file("c1.pfm")).exitCode, 0);
  ASSERT_EQ(runPlc(lc + "--compensate --clamp 20 --threads 2 -o " + dir.file("c2.pfm")).exitCode, 0);
  EXPECT_EQ(test::readFile(dir.file("c1.pfm")), test::readFile(dir.file("c2.pfm")));
  EXPECT_NE(test::readFile(dir.file("c1.pfm")), test::readFile(dir.file("l1.pfm")));
  // And with glossy clusters shaded by lights drawn at each point (--sampled-reps: the
  // pixel's own stream; the blinds' slats make glossy VPLs).
  ASSERT_EQ(runPlc(lc + "--sampled-reps --threads 1 -o " + dir.file("r1.pfm")).exitCode, 0);
  ASSERT_EQ(runPlc(lc + "--sampled-reps --threads 2 -o " + dir.file("r2.pfm")).exitCode, 0);
  EXPECT_EQ(test::readFile(dir.file("r1.pfm")), test::readFile(dir.file("r2.pfm")));
  EXPECT_NE(test::readFile(dir.file("r1.pfm")), test::readFile(dir.file("l1.pfm")));
}

TEST(Cli, ResolutionOverrideAndSceneRenderDefaults) {
  TempDir dir;
  // furnace.json sets "spp": 16 in its render block; --width/--height override the camera.
  auto r = runPlc("render " + kFurnace + " --iterations 1 --width 20 --height 10 -o " + dir.file("x.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  Image img = readImage(dir.file("x.exr"));
  EXPECT_EQ(img.width, 20);
  EXPECT_EQ(img.height, 10);
  EXPECT_NE(r.err.find("x 16 spp"), std::string::npos) << r.err;
}

TEST(Cli, StatsReportRaysAndTheLightcutsIteration) {
  TempDir dir;
  auto p = runPlc("render " + kFurnace + " --iterations 2 --spp 1 --stats -q -o " + dir.file("p.exr"));
  ASSERT_EQ(p.exitCode, 0) << p.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(p.out, m, std::regex("\"rays\": ([0-9]+)"))) << p.out;
  EXPECT_GE(std::stoull(m[1]), 2u * 64 * 64);  // at least the camera rays
  auto l = runPlc("render " + kFurnace + " --integrator lightcuts --vpls 3000 --iterations 2 --no-compensate --stats -q -o " +
                  dir.file("l.exr") + " --aov cutsize");
  ASSERT_EQ(l.exitCode, 0) << l.err;
  for (const char* key : {"\"vpls_oriented\": [1-9]", "\"tree_build_seconds\": ", "\"mean_cut\": [1-9]",
                          "\"shadow_rays\": [1-9]", "\"bytes_per_vpl\": 10[0-9]", "\"nonfinite_samples\": 0",
                          "\"vpls_glossy\": 0", "\"compensate\": false", "\"compensation_rays\": 0"})
    EXPECT_TRUE(std::regex_search(l.out, std::regex(key))) << key << " in " << l.out;
  Image cut = readImage(dir.file("l_cutsize.exr"));
  EXPECT_GT(imageMean(cut), 1.0);
  // Compensation: one gather ray per shading point, and the glossy box's glossy VPLs.
  auto c = runPlc("render " + test::sourcePath("scenes/cornell-glossy/cornell-glossy.json") +
                  " --integrator lightcuts --vpls 3000 --iterations 2 --width 32 --height 32 --spp 1 --clamp 20 "
                  "--compensate --stats -q -o " + dir.file("c.exr"));
  ASSERT_EQ(c.exitCode, 0) << c.err;
  for (const char* key : {"\"vpls_glossy\": [1-9]", "\"compensate\": true", "\"compensation_rays\": [1-9]",
                          "\"compensation_hits\": [1-9]", "\"compensation_shadow_rays\": [1-9]"})
    EXPECT_TRUE(std::regex_search(c.out, std::regex(key))) << key << " in " << c.out;
}

// --aov samples: each pixel's camera samples per iteration, averaged over the iterations. With
// --adaptive the first iteration takes --spp everywhere and the later ones the pixel's count,
// between --spp / 2 and 8 --spp; without it, --spp everywhere.
TEST(Cli, SamplesAovShowsTheAdaptiveCounts) {
  TempDir dir;
  const std::string common = " --integrator lightcuts --vpls 2000 --width 24 --height 24 --spp 4 --iterations 3 -q";
  auto a = runPlc("render " + kCornellBox + common + " --aov samples -o " + dir.file("a.exr"));
  ASSERT_EQ(a.exitCode, 0) << a.err;
  Image s = readImage(dir.file("a_samples.exr"));
  ASSERT_EQ(s.pixels.size(), size_t(24 * 24));
  float lo = 1e30f, hi = 0.f;
  for (const RGB& p : s.pixels) {
    lo = std::min(lo, p.r);
    hi = std::max(hi, p.r);
    EXPECT_EQ(p.r, p.g);
  }
  EXPECT_GE(lo, (4.f + 2.f * 2.f) / 3.f - 1e-5f);
  EXPECT_LE(hi, (4.f + 2.f * 32.f) / 3.f + 1e-5f);
  EXPECT_LT(lo, hi) << "adaptive counts differ between pixels";
  // The AOV does not change the image.
  auto b = runPlc("render " + kCornellBox + common + " -o " + dir.file("b.exr"));
  ASSERT_EQ(b.exitCode, 0) << b.err;
  Image ia = readImage(dir.file("a.exr")), ib = readImage(dir.file("b.exr"));
  ASSERT_EQ(ia.pixels.size(), ib.pixels.size());
  EXPECT_EQ(std::memcmp(ia.pixels.data(), ib.pixels.data(), ia.pixels.size() * sizeof(RGB)), 0);
  auto u = runPlc("render " + kCornellBox + common + " --no-adaptive --aov samples -o " + dir.file("u.exr"));
  ASSERT_EQ(u.exitCode, 0) << u.err;
  for (const RGB& p : readImage(dir.file("u_samples.exr")).pixels) ASSERT_EQ(p.r, 4.f);
  auto p = runPlc("render " + kCornellBox + " --integrator path --iterations 1 -q --aov samples -o " + dir.file("p.exr"));
  EXPECT_NE(p.exitCode, 0);
  EXPECT_NE(p.err.find("--aov samples needs --integrator lightcuts or vpl"), std::string::npos) << p.err;
}

// Without a render block or options, lightcuts renders with the defaults that won at equal
// time (docs/lightcuts.md, "Default settings"): 20000 VPLs, cuts of at most 100, sampled
// direct light, 4 camera samples a pixel of which one gets a cut, path-traced compensation.
// The Mitsuba export of the Cornell box has no render block: a user's scene.
TEST(Cli, LightcutsDefaultsAreTheEqualTimeSettings) {
  TempDir dir;
  const std::string scene = test::sourcePath("scenes/cornell-box/mitsuba/cornell-box.xml");
  auto d = runPlc("render " + scene +
                  " --integrator lightcuts --iterations 1 --width 32 --height 32 --stats -q -o " + dir.file("d.exr"));
  ASSERT_EQ(d.exitCode, 0) << d.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(d.out, m, std::regex("\"vpls\": ([0-9]+)"))) << d.out;
  EXPECT_NEAR(std::stod(m[1]), 20000.0, 2000.0);
  ASSERT_TRUE(std::regex_search(d.out, m, std::regex("\"max_cut\": ([0-9]+)"))) << d.out;
  EXPECT_LE(std::stoi(m[1]), 100);
  for (const char* key : {"\"compensate\": true", "\"compensation_rays\": [1-9]", "\"direct_rays\": [1-9]"})
    EXPECT_TRUE(std::regex_search(d.out, std::regex(key))) << key << " in " << d.out;
  // 8 camera samples a pixel, each with its sampled direct light (a light and a BSDF ray, or
  // none where a sample sees the light itself), one of them with a cut.
  ASSERT_TRUE(std::regex_search(d.out, m, std::regex("\"direct_rays\": ([0-9]+)"))) << d.out;
  EXPECT_GE(std::stoull(m[1]), 2u * 8 * 32 * 32 / 2);
  EXPECT_LE(std::stoull(m[1]), 2u * 8 * 32 * 32);
  ASSERT_TRUE(std::regex_search(d.out, m, std::regex("\"mean_cut\": ([0-9.]+)"))) << d.out;
  EXPECT_GT(std::stod(m[1]), 1.0);
  // The command line still wins.
  auto c = runPlc("render " + scene +
                  " --integrator lightcuts --iterations 1 --width 32 --height 32 --spp 1 --direct vpl --stats -q -o " +
                  dir.file("c.exr"));
  ASSERT_EQ(c.exitCode, 0) << c.err;
  EXPECT_TRUE(std::regex_search(c.out, std::regex("\"direct_rays\": 0"))) << c.out;
}

TEST(Cli, CompensateWithThePathTracerIsAnError) {
  TempDir dir;
  auto r = runPlc("render " + kFurnace + " --integrator path --compensate -o " + dir.file("x.exr"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--compensate applies to the lightcuts and vpl integrators"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.exr")));
  // A scene's render block that turns compensation on (blinds) is for the VPL integrators:
  // the path tracer renders that scene without complaint.
  auto blinds = runPlc("render " + test::sourcePath("scenes/blinds/blinds.json") +
                       " --integrator path --width 8 --height 8 --iterations 1 -q -o " + dir.file("b.pfm"));
  EXPECT_EQ(blinds.exitCode, 0) << blinds.err;
  auto bad = runPlc("converge " + kFurnace + " --reference " + dir.file("none.exr") + " --compensation maybe");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--compensation: 'maybe' is neither off nor on"), std::string::npos) << bad.err;
}

TEST(Cli, InfoPrintsSceneStatistics) {
  auto r = runPlc("info " + test::sourcePath("scenes/cornell-box/cornell-box.json"));
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("triangles: 20"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("emitters: 2 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds:"), std::string::npos);
  EXPECT_NE(r.out.find("portals: 0"), std::string::npos) << r.out;
  auto blinds = runPlc("info " + test::sourcePath("scenes/blinds/blinds.json"));
  ASSERT_EQ(blinds.exitCode, 0);
  EXPECT_NE(blinds.out.find("portals: 1, 3.84 m^2"), std::string::npos) << blinds.out;  // the 2.4 x 1.6 m window
}

TEST(Cli, BadInputExitsTwoWithOneLineAndLeavesOutputsAlone) {
  TempDir dir;
  test::writeFile(dir.file("bad.json"), "{\"camera\": ");
  test::writeFile(dir.file("keep.exr"), "precious");
  struct Case {
    std::string args, mention;
  } cases[] = {
      {"render " + dir.file("bad.json") + " -o " + dir.file("keep.exr"), "bad.json"},
      {"render " + dir.file("missing.json") + " -o " + dir.file("keep.exr"), "missing.json"},
      {"render " + kFurnace + " -o " + dir.file("out.jpg"), "out.jpg"},
      {"render " + kFurnace + " --width 0", "width"},
      {"render " + kFurnace + " --spp -3", "spp"},
      {"compare " + dir.file("keep.exr") + " " + dir.file("keep.exr"), "keep.exr"},
      {"info " + dir.path().string(), "directory"},
  };
  for (const Case& c : cases) {
    auto r = runPlc(c.args);
    EXPECT_EQ(r.exitCode, 2) << c.args;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
  }
  EXPECT_EQ(test::readFile(dir.file("keep.exr")), "precious");
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.jpg")));
}

TEST(Cli, RenderBlockUnknownKeyIsAnError) {
  TempDir dir;
  std::string scene = test::readFile(kFurnace);
  scene.replace(scene.find("\"spp\": 16"), 9, "\"sppp\": 16");
  std::filesystem::copy(test::sourcePath("scenes/furnace/furnace.obj"), dir.file("furnace.obj"));
  std::filesystem::copy(test::sourcePath("scenes/furnace/furnace.mtl"), dir.file("furnace.mtl"));
  test::writeFile(dir.file("f.json"), scene);
  auto r = runPlc("render " + dir.file("f.json") + " -o " + dir.file("o.exr"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("unknown key 'sppp'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace plc
