// Mixtures of materials (Material::mixA, mixB: Mitsuba's blendbsdf and mixturebsdf; a glTF
// metallic between 0 and 1) are drawn per surface point, which is an unbiased estimate of the
// mixture in every integrator: the furnace with a mixture of two albedos gives the radiance
// of their mixed albedo, not of either, and on the Cornell box progressive lightcuts
// converges to the path tracer's image of the mixture, which lies strictly between the
// images of its two components.
#include <gtest/gtest.h>

#include <filesystem>

#include "material/named.h"
#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

// The furnace (every surface emits Le = 1) whose surfaces are a mixture: albedo `a` with
// probability 1 - w, `b` with probability w. Its radiance is 1 / (1 - ((1 - w) a + w b)).
Scene mixedFurnace(float a, float b, float w, int size) {
  Scene s = loadScene(test::sourcePath("scenes/furnace/furnace.json")).scene;
  s.camera.width = s.camera.height = size;
  Material first, second;
  first.kd = rgb(a);
  second.kd = rgb(b);
  const int base = int(s.materials.size());
  s.materials.push_back(first);
  s.materials.push_back(second);
  s.materialNames.push_back("first");
  s.materialNames.push_back("second");
  for (int i = 0; i < base; ++i) {
    Material& m = s.materials[size_t(i)];
    m.ke = rgb(1.f);
    m.mixA = base;
    m.mixB = base + 1;
    m.mixWeight = w;
  }
  s.finalize();
  return s;
}

TEST(Mixture, FurnaceGivesTheMixedAlbedosRadiance) {
  const float a = 0.2f, b = 0.9f, w = 0.4f;
  const double expected = 1.0 / (1.0 - ((1.0 - w) * a + w * b));  // 1.923; a alone 1.25, b alone 10
  Scene s = mixedFurnace(a, b, w, 32);
  std::vector<double> path;
  for (int i = 0; i < 8; ++i) path.push_back(imageMean(test::renderPath(s, 8, 1, 700 + uint64_t(i))));
  MeanSe pt = test::meanAndStandardError(path);
  LightcutsSettings ls = test::sampledDirectSettings(5000, 2.f, 31);
  MeanSe lc = test::meanAndStandardError(test::lightcutsPassMeans(s, ls, 16));
  ::testing::Test::RecordProperty("path", fmt::format("{:.4f} se {:.4f}", pt.mean, pt.se));
  ::testing::Test::RecordProperty("lightcuts", fmt::format("{:.4f} se {:.4f}", lc.mean, lc.se));
  EXPECT_NEAR(pt.mean, expected, 0.01 * expected) << "se " << pt.se;
  EXPECT_LT(pt.se, 0.003 * expected);
  EXPECT_NEAR(lc.mean, expected, 0.015 * expected) << "se " << lc.se;
  EXPECT_LT(lc.se, 0.005 * expected);
}

// The Cornell box's white surfaces as (1 - w) their diffuse white + w dark rough aluminium: the
// mixture's image against the path tracer's, and the path tracer's against the components'.
TEST(Mixture, CornellBoxMixtureRendersLikeThePathTracer) {
  Scene s = at32("scenes/cornell-box/cornell-box.json");
  const int white = materialIndex(s, "white");
  ASSERT_GE(white, 0);
  Material metal = s.materials[size_t(white)];
  metal.type = BsdfType::Conductor;
  ComplexIor al = *namedConductor("Al");
  metal.etaC = al.eta;
  metal.kC = al.k;
  metal.ks = rgb(0.4f);  // a dark metal: far from the white's image
  metal.kd = RGB{};
  metal.alpha = 0.3f;
  metal.distribution = Microfacet::GGX;
  Scene diffuse = s, metallic = s;
  metallic.materials[size_t(white)] = metal;
  diffuse.finalize();
  metallic.finalize();
  Material mix = s.materials[size_t(white)];  // keeps the shape's emission (none) and opacity
  mix.mixA = int(s.materials.size());
  mix.mixB = mix.mixA + 1;
  mix.mixWeight = 0.5f;
  s.materials.push_back(s.materials[size_t(white)]);
  s.materials.push_back(metal);
  s.materialNames.push_back("white diffuse");
  s.materialNames.push_back("white metal");
  s.materials[size_t(white)] = mix;
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 9);
  expectAgreement("mixture, lightcuts", lightcutsStats(s, smallLightcuts(67), 100), pt, 0.015);
  // Strictly between the components: a rounded weight would give one of them.
  MeanSe d = pathStats(diffuse, 32, 24, 10)[0], m = pathStats(metallic, 32, 24, 11)[0];
  ::testing::Test::RecordProperty("means", fmt::format("diffuse {:.4f}, mixture {:.4f}, metal {:.4f}", d.mean, pt[0].mean, m.mean));
  const double hi = std::max(d.mean, m.mean), lo = std::min(d.mean, m.mean);
  EXPECT_GT(hi - lo, 0.1 * hi);  // the components differ clearly
  EXPECT_GT(pt[0].mean, lo + 0.2 * (hi - lo));
  EXPECT_LT(pt[0].mean, hi - 0.2 * (hi - lo));
}

// glTF's metallic 0.3 on the exported Cornell box's white surfaces (roughness 0.6): a metal at
// 30% of the points, rough plastic at the rest, in progressive lightcuts as in the path tracer
// (Gltf.FractionalMetallicIsTheMetalWithThatProbability checks the 30%).
TEST(Mixture, GltfFractionalMetallicRendersLikeThePathTracer) {
  Scene s = at32("scenes/cornell-box/gltf/cornell-box.gltf");
  const int white = materialIndex(s, "white");
  ASSERT_GE(white, 0);
  Material& m = s.materials[size_t(white)];
  m.type = BsdfType::Plastic;  // the non-metal: rough plastic over the base colour
  m.ks = rgb(1.f);
  m.eta = 1.5f;
  m.distribution = Microfacet::GGX;
  m.metallicRoughness = true;
  m.metallic = 0.3f;
  m.roughness = 0.6f;
  m.alpha = alphaFromRoughness(0.6f);
  m.metallicTexture = m.roughnessTexture = -1;
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 12);
  expectAgreement("glTF metallic 0.3, lightcuts", lightcutsStats(s, smallLightcuts(71), 100), pt, 0.015);
}

// Mitsuba 3's principled BSDF on the exported Cornell box's white surfaces: metal at 30% of the
// points, glass (rough, transmitting sqrt(base_color)) at 14%, rough plastic at the rest
// (Mitsuba.PrincipledIsTheMetallicRoughnessModel checks the shares), in progressive lightcuts
// as in the path tracer.
TEST(Mixture, MitsubaPrincipledRendersLikeThePathTracer) {
  test::TempDir dir;
  const std::string from = test::sourcePath("scenes/cornell-box/mitsuba");
  for (const char* f : {"mesh0_white.obj", "mesh0_green.obj", "mesh0_red.obj", "mesh0_light.obj"})
    std::filesystem::copy_file(from + "/" + f, dir.file(f));
  std::string xml = test::readFile(from + "/cornell-box.xml");
  const std::string white = R"(<bsdf type="diffuse"><rgb name="reflectance" value="0.803922, 0.803922, 0.803922"/></bsdf>)";
  const size_t at = xml.find(white);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, white.size(), R"(<bsdf type="principled"><rgb name="base_color" value="0.8, 0.75, 0.7"/>
      <float name="metallic" value="0.3"/><float name="spec_trans" value="0.2"/><float name="roughness" value="0.5"/></bsdf>)");
  test::writeFile(dir.file("cornell-box.xml"), xml);
  LoadedScene ls = loadScene(dir.file("cornell-box.xml"));
  EXPECT_TRUE(ls.warnings.empty());
  Scene& s = ls.scene;
  s.camera.width = s.camera.height = 32;
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 13);
  expectAgreement("Mitsuba principled, lightcuts", lightcutsStats(s, smallLightcuts(73), 100), pt, 0.015);
}

}  // namespace
}  // namespace plc
