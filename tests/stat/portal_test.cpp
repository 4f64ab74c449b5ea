// Portals: with the sky and sun let in through a portal, VPL rendering matches closed forms
// and the path tracer (which knows nothing of portals), and agrees with rendering without
// the portal, whose light paths start on a disk around the whole scene.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "accel/tracer.h"
#include "core/sampling.h"
#include "core/rng.h"
#include "image/metrics.h"
#include "render/direct_light.h"
#include "render/lightcuts_renderer.h"
#include "test_util.h"
#include "vpl/vpl_generator.h"

namespace plc {
namespace {

int addMaterial(Scene& s, const char* name, float kd) {
  Material m;
  m.kd = rgb(kd);
  s.materials.push_back(m);
  s.materialNames.push_back(name);
  return int(s.materials.size()) - 1;
}

void addQuad(Scene& s, Vec3f a, Vec3f b, Vec3f c, Vec3f d, int material) {
  uint32_t base = uint32_t(s.positions.size());
  s.positions.insert(s.positions.end(), {a, b, c, d});
  s.indices.insert(s.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  s.triMaterial.insert(s.triMaterial.end(), {material, material});
  s.cornerNormals.resize(s.triMaterial.size() * 3, Vec3f{});
  s.cornerUVs.resize(s.triMaterial.size() * 3, Vec2f{});
}

// A closed 2 x 2 x h box around the origin with a square hole of side a in its ceiling,
// centered over the origin; the portal covers the hole and faces down into the box.
constexpr float kHalf = 1.f, kHeight = 1.5f, kHole = 0.8f;

Scene boxWithSkylight(float floorKd, float wallKd, bool portal) {
  Scene s;
  int floorM = addMaterial(s, "floor", floorKd), wallM = addMaterial(s, "wall", wallKd);
  const float r = kHalf, h = kHeight, x = kHole / 2;
  addQuad(s, {-r, -r, 0}, {r, -r, 0}, {r, r, 0}, {-r, r, 0}, floorM);
  addQuad(s, {-r, -r, 0}, {r, -r, 0}, {r, -r, h}, {-r, -r, h}, wallM);
  addQuad(s, {-r, r, 0}, {r, r, 0}, {r, r, h}, {-r, r, h}, wallM);
  addQuad(s, {-r, -r, 0}, {-r, r, 0}, {-r, r, h}, {-r, -r, h}, wallM);
  addQuad(s, {r, -r, 0}, {r, r, 0}, {r, r, h}, {r, -r, h}, wallM);
  // The ceiling around the hole.
  addQuad(s, {-r, x, h}, {r, x, h}, {r, r, h}, {-r, r, h}, wallM);
  addQuad(s, {-r, -r, h}, {r, -r, h}, {r, -x, h}, {-r, -x, h}, wallM);
  addQuad(s, {-r, -x, h}, {-x, -x, h}, {-x, x, h}, {-r, x, h}, wallM);
  addQuad(s, {x, -x, h}, {r, -x, h}, {r, x, h}, {x, x, h}, wallM);
  if (portal) {
    Portal p;
    p.corner = Vec3f{-x, -x, h};
    p.e1 = Vec3f{0, kHole, 0};  // cross(e1, e2) = -z: into the box
    p.e2 = Vec3f{kHole, 0, 0};
    p.n = Vec3f{0, 0, -1};
    p.area = kHole * kHole;
    s.portals.push_back(p);
  }
  s.camera = Camera::lookAt(Vec3f{0, 0, 1}, Vec3f{0, 0, 0}, Vec3f{0, 1, 0}, 2.f, 16, 16);
  return s;
}

using test::MeanSe;
using test::meanAndStandardError;

// Mean and standard error over independent lightcut iterations (fresh VPLs and trees each).
MeanSe lightcutsMean(const Scene& s, int iterations, size_t vpls, float clamp, bool brute = false) {
  LightcutsSettings ls;
  ls.vpls = vpls;
  ls.clamp = clamp;
  ls.alpha = 0.f;
  ls.bruteForce = brute;
  ls.seed = 21;
  return meanAndStandardError(test::lightcutsPassMeans(s, ls, iterations));
}

// Sampled direct light (sun exactly, sky through the portal with MIS) with a clamp tight
// enough that its compensation carries much of the indirect light.
LightcutsSettings sampledDirectSettings(uint64_t seed) { return test::sampledDirectSettings(4000, 1.f, seed); }

// Differential area at the origin to the hole: the corner form of the parallel-rectangle
// form factor, four quadrants of a/2 x a/2 at height h.
double holeFormFactor() {
  double A = (kHole / 2) / kHeight, B = A;
  double fq = 1.0 / (2 * M_PI) *
              (A / std::sqrt(1 + A * A) * std::atan(B / std::sqrt(1 + A * A)) +
               B / std::sqrt(1 + B * B) * std::atan(A / std::sqrt(1 + B * B)));
  return 4 * fq;
}

// Black walls, a floor of albedo 0.5 and a sky of radiance 2 through the portal: the floor
// below the hole sees only the sky, so its radiance is rho L F(hole) = kSkylitFloor F(hole).
constexpr double kSkylitFloor = 0.5 * 2.0;
Scene skylitBlackBox() {
  Scene s = boxWithSkylight(0.5f, 0.f, true);
  s.hasEnvironment = true;
  s.environment.radiance = rgb(2.f);
  s.finalize();
  return s;
}

// Clamping compensation through a portal: with a clamp tight enough to cut most of the sky's
// light on the floor (G from the portal's VPLs reaches 0.44, the clamp is 0.15), the gather
// rays that leave through the portal give the rest back.
TEST(Portal, CompensationThroughAPortalRecoversTheClampedSky) {
  Scene s = skylitBlackBox();
  double expected = kSkylitFloor * holeFormFactor();
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.clamp = 0.15f;
  ls.alpha = 0.f;
  ls.seed = 22;
  MeanSe clamped = meanAndStandardError(test::lightcutsPassMeans(s, ls, 8));
  ls.compensate = true;
  MeanSe compensated = meanAndStandardError(test::lightcutsPassMeans(s, ls, 256));
  RecordProperty("clamped", std::to_string(clamped.mean) + " se " + std::to_string(clamped.se));
  RecordProperty("compensated", std::to_string(compensated.mean) + " se " + std::to_string(compensated.se) +
                                    " expected " + std::to_string(expected));
  EXPECT_LT(clamped.mean, 0.8 * expected);
  EXPECT_NEAR(compensated.mean, expected, 4 * compensated.se + 0.002 * expected);
  EXPECT_LT(compensated.se, 0.01 * expected);
}

TEST(Portal, SkyThroughAPortalMatchesTheFormFactor) {
  // Black walls: the floor below the hole sees the sky through it and nothing else, so its
  // radiance is rho L F(hole). The portal's VPLs carry exactly that light.
  Scene s = skylitBlackBox();
  double expected = kSkylitFloor * holeFormFactor();
  for (bool brute : {false, true}) {
    MeanSe m = lightcutsMean(s, 8, 5000, 1e30f, brute);
    RecordProperty(brute ? "brute" : "lightcuts", std::to_string(m.mean) + " se " + std::to_string(m.se) +
                                                      " expected " + std::to_string(expected));
    EXPECT_NEAR(m.mean, expected, 0.01 * expected) << (brute ? "brute force" : "lightcuts") << " se " << m.se;
  }
  // Every VPL is inside the box (or on the portal), none outside.
  Tracer tracer(s);
  VplSettings vs;
  vs.count = 5000;
  VplSet set = generateVpls(s, tracer, vs);
  EXPECT_TRUE(set.of(LightKind::Directional).empty());
  for (const Vpl& v : set.of(LightKind::Oriented)) {
    ASSERT_LE(std::fabs(v.p.x), kHalf + 1e-4f);
    ASSERT_LE(std::fabs(v.p.y), kHalf + 1e-4f);
    ASSERT_LE(v.p.z, kHeight + 1e-4f);
  }
}

// Sampled direct light: the sky through the portal by solid angle (a spherical rectangle),
// with and without the portal (then by cosine over the hemisphere): rho L F(hole) again.
TEST(Portal, SampledSkyMatchesTheFormFactor) {
  double expected = kSkylitFloor * holeFormFactor();
  for (bool portal : {true, false}) {
    Scene s = boxWithSkylight(0.5f, 0.f, portal);
    s.hasEnvironment = true;
    s.environment.radiance = rgb(2.f);
    s.finalize();
    LightcutsSettings ls;
    ls.vpls = 500;
    ls.alpha = 0.f;
    ls.direct = LightcutsSettings::Direct::Sample;
    ls.seed = 23;
    MeanSe m = meanAndStandardError(test::lightcutsPassMeans(s, ls, 16));
    RecordProperty(portal ? "portal" : "no_portal", std::to_string(m.mean) + " se " + std::to_string(m.se) +
                                                        " expected " + std::to_string(expected));
    EXPECT_NEAR(m.mean, expected, 4 * m.se + 0.002 * expected) << (portal ? "portal" : "no portal");
    // Through the portal the floor sees a uniformly sampled, unoccluded hole: almost no noise.
    if (portal) {
      EXPECT_LT(m.se, 0.002 * expected);
    }
  }
}

// Where compensation paths leave the sky to BSDF samples (DirectLighting::skyByBsdf): only
// where the portal's solid angle is at least the threshold (checked against the exact solid
// angle above the hole), never from behind it, and only when the sky is the only light sampled.
TEST(Portal, SkyIsLeftToBsdfSamplesOnlyWhereThePortalLooksLarge) {
  Scene s = boxWithSkylight(0.5f, 0.5f, true);
  s.hasEnvironment = true;
  s.environment.radiance = rgb(1.f);
  s.finalize();
  DirectLighting direct(s);
  const Portal& q = s.portals[0];
  Pcg32 rng = makeRng(5, 1);
  int wide = 0, narrow = 0;
  for (int i = 0; i < 4000; ++i) {
    Vec3f p{(2.f * rng.next() - 1.f) * kHalf, (2.f * rng.next() - 1.f) * kHalf, rng.next() * kHeight};
    SphericalRect sr{};
    float omega = makeSphericalRect(q.corner, q.e1, q.e2, p, sr) ? sr.solidAngle : 0.f;
    bool byBsdf = direct.skyByBsdf(p);
    (byBsdf ? wide : narrow) += 1;
    bool above = std::fabs(p.x) < kHole / 2 && std::fabs(p.y) < kHole / 2;
    if (byBsdf && above) {
      EXPECT_GE(omega, DirectLighting::kSkyByBsdfSolidAngle) << p.x << " " << p.y << " " << p.z;
    }
    // Well below the threshold, the light sample stays.
    if (omega < 0.5f * DirectLighting::kSkyByBsdfSolidAngle) {
      EXPECT_FALSE(byBsdf) << p.x << " " << p.y << " " << p.z;
    }
  }
  EXPECT_GT(wide, 0);
  EXPECT_GT(narrow, 0);
  EXPECT_FALSE(direct.skyByBsdf(Vec3f{0, 0, kHeight + 0.5f}));  // outside, behind the portal
  // With a second light to sample (an area light), the sky keeps its light sample everywhere.
  Scene lit = boxWithSkylight(0.5f, 0.5f, true);
  lit.hasEnvironment = true;
  lit.environment.radiance = rgb(1.f);
  Material e;
  e.ke = rgb(1.f);
  lit.materials.push_back(e);
  lit.materialNames.push_back("lamp");
  addQuad(lit, {-0.1f, -0.1f, 0.5f}, {-0.1f, 0.1f, 0.5f}, {0.1f, 0.1f, 0.5f}, {0.1f, -0.1f, 0.5f},
          int(lit.materials.size()) - 1);
  lit.finalize();
  EXPECT_FALSE(DirectLighting(lit).skyByBsdf(Vec3f{0, 0, kHeight - 0.05f}));
  EXPECT_TRUE(direct.skyByBsdf(Vec3f{0, 0, kHeight - 0.05f}));
}

TEST(Portal, SunAndSkyMatchThePathTracerWithAndWithoutThePortal) {
  // Grey walls: indirect light from portal paths. The path tracer is the reference; the
  // same scene without the portal is a second VPL estimate of the same image.
  auto scene = [](bool portal) {
    Scene s = boxWithSkylight(0.5f, 0.6f, portal);
    s.hasEnvironment = true;
    s.environment.radiance = rgb(0.5f);
    s.directionalLights.push_back({normalize(Vec3f{0.15f, 0.1f, -1.f}), rgb(3.f)});
    s.camera = Camera::lookAt(Vec3f{0.5f, 0.5f, 1.2f}, Vec3f{-0.3f, -0.2f, 0.f}, Vec3f{0, 0, 1}, 70.f, 32, 32);
    s.finalize();
    return s;
  };
  Scene withPortal = scene(true), without = scene(false);
  std::vector<double> pt;
  for (int i = 0; i < 16; ++i) pt.push_back(imageMean(test::renderPath(withPortal, 32, 1, 100 + uint64_t(i))));
  MeanSe ref = meanAndStandardError(pt);
  // Unclamped, so that every estimate is unbiased (and spiky: many iterations).
  MeanSe a = lightcutsMean(withPortal, 48, 4000, 1e30f), b = lightcutsMean(without, 48, 4000, 1e30f);
  RecordProperty("path", std::to_string(ref.mean) + " se " + std::to_string(ref.se));
  RecordProperty("portal", std::to_string(a.mean) + " se " + std::to_string(a.se));
  RecordProperty("no_portal", std::to_string(b.mean) + " se " + std::to_string(b.se));
  for (const MeanSe& m : {a, b}) {
    double z = (m.mean - ref.mean) / std::sqrt(m.se * m.se + ref.se * ref.se);
    EXPECT_LT(std::fabs(z), 4.0) << "mean " << m.mean << " se " << m.se << " path " << ref.mean << " se " << ref.se;
    EXPECT_LT(m.se, 0.02 * ref.mean);  // tight enough to mean something
  }
  // The portal puts the budget where it counts: a lower spread per iteration.
  EXPECT_LT(a.se, b.se);

  // Sampled direct light (sampledDirectSettings): the same image mean.
  LightcutsSettings ls = sampledDirectSettings(24);
  MeanSe c = meanAndStandardError(test::lightcutsPassMeans(withPortal, ls, 24));
  RecordProperty("sampled_direct", std::to_string(c.mean) + " se " + std::to_string(c.se));
  double z = (c.mean - ref.mean) / std::sqrt(c.se * c.se + ref.se * ref.se);
  EXPECT_LT(std::fabs(z), 4.0) << "mean " << c.mean << " se " << c.se << " path " << ref.mean << " se " << ref.se;
  EXPECT_LT(c.se, a.se);  // and with less noise than all-VPL

  // The blinds' settings: the compensation's light path-traced (its BSDF directions are also
  // where the path goes on, and the first shares the direct light's BSDF ray), two
  // compensation rays per camera sample: the same mean again.
  ls.nestedMaxCut = 0;
  ls.compensationSamples = 2;
  ls.seed = 25;
  MeanSe d = meanAndStandardError(test::lightcutsPassMeans(withPortal, ls, 24));
  RecordProperty("path_traced_compensation", std::to_string(d.mean) + " se " + std::to_string(d.se));
  z = (d.mean - ref.mean) / std::sqrt(d.se * d.se + ref.se * ref.se);
  EXPECT_LT(std::fabs(z), 4.0) << "mean " << d.mean << " se " << d.se << " path " << ref.mean << " se " << ref.se;
  EXPECT_LT(d.se, 0.02 * ref.mean);
}

// A thin glass pane's material, of index eta.
int addPane(Scene& s, float eta) {
  Material pane;
  pane.type = BsdfType::ThinDielectric;
  pane.eta = eta;
  pane.ks = rgb(1.f);
  pane.kt = rgb(1.f);
  s.materials.push_back(pane);
  s.materialNames.push_back("pane");
  return int(s.materials.size()) - 1;
}

TEST(Portal, LightPathsCarryWhatGlassBeforeThePortalLetsIn) {
  // A 2 x 2 x 1.5 box open at the top, its opening the portal, under a uniform sky; glass
  // 0.05 above the opening and 0.3 wider on each side. Light paths that start on a disk facing
  // the sky (no portal) carry all the light that enters the box; those that start on the
  // portal must carry as much.
  // - A pane of thin glass of index 4 (a sheet reflectance of about 0.53 head-on) lets the
  //   sky in, and its underside reflects into the opening the sky beside the box, past the
  //   walls' rims. The portal's paths carried only what it lets through: 10% less power
  //   (z -42; 200 sets agree within 0.04% now). tools/consistency_sweep.py's x05, a pane of
  //   index 1.5, was 0.3% dark in the image.
  // - A sheet of rough glass (one interface: the box lies inside the glass) bends the light:
  //   it occluded every path from the portal (x07: lightcuts 23% dark).
  // - The pane, over a box without a floor and a second portal on its open bottom: a ray traced
  //   back from the top portal and reflected by the pane may cross the box and leave through
  //   the bottom, light that the bottom portal's own paths carry; it must occlude, not count.
  Material rough;
  rough.type = BsdfType::RoughDielectric;
  rough.eta = 1.5f;
  rough.alpha = 0.2f;
  rough.ks = rgb(1.f);
  rough.kt = rgb(1.f);
  for (int kind = 0; kind < 3; ++kind) {
    const bool glass = kind == 1, floorless = kind == 2;
    const char* names[] = {"pane_", "rough_", "two_portals_"};
    SCOPED_TRACE(names[kind]);
    auto box = [&](bool portal) {
      Scene s;
      int wall = addMaterial(s, "wall", 0.6f), paneM = addPane(s, 4.f);
      if (glass) s.materials[size_t(paneM)] = rough;
      // One-sided, facing in (the box's outside, lit only by paths from a disk, is black).
      s.materials[size_t(wall)].twoSided = false;
      const float r = kHalf, h = kHeight, w = kHalf + 0.3f, hp = kHeight + 0.05f;
      if (!floorless) addQuad(s, {-r, -r, 0}, {r, -r, 0}, {r, r, 0}, {-r, r, 0}, wall);
      addQuad(s, {-r, -r, 0}, {-r, -r, h}, {r, -r, h}, {r, -r, 0}, wall);
      addQuad(s, {-r, r, 0}, {r, r, 0}, {r, r, h}, {-r, r, h}, wall);
      addQuad(s, {-r, -r, 0}, {-r, r, 0}, {-r, r, h}, {-r, -r, h}, wall);
      addQuad(s, {r, -r, 0}, {r, -r, h}, {r, r, h}, {r, r, 0}, wall);
      addQuad(s, {-w, -w, hp}, {w, -w, hp}, {w, w, hp}, {-w, w, hp}, paneM);
      if (portal) {
        Portal p;
        p.corner = Vec3f{-r, -r, h};
        p.e1 = Vec3f{0, 2 * r, 0};  // cross(e1, e2) = -z: into the box
        p.e2 = Vec3f{2 * r, 0, 0};
        p.n = Vec3f{0, 0, -1};
        p.area = 4 * r * r;
        s.portals.push_back(p);
        if (floorless) {
          p.corner = Vec3f{-r, -r, 0};
          p.n = Vec3f{0, 0, 1};
          s.portals.push_back(p);
        }
      }
      s.hasEnvironment = true;
      s.environment.radiance = rgb(1.f);
      s.camera = Camera::lookAt(Vec3f{0.5f, 0.5f, 1.2f}, Vec3f{-0.3f, -0.2f, 0.f}, Vec3f{0, 0, 1}, 70.f, 8, 8);
      s.finalize();
      return s;
    };
    // Per set of light paths, the power of the VPLs that light the box's inside.
    auto insidePower = [](const Scene& s, int sets) {
      Tracer tracer(s);
      std::vector<double> power;
      for (int i = 0; i < sets; ++i) {
        VplSettings vs;
        vs.count = 20000;
        vs.seed = 41;
        vs.iteration = uint64_t(i);
        vs.directVpls = false;
        VplSet set = generateVpls(s, tracer, vs);
        double sum = 0;
        for (const Vpl& v : set.of(LightKind::Oriented)) {
          Vec3f q = v.p + v.n * 0.01f;
          if (std::fabs(q.x) < kHalf && std::fabs(q.y) < kHalf && q.z > 0.f && q.z < kHeight) sum += average(v.power);
        }
        power.push_back(sum);
      }
      return meanAndStandardError(power);
    };
    MeanSe portal = insidePower(box(true), 24), disk = insidePower(box(false), 48);
    const std::string name = names[kind];
    RecordProperty(name + "portal", std::to_string(portal.mean) + " se " + std::to_string(portal.se));
    RecordProperty(name + "disk", std::to_string(disk.mean) + " se " + std::to_string(disk.se));
    double z = (portal.mean - disk.mean) / std::sqrt(portal.se * portal.se + disk.se * disk.se);
    EXPECT_LT(std::fabs(z), 4.0) << "portal " << portal.mean << " se " << portal.se << ", disk " << disk.mean << " se "
                                 << disk.se;
    EXPECT_LT(disk.se, 0.01 * disk.mean);  // tight enough to see the 10% that was missing
  }
}

TEST(Portal, LightPathsEnterThroughAThinPaneBeforeThePortal) {
  // A window pane of thin glass just outside the skylight. Light paths start on the portal
  // where a ray back toward the light leaves the scene; the pane lets it through (times its
  // transmission) instead of occluding it, as it did: then every path was discarded and the
  // indirect light lost (lightcuts 14% dark on tools/consistency_sweep.py's x05). The
  // direct light: the pane stops light samples, and the BSDF sample followed through it
  // finds the sky and the sun's disk, in both integrators.
  Scene s = boxWithSkylight(0.5f, 0.6f, true);
  const int paneM = addPane(s, 1.5f);
  const float r = kHalf, h = kHeight + 0.05f;
  addQuad(s, {-r, -r, h}, {r, -r, h}, {r, r, h}, {-r, r, h}, paneM);
  s.hasEnvironment = true;
  s.environment.radiance = rgb(0.5f);
  DirectionalLight sun{normalize(Vec3f{0.15f, 0.1f, -1.f}), rgb(3.f)};
  sun.cosRadius = std::cos(20.f * float(M_PI) / 180.f);  // wide, so that BSDF samples find it often
  s.directionalLights.push_back(sun);
  s.camera = Camera::lookAt(Vec3f{0.5f, 0.5f, 1.2f}, Vec3f{-0.3f, -0.2f, 0.f}, Vec3f{0, 0, 1}, 70.f, 32, 32);
  s.finalize();
  std::vector<double> pt;
  for (int i = 0; i < 12; ++i) pt.push_back(imageMean(test::renderPath(s, 32, 1, 300 + uint64_t(i))));
  MeanSe ref = meanAndStandardError(pt);
  LightcutsSettings ls = sampledDirectSettings(26);  // and the blinds' path-traced compensation
  ls.nestedMaxCut = 0;
  ls.compensationSamples = 2;
  MeanSe m = meanAndStandardError(test::lightcutsPassMeans(s, ls, 24));
  RecordProperty("path", std::to_string(ref.mean) + " se " + std::to_string(ref.se));
  RecordProperty("lightcuts", std::to_string(m.mean) + " se " + std::to_string(m.se));
  double z = (m.mean - ref.mean) / std::sqrt(m.se * m.se + ref.se * ref.se);
  EXPECT_LT(std::fabs(z), 4.0) << "mean " << m.mean << " se " << m.se << " path " << ref.mean << " se " << ref.se;
  EXPECT_LT(m.se, 0.03 * ref.mean);  // tight enough to mean something: without the fix, -13%

  // The sky's direct light as VPLs on the portal (--direct vpl), unclamped: they stand for the
  // sky as if nothing stood outside, and the gather path through the pane counts what really
  // arrives less that sky. It had counted the sky a second time.
  MeanSe v = lightcutsMean(s, 32, 4000, 1e30f);
  RecordProperty("vpl_direct", std::to_string(v.mean) + " se " + std::to_string(v.se));
  z = (v.mean - ref.mean) / std::sqrt(v.se * v.se + ref.se * ref.se);
  EXPECT_LT(std::fabs(z), 4.0) << "mean " << v.mean << " se " << v.se << " path " << ref.mean << " se " << ref.se;
  EXPECT_LT(v.se, 0.03 * ref.mean);
}

}  // namespace
}  // namespace plc
