// Progressive lightcuts converges to the path tracer's image on every BSDF type (issue 11):
// the Cornell box with two spheres (scenes/cornell-materials), whose materials each test sets.
// Mirrors and glass are delta surfaces: camera, gather and light paths pass through them;
// very glossy metal and plastic are passed through the same way, below kVeryGlossyAlpha. Image mean and
// 8x8 block means of per-iteration images against the path tracer's, within their standard
// errors (stat/consistency.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>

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

// The defaults' shape: several camera samples a pixel, one of them with a cut, path-traced
// compensation.
LightcutsSettings defaultsShape(bool sampledDirect) {
  LightcutsSettings ls = settings(sampledDirect);
  ls.spp = 4;
  ls.cutSamples = 1;
  ls.nestedMaxCut = 0;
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

// The classroom's chairs (../shared/scenes/bitterli): plastic at alpha 0.05 and metal at 0.1,
// both passed through, sampled with next-event estimation at them, no VPL on them.
TEST(MaterialBox, VeryGlossyPlasticAndMetal) {
  expectConsistent("very glossy plastic and metal", plastic(RGB{0.6f, 0.3f, 0.1f}, 0.05f), conductor("Cu", 0.1f));
}

// In the defaults' shape (defaultsShape), what a camera sample's shading point gathers
// through the mirror or the very glossy metal is path-traced from where the gather lands (its
// direct and indirect light, neither its emission nor its delta lobes, which the gather path
// counts itself): still the path tracer's image, with the VPLs' direct light (the path tracer's own next-event
// estimation there) and with the sampled one (the renderer's). Without the gather paths the
// image is 3.5% dark (z 7) and the worst block 20% (z 10.5).
TEST(MaterialBox, GatherPathsThroughMirrorAndVeryGlossyMetal) {
  Scene s = box(conductor("Ag", 0.f), conductor("Cu", 0.1f));
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  for (bool sampled : {false, true}) {
    LightcutsSettings ls = defaultsShape(sampled);
    expectAgreement(sampled ? "gather paths, sampled direct light" : "gather paths, VPL direct light",
                    lightcutsStats(s, ls, 100), pt, 0.015);
  }
}

// With sampled direct light, a camera path that meets a very glossy rough plastic follows its
// coat with the coat's probability and otherwise shades its base with the pixel's cut, as a
// smooth plastic's delta coat and base are (the direct light of both lobes estimated before
// the choice, the point lights per lobe). Plastic at alpha 0.1 with a light base, as the
// staircase's wood (../shared/scenes/bitterli), and at 0.05 with a dark one, against the path
// tracer, in the defaults' shape; then with a point light added to the area light, so that the
// point lights' share (the coat's by its exact cut, the base's in the camera cut) is checked too.
TEST(MaterialBox, VeryGlossyPlasticBaseShadedByTheCut) {
  Scene s = box(plastic(RGB{0.6f, 0.45f, 0.3f}, 0.1f), plastic(RGB{0.1f, 0.05f, 0.3f}, 0.05f));
  LightcutsSettings ls = defaultsShape(true);
  expectAgreement("very glossy plastic, its base shaded", lightcutsStats(s, ls, 100), pathStats(s, 32, 24, 3), 0.015);
  PointLight lamp;
  lamp.position = Vec3f{0.3f, -0.6f, 0.9f};
  lamp.intensity = rgb(1.5f);
  s.pointLights.push_back(lamp);
  s.finalize();
  expectAgreement("very glossy plastic, its base shaded, and a point light", lightcutsStats(s, ls, 100),
                  pathStats(s, 32, 24, 3), 0.015);
}

// Rough glass (Mitsuba's roughdielectric) is a pass-through surface that transmits: camera,
// gather and light paths cross it by sampling, and next-event estimation at it counts the
// lights behind it (the area light by the sampled direct light, a point light inside a sphere
// one by one, not by the point lights' cut, whose bounds are for the hemisphere above). The
// path tracer's light samples through it agree with its BSDF samples alone; lightcuts, in the
// defaults' shape and with VPL direct light, with the path tracer; then with a point light
// inside the GGX sphere, which only the light crossing the glass shows.
TEST(MaterialBox, RoughGlass) {
  BsdfParams a = glass(BsdfType::RoughDielectric), b = glass(BsdfType::RoughDielectric);
  a.alpha = 0.3f;
  a.distribution = Microfacet::GGX;
  b.alpha = 0.1f;
  b.distribution = Microfacet::Beckmann;
  Scene s = box(a, b);
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  PathSettings bsdfOnly;
  bsdfOnly.lightSampling = false;
  expectAgreement("rough glass, the path tracer by BSDF samples alone", pathStats(s, 32, 64, 5, bsdfOnly), pt, 0.015);
  expectAgreement("rough glass, sampled direct light", lightcutsStats(s, defaultsShape(true), 100), pt, 0.015);
  expectAgreement("rough glass, VPL direct light", lightcutsStats(s, settings(false), 100), pt, 0.015);
  PointLight lamp;
  lamp.position = Vec3f{-0.55f, 0.35f, -0.78f};  // the left sphere's centre
  lamp.intensity = rgb(1.f);
  s.pointLights.push_back(lamp);
  s.finalize();
  std::vector<MeanSe> lit = pathStats(s, 32, 24, 3);
  EXPECT_GT(lit[0].mean, pt[0].mean * 1.05);  // the lamp shows
  expectAgreement("rough glass around a point light", lightcutsStats(s, defaultsShape(true), 100), lit, 0.015);
}

// Anisotropic roughness (Mitsuba's alphaU, alphaV): the VPL integrators pass such surfaces
// through, as very glossy ones, with next-event estimation at them. A silver sphere of alpha
// 0.2 by 0.8 (GGX) and a plastic one of 0.4 by 0.1 (Beckmann; the spheres have no texture
// coordinates, so their frames are the normal's own), in the defaults' shape.
TEST(MaterialBox, AnisotropicMetalAndPlastic) {
  BsdfParams a = conductor("Ag", 0.2f, Microfacet::GGX), b = plastic(RGB{0.2f, 0.5f, 0.3f}, 0.4f);
  a.alphaV = 0.8f;
  b.alphaV = 0.1f;
  b.distribution = Microfacet::Beckmann;
  Scene s = box(a, b);
  expectAgreement("anisotropic metal and plastic", lightcutsStats(s, defaultsShape(true), 200), pathStats(s, 32, 48, 3),
                  0.015);
}

// Adaptive camera samples (LightcutsSettings::adaptive, render/adaptive.h): a pilot pass sets
// each pixel's count for the render. In the defaults' shape with the glass sphere and the
// very glossy plastic one, the counts spread widely (the spheres' pixels, whose samples
// scatter, take many; the walls' few), and the image stays the path tracer's: every pixel's
// estimate is the mean of its own samples. And each iteration stays independent of the
// others: a fresh renderer (a resumed render, another MPI rank) renders iteration 3 bit for
// bit as one that rendered 0 to 2 first does.
TEST(MaterialBox, AdaptiveCameraSamples) {
  Scene s = box(glass(BsdfType::Dielectric), plastic(RGB{0.6f, 0.45f, 0.3f}, 0.1f));
  LightcutsSettings ls = defaultsShape(true);
  ls.adaptive = true;
  Tracer tracer(s);
  LightcutsSettings withAov = ls;  // --aov samples: the counts as an image, the image unchanged
  withAov.aov = LightcutsSettings::Aov::Samples;
  LightcutsRenderer first(s, tracer, withAov);
  for (int i = 0; i < 3; ++i) first.renderPass(i);
  const std::vector<uint16_t>& counts = first.pixelSamples();
  ASSERT_EQ(counts.size(), size_t(s.camera.width * s.camera.height));
  int lowest = 1 << 20, highest = 0;
  for (uint16_t k : counts) {
    lowest = std::min(lowest, int(k));
    highest = std::max(highest, int(k));
  }
  RecordProperty("counts", fmt::format("{} to {} (spp {})", lowest, highest, ls.spp));
  EXPECT_EQ(lowest, 2);                // spp / 2
  EXPECT_GE(highest, 2 * ls.spp);      // of 8 spp at most
  Image third = first.renderPass(3).image;
  const Image& samples = first.aovImage();
  ASSERT_EQ(samples.pixels.size(), counts.size());
  for (size_t i = 0; i < counts.size(); ++i) ASSERT_EQ(samples.pixels[i].g, float(counts[i])) << "pixel " << i;
  LightcutsRenderer fresh(s, tracer, ls);
  Image again = fresh.renderPass(3).image;
  ASSERT_EQ(third.pixels.size(), again.pixels.size());
  EXPECT_EQ(std::memcmp(third.pixels.data(), again.pixels.data(), third.pixels.size() * sizeof(RGB)), 0);
  expectAgreement("adaptive camera samples", lightcutsStats(s, ls, 100), pathStats(s, 32, 24, 3), 0.015);
}

// The mean count chosen from iterations 0 and 1 (autoSpp): within its bounds from iteration 2
// on, the same whichever pass a renderer starts at (a resumed render, an MPI rank), and the
// image still the path tracer's.
// The defaults' shape with the camera samples chosen (8 in iterations 0 and 1).
LightcutsSettings chosenShape() {
  LightcutsSettings ls = defaultsShape(true);
  ls.adaptive = true;
  ls.autoSpp = true;
  ls.spp = 8;
  return ls;
}

TEST(MaterialBox, ChosenCameraSamples) {
  Scene s = box(glass(BsdfType::Dielectric), plastic(RGB{0.6f, 0.45f, 0.3f}, 0.1f));
  LightcutsSettings ls = chosenShape();
  Tracer tracer(s);
  LightcutsRenderer first(s, tracer, ls);
  first.renderPass(0);
  Image second = first.renderPass(1).image;
  EXPECT_EQ(first.lastStats().chosenSpp, 0);  // chosen now, used from iteration 2 on
  Image thirdPass = first.renderPass(2).image;
  const int k = first.lastStats().chosenSpp;
  RecordProperty("chosen", k);
  EXPECT_GE(k, LightcutsSettings::kAutoSppMin);
  EXPECT_LE(k, LightcutsSettings::kAutoSppMax);
  // The counts now have the chosen mean (by cost; at least k / 2 everywhere).
  int lowest = 1 << 20;
  for (uint16_t c : first.pixelSamples()) lowest = std::min(lowest, int(c));
  EXPECT_EQ(lowest, std::max(1, k / 2));
  Image fourth = first.renderPass(3).image;
  // Renderers that start later (resumed, an MPI rank's), or that skip from pass 0 to pass 2.
  for (int start : {1, 2, 3, -2}) {
    LightcutsRenderer fresh(s, tracer, ls);
    if (start < 0) fresh.renderPass(0);
    const int pass = start < 0 ? -start : start;
    Image again = fresh.renderPass(pass).image;
    const Image& want = pass == 1 ? second : pass == 2 ? thirdPass : fourth;
    ASSERT_EQ(want.pixels.size(), again.pixels.size());
    EXPECT_EQ(std::memcmp(want.pixels.data(), again.pixels.data(), want.pixels.size() * sizeof(RGB)), 0) << start;
    EXPECT_EQ(fresh.lastStats().chosenSpp, pass == 1 ? 0 : k) << start;
  }
  expectAgreement("chosen camera samples", lightcutsStats(s, ls, 60), pathStats(s, 32, 24, 3), 0.015);
}

// The compensation rays chosen with the count (autoCompensationSamples): 2 in iterations 0 and
// 1, then the chosen Kc within its bounds; a renderer that starts later gets the same Kc and
// image bit for bit, and the image is still the path tracer's.
TEST(MaterialBox, ChosenCompensationRays) {
  Scene s = box(plastic(RGB{0.5f, 0.5f, 0.5f}, 0.2f), plastic(RGB{0.6f, 0.45f, 0.3f}, 0.1f));
  LightcutsSettings ls = chosenShape();
  ls.autoCompensationSamples = true;
  Tracer tracer(s);
  LightcutsRenderer first(s, tracer, ls);
  first.renderPass(0);
  EXPECT_EQ(first.lastStats().chosenCompensationSamples, 0);
  // Compensation rays per camera sample: 2 in iteration 0 (8 samples a pixel), Kc from 2 on.
  const double perSample0 = double(first.lastStats().compensationRays) / (8.0 * s.camera.width * s.camera.height);
  first.renderPass(1);
  EXPECT_EQ(first.lastStats().chosenCompensationSamples, 0);
  Image third = first.renderPass(2).image;
  const int kc = first.lastStats().chosenCompensationSamples, k = first.lastStats().chosenSpp;
  double samples2 = 0.0;
  for (uint16_t c : first.pixelSamples()) samples2 += c;
  const double perSample2 = double(first.lastStats().compensationRays) / samples2;
  EXPECT_NEAR(perSample2 / perSample0, kc / 2.0, 0.2 * kc / 2.0) << perSample0 << " " << perSample2;
  // This box chooses other than the pilot's 2 (1: its near field is not its noise), so the
  // check above sees the chosen count used.
  EXPECT_NE(kc, LightcutsSettings::kAutoCompensationPilot);
  RecordProperty("chosen_compensation_rays", kc);
  RecordProperty("chosen_spp", k);
  EXPECT_GE(kc, 1);
  EXPECT_LE(kc, LightcutsSettings::kAutoCompensationMax);
  EXPECT_GE(k, LightcutsSettings::kAutoSppMin);
  Image fourth = first.renderPass(3).image;
  for (int start : {2, 3, -3}) {
    LightcutsRenderer fresh(s, tracer, ls);
    if (start < 0) fresh.renderPass(0);
    const int pass = start < 0 ? -start : start;
    Image again = fresh.renderPass(pass).image;
    const Image& want = pass == 2 ? third : fourth;
    ASSERT_EQ(want.pixels.size(), again.pixels.size());
    EXPECT_EQ(std::memcmp(want.pixels.data(), again.pixels.data(), want.pixels.size() * sizeof(RGB)), 0) << start;
    EXPECT_EQ(fresh.lastStats().chosenCompensationSamples, kc) << start;
    EXPECT_EQ(fresh.lastStats().chosenSpp, k) << start;
  }
  // Off without compensation (nothing to choose).
  LightcutsSettings plain = ls;
  plain.compensate = false;
  LightcutsRenderer without(s, tracer, plain);
  without.renderPass(2);
  EXPECT_EQ(without.lastStats().chosenCompensationSamples, 0);
  EXPECT_GT(without.lastStats().chosenSpp, 0);
  expectAgreement("chosen compensation rays", lightcutsStats(s, ls, 60), pathStats(s, 32, 24, 3), 0.015);
}

// Just below the very-glossy threshold the plastic and the metal are passed through (sampled,
// with next-event estimation at them); just above it, shaded with glossy VPLs. The two images
// agree within their noise: the image does not jump at the threshold. (Each side against the
// path tracer: VeryGlossyPlasticAndMetal below it, RoughConductors and PlasticAndRoughPlastic
// above it.)
TEST(MaterialBox, NoJumpAtTheVeryGlossyThreshold) {
  const RGB kd{0.2f, 0.5f, 0.3f};
  Scene below = box(plastic(kd, kVeryGlossyAlpha * 0.95f), conductor("Au", kVeryGlossyAlpha * 0.95f));
  Scene above = box(plastic(kd, kVeryGlossyAlpha * 1.05f), conductor("Au", kVeryGlossyAlpha * 1.05f));
  expectAgreement("below against above", lightcutsStats(below, settings(false), 200),
                  lightcutsStats(above, settings(false), 200), 0.015);
}

// Textured materials (issue 11): emission images, opacity masks and bump maps. Texture
// coordinates are planar (each triangle projected along its dominant normal axis, 2 (u, v)
// units per metre) on the triangles of the named materials; textures are made here.
void planarUvs(Scene& s, const std::string& material) {
  for (size_t t = 0; t < s.triangleCount(); ++t) {
    if (s.materialNames[size_t(s.triMaterial[t])] != material) continue;
    Vec3f n = vabs(s.geometricNormal(t));
    int axis = n.x > n.y && n.x > n.z ? 0 : n.y > n.z ? 1 : 2;
    for (int k = 0; k < 3; ++k) {
      Vec3f p = s.vertex(t, k);
      s.cornerUVs[3 * t + size_t(k)] = Vec2f{2.f * p[(axis + 1) % 3], 2.f * p[(axis + 2) % 3]};
    }
  }
}

int addTexture(Scene& s, int w, int h, const std::function<RGB(int, int)>& texel) {
  Texture t;
  t.width = w;
  t.height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.texels.push_back(texel(x, y));
  s.textures.push_back(t);
  return int(s.textures.size()) - 1;
}

Material& named(Scene& s, const std::string& name) {
  for (size_t i = 0; i < s.materials.size(); ++i)
    if (s.materialNames[i] == name) return s.materials[i];
  throw std::runtime_error("no material " + name);
}

// Against the path tracer with VPL direct light, and with sampled direct light too if asked.
void expectTexturedConsistent(const char* what, Scene s, bool alsoSampled = false, int iterations = 150,
                              double maxRelSe = 0.015) {
  s.finalize();
  std::vector<MeanSe> pt = pathStats(s, 32, 24, 3);
  for (bool sampled : {false, true}) {
    if (sampled && !alsoSampled) break;
    expectAgreement((std::string(what) + (sampled ? ", sampled direct light" : ", VPLs")).c_str(),
                    lightcutsStats(s, settings(sampled), iterations), pt, maxRelSe);
  }
}

BsdfParams diffuse(RGB kd) {
  BsdfParams p;
  p.kd = kd;
  return p;
}

// The ceiling light as a 4x4 checker of black and its full radiance: light samples, light
// paths and emission hits all read the image.
TEST(MaterialBox, EmissionImage) {
  Scene s = box(diffuse(rgb(0.6f)), plastic(RGB{0.1f, 0.2f, 0.6f}, 0.2f));
  planarUvs(s, "light");
  named(s, "light").keTexture = addTexture(s, 4, 4, [](int x, int y) { return rgb((x + y) % 2 ? 1.f : 0.f); });
  expectTexturedConsistent("emission image", s, true, 150, 0.02);
  // About half the light is black: the box gets about half the light.
  s.finalize();
  Scene plain = s;
  named(plain, "light").keTexture = -1;
  plain.finalize();
  double ratio = pathStats(s, 8, 4, 5)[0].mean / pathStats(plain, 8, 4, 5)[0].mean;
  EXPECT_GT(ratio, 0.3);
  EXPECT_LT(ratio, 0.7);
}

// Masked spheres: a constant opacity of 0.5 on one, stripes of opacity 0 and 1 on the other
// (every ray, shadow rays and light paths included, passes through the clear parts).
TEST(MaterialBox, OpacityMasks) {
  Scene s = box(diffuse(RGB{0.8f, 0.7f, 0.3f}), plastic(RGB{0.1f, 0.2f, 0.6f}, 0.2f));
  planarUvs(s, "sphere_left");
  named(s, "sphere_left").opacityTexture = addTexture(s, 4, 1, [](int x, int) { return rgb(x < 2 ? 1.f : 0.f); });
  named(s, "sphere_right").opacity = 0.5f;
  expectTexturedConsistent("opacity masks", s);
}

// A bump map on the white walls, floor and ceiling: a bumpy height field (2 by 2 bumps per
// texture repeat) that tilts shading normals by up to about 20 degrees. On the left sphere,
// glTF's textured materials: a normal map (the same bumps as tangent-space normals) and a
// metallic-roughness checker of gold-coloured rough metal (alpha 0.09) and rougher plastic
// (alpha 0.36) over that colour.
TEST(MaterialBox, BumpNormalAndMetallicRoughnessMaps) {
  Scene s = box(diffuse(rgb(0.6f)), plastic(RGB{0.1f, 0.2f, 0.6f}, 0.2f));
  planarUvs(s, "white");
  planarUvs(s, "sphere_left");
  Material& white = named(s, "white");
  white.bumpTexture = addTexture(s, 16, 16, [](int x, int y) {
    return rgb(0.5f + 0.5f * std::sin(kPi * float(x) / 4.f) * std::sin(kPi * float(y) / 4.f));
  });
  white.bumpScale = 0.15f;
  Material& ball = named(s, "sphere_left");
  static_cast<BsdfParams&>(ball) = plastic(RGB{0.9f, 0.7f, 0.3f}, 0.36f);
  ball.normalTexture = addTexture(s, 16, 16, [](int x, int y) {
    float a = 0.3f * std::cos(kPi * float(x) / 4.f), b = 0.3f * std::cos(kPi * float(y) / 4.f);
    Vec3f n = normalize(Vec3f{a, b, 1.f});
    return RGB{0.5f * (n.x + 1.f), 0.5f * (n.y + 1.f), 0.5f * (n.z + 1.f)};
  });
  ball.metallicRoughness = true;
  ball.metallic = 1.f;
  ball.roughness = 0.6f;
  ball.metallicTexture = ball.roughnessTexture = addTexture(s, 4, 4, [](int x, int y) {
    bool metal = (x + y) % 2 == 0;
    return RGB{0.f, metal ? 0.5f : 1.f, metal ? 1.f : 0.f};
  });
  expectTexturedConsistent("bump, normal and metallic-roughness maps", s);
}

}  // namespace
}  // namespace plc
