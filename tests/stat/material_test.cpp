// Progressive lightcuts converges to the path tracer's image on every BSDF type (issue 11):
// the Cornell box with two spheres (scenes/cornell-materials), whose materials each test sets.
// Mirrors and glass are delta surfaces: camera, gather and light paths pass through them;
// very glossy metal is passed through the same way, below kVeryGlossyAlpha. Image mean and
// 8x8 block means of per-iteration images against the path tracer's, within their standard
// errors (stat/consistency.h).
#include <gtest/gtest.h>

#include "material/named.h"
#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

BsdfParams conductor(const char* metal, float alpha, Microfacet d = Microfacet::GGX) {
  BsdfParams p;
  p.type = BsdfType::Conductor;
  ComplexIor c = *namedConductor(metal);
  p.etaC = c.eta;
  p.kC = c.k;
  p.ks = rgb(1.f);
  p.alpha = alpha;
  p.distribution = d;
  return p;
}

BsdfParams plastic(RGB kd, float alpha, bool nonlinear = false) {
  BsdfParams p;
  p.type = BsdfType::Plastic;
  p.kd = kd;
  p.ks = rgb(1.f);
  p.eta = 1.49f;
  p.alpha = alpha;
  p.nonlinear = nonlinear;
  return p;
}

BsdfParams glass(BsdfType t) {
  BsdfParams p;
  p.type = t;
  p.eta = 1.5f;
  p.ks = rgb(1.f);
  p.kt = rgb(1.f);
  return p;
}

// The box at 32x32 with the spheres' materials replaced.
Scene box(const BsdfParams& left, const BsdfParams& right) {
  Scene s = loadScene(test::sourcePath("scenes/cornell-materials/cornell-materials.json")).scene;
  s.camera.width = s.camera.height = 32;
  for (size_t i = 0; i < s.materials.size(); ++i) {
    const BsdfParams* p = s.materialNames[i] == "sphere_left" ? &left : s.materialNames[i] == "sphere_right" ? &right : nullptr;
    if (p) static_cast<BsdfParams&>(s.materials[i]) = *p;
  }
  s.finalize();
  return s;
}

LightcutsSettings settings(bool sampledDirect) {
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.seed = 23;
  ls.maxCut = 50;
  ls.nestedMaxCut = 20;
  ls.compensate = true;  // the scene-scale clamp, relaxed with alpha 2/3, and compensation
  if (sampledDirect) ls.direct = LightcutsSettings::Direct::Sample;
  return ls;
}

void expectConsistent(const char* what, const BsdfParams& left, const BsdfParams& right, bool sampledDirect = false,
                      int iterations = 200) {
  Scene s = box(left, right);
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  std::vector<MeanSe> lc = lightcutsStats(s, settings(sampledDirect), iterations);
  expectAgreement(what, lc, pt, 0.015);
}

TEST(MaterialBox, MirrorAndGlassSpheres) {
  expectConsistent("mirror and glass", conductor("Ag", 0.f), glass(BsdfType::Dielectric));
}

TEST(MaterialBox, MirrorAndGlassSpheresWithSampledDirectLight) {
  expectConsistent("mirror and glass, sampled direct light", conductor("Ag", 0.f), glass(BsdfType::Dielectric), true);
}

TEST(MaterialBox, RoughConductors) {
  expectConsistent("rough conductors", conductor("Au", 0.3f, Microfacet::GGX), conductor("Cu", 0.15f, Microfacet::Beckmann));
}

TEST(MaterialBox, PlasticAndRoughPlastic) {
  expectConsistent("plastics", plastic(RGB{0.7f, 0.2f, 0.1f}, 0.f), plastic(RGB{0.1f, 0.2f, 0.6f}, 0.25f, true));
}

TEST(MaterialBox, RoughDiffuse) {
  BsdfParams a, b;
  a.type = b.type = BsdfType::RoughDiffuse;
  a.kd = RGB{0.8f, 0.7f, 0.3f};
  a.alpha = 0.3f;
  b.kd = rgb(0.6f);
  b.alpha = 1.f;
  expectConsistent("rough diffuse", a, b);
}

TEST(MaterialBox, ThinGlassAndVeryGlossyMetal) {
  expectConsistent("thin glass, very glossy metal", glass(BsdfType::ThinDielectric), conductor("Al", 0.04f));
}

// Just below the very-glossy threshold the metal is passed through (sampled, with next-event
// estimation at it); just above it, shaded with glossy VPLs. The two images agree within
// their noise: the image does not jump at the threshold. (Each side against the path tracer:
// ThinGlassAndVeryGlossyMetal below it, RoughConductors above it.)
TEST(MaterialBox, NoJumpAtTheVeryGlossyThreshold) {
  BsdfParams diffuse;
  diffuse.kd = rgb(0.5f);
  Scene below = box(diffuse, conductor("Au", kVeryGlossyAlpha * 0.95f));
  Scene above = box(diffuse, conductor("Au", kVeryGlossyAlpha * 1.05f));
  expectAgreement("below against above", lightcutsStats(below, settings(false), 200),
                  lightcutsStats(above, settings(false), 200), 0.015);
}

}  // namespace
}  // namespace plc
