// Light tree and cut invariants: nodes contain their children; representatives are drawn
// in proportion to intensity; bounds are never below the truth; a cut is a partition.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "accel/tracer.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "lightcuts/light_tree_builder.h"
#include "lightcuts/lightcut.h"
#include "render/surface.h"
#include "scene/scene_loader.h"
#include "test_util.h"
#include "vpl/emission.h"
#include "vpl/vpl_generator.h"

namespace plc {
namespace {

std::vector<Vpl> randomLights(LightKind kind, int n, uint64_t seed) {
  Pcg32 rng = makeRng(seed, 1);
  std::vector<Vpl> out;
  for (int i = 0; i < n; ++i) {
    Vpl v;
    v.p = Vec3f{rng.next() * 4 - 2, rng.next() * 4 - 2, rng.next() * 4 - 2};
    v.n = sampleUniformSphere(rng.next(), rng.next());
    if (kind == LightKind::Oriented && rng.next() < 0.5f) v.n = normalize(Vec3f{0.1f, 0.2f, 1.f});  // clustered normals
    float s = rng.next() < 0.1f ? 20.f : 1.f;  // a few bright ones
    v.power = RGB{rng.next() * s, rng.next() * s, rng.next() * s};
    out.push_back(v);
  }
  return out;
}

// Collects the lights under ref.
void leavesUnder(const LightTreeView& t, NodeRef r, std::vector<int32_t>& out) {
  if (isLeaf(r)) {
    out.push_back(leafLight(r));
    return;
  }
  leavesUnder(t, t.nodes[r].child[0], out);
  leavesUnder(t, t.nodes[r].child[1], out);
}

// A workspace whose cut is recorded (cutTrees, cutRefs, cutCount).
struct RecordingWorkspace {
  std::vector<CutEntry> heap;
  std::vector<int32_t> trees;
  std::vector<NodeRef> refs;
  int count = 0;
  CutWorkspace ws;
  explicit RecordingWorkspace(int capacity)
      : heap(size_t(capacity)), trees(size_t(capacity)), refs(size_t(capacity)),
        ws{heap.data(), capacity, trees.data(), refs.data(), &count} {}
};

// The shading point a random camera ray of a 512 x 512 image finds, if any.
bool randomShadingPoint(const Scene& scene, const Tracer& tracer, Pcg32& rng, ShadingPoint& sp) {
  Ray ray{scene.camera.eye, scene.camera.direction(rng.next() * 512, rng.next() * 512), kInfinity};
  Hit hit;
  if (!tracer.intersect(ray, hit)) return false;
  SurfacePoint surf = surfacePoint(scene, ray, hit);
  sp = shadingPoint(scene, surf, hit, ray);
  return !sp.bsdf.isZero();
}

TEST(LightTree, NodesContainTheirChildren) {
  for (LightKind kind : {LightKind::Omni, LightKind::Oriented, LightKind::Directional}) {
    LightTree tree = LightTree::build(randomLights(kind, 3000, 1), kind, 7);
    LightTreeView v = tree.view();
    ASSERT_EQ(tree.nodes().size(), tree.lights().size() - 1);
    size_t visited = 0;
    for (size_t i = 0; i < tree.nodes().size(); ++i) {
      const LightTreeNode& n = tree.nodes()[i];
      float sum = 0;
      for (NodeRef c : n.child) {
        Cluster cl = clusterOf(v, c);
        EXPECT_TRUE(n.box.contains(cl.box)) << "node " << i;
        sum += cl.intensity;
        DirectionCone cone = n.cone;
        if (kind != LightKind::Omni && !cone.isSphere()) {
          // The child's cone lies inside: angle(axes) + child half-angle <= half-angle.
          float a = angleBetween(cone.axis, cl.cone.axis) + acosf(clampf(cl.cone.cosTheta, -1, 1));
          EXPECT_LE(a, acosf(clampf(cone.cosTheta, -1, 1)) + 1e-4f) << "node " << i;
        }
      }
      EXPECT_NEAR(n.intensity, sum, 1e-5f * sum) << "node " << i;
      // The representative is one of the node's lights, and one child's representative.
      std::vector<int32_t> lights;
      leavesUnder(v, NodeRef(i), lights);
      EXPECT_NE(std::find(lights.begin(), lights.end(), n.rep), lights.end());
      EXPECT_TRUE(clusterOf(v, n.child[0]).rep == n.rep || clusterOf(v, n.child[1]).rep == n.rep);
      EXPECT_NE(std::find(lights.begin(), lights.end(), n.shadingRep), lights.end());
      EXPECT_TRUE(clusterOf(v, n.child[0]).shadingRep == n.shadingRep ||
                  clusterOf(v, n.child[1]).shadingRep == n.shadingRep);
      ++visited;
    }
    // Every light is a leaf exactly once.
    std::vector<int32_t> all;
    leavesUnder(v, v.root, all);
    std::sort(all.begin(), all.end());
    ASSERT_EQ(all.size(), tree.lights().size());
    for (size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], int32_t(i));
    EXPECT_EQ(visited, tree.nodes().size());
  }
}

TEST(LightTree, SameSeedSameTreeFreshSeedFreshRepresentatives) {
  auto lights = randomLights(LightKind::Oriented, 20000, 2);
  LightTree a = LightTree::build(lights, LightKind::Oriented, 5), b = LightTree::build(lights, LightKind::Oriented, 5),
            c = LightTree::build(lights, LightKind::Oriented, 6);
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  size_t differ = 0;
  for (size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].rep, b.nodes()[i].rep);
    differ += a.nodes()[i].rep != c.nodes()[i].rep;
  }
  EXPECT_GT(differ, a.nodes().size() / 10);
}

TEST(LightTree, RepresentativeFrequencyMatchesIntensity) {
  // Chi-square over many builds of the root's two representatives, each against
  // I_j / sum I, and of their joint frequency against the product (independence).
  std::vector<Vpl> lights;
  const float powers[] = {1, 2, 3, 4, 5, 6, 7, 12};
  for (int i = 0; i < 8; ++i) lights.push_back(Vpl{Vec3f{float(i), float(i % 3), 0}, Vec3f{0, 0, 1}, rgb(powers[i])});
  const int builds = 20000;
  std::map<int, int> count, shading, joint;
  LightTree first = LightTree::build(lights, LightKind::Omni, 0);
  for (int s = 0; s < builds; ++s) {
    LightTree t = LightTree::build(lights, LightKind::Omni, uint64_t(s));
    const LightTreeNode& root = t.nodes()[size_t(t.root())];
    count[root.rep]++;
    shading[root.shadingRep]++;
    joint[root.rep * 8 + root.shadingRep]++;
  }
  double total = 0;
  for (const Vpl& v : first.lights()) total += v.power.r;
  auto p = [&](int j) { return first.lights()[size_t(j)].power.r / total; };
  double chi2 = 0, chi2Shading = 0, chi2Joint = 0;
  for (int j = 0; j < 8; ++j) {
    double e = builds * p(j);
    chi2 += (count[j] - e) * (count[j] - e) / e;
    chi2Shading += (shading[j] - e) * (shading[j] - e) / e;
    for (int k = 0; k < 8; ++k) {
      double ej = builds * p(j) * p(k);
      chi2Joint += (joint[j * 8 + k] - ej) * (joint[j * 8 + k] - ej) / ej;
    }
  }
  // Mean + 6 standard deviations of the chi-square distribution.
  EXPECT_LT(chi2, 7 + 6 * std::sqrt(14.0)) << "7 dof";
  EXPECT_LT(chi2Shading, 7 + 6 * std::sqrt(14.0)) << "7 dof";
  EXPECT_LT(chi2Joint, 63 + 6 * std::sqrt(126.0)) << "63 dof";
}

// Glossy VPLs as light tracing leaves them: a surface normal, light arriving from a random
// direction above it, the lobe about its mirror direction, with exponents from diffuse-like
// to near-mirror, mixed within the tree.
std::vector<GlossyVpl> randomGlossyLights(int n, uint64_t seed) {
  Pcg32 rng = makeRng(seed, 2);
  const float exponents[] = {1.f, 10.f, 90.f, 1000.f, 5000.f};
  std::vector<GlossyVpl> out;
  for (int i = 0; i < n; ++i) {
    GlossyVpl v;
    v.p = Vec3f{rng.next() * 4 - 2, rng.next() * 4 - 2, rng.next() * 4 - 2};
    v.n = sampleUniformSphere(rng.next(), rng.next());
    if (rng.next() < 0.5f) v.n = normalize(Vec3f{0.1f, 0.2f, 1.f});  // a shared wall
    Vec3f wIn = Frame::fromNormal(v.n).toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
    Vec3f ns = v.n;
    if (rng.next() < 0.3f) {  // an interpolated shading normal, tilted
      ns = normalize(v.n + sampleUniformSphere(rng.next(), rng.next()) * 0.3f);
      v.shadingNormal = encodeOctahedral(ns);
    }
    Bsdf b = Bsdf::make(ns, RGB{}, rgb(1.f), exponents[rng.nextBounded(5)]);
    GlossyEmission e = b.glossyEmission(wIn);
    v.axis = e.axis;
    v.exponent = e.exponent;
    float s = rng.next() < 0.1f ? 20.f : 1.f;
    v.power = RGB{rng.next() * s, rng.next() * s, rng.next() * s};
    out.push_back(v);
  }
  return out;
}

ShadingPoint randomReceiver(Pcg32& rng) {
  ShadingPoint sp;
  sp.p = Vec3f{rng.next() * 6 - 3, rng.next() * 6 - 3, rng.next() * 6 - 3};
  Vec3f n = sampleUniformSphere(rng.next(), rng.next());
  sp.ng = n;
  sp.wo = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
  float u = rng.next();
  bool glossy = u < 0.6f;
  // Glossy receivers from Ns 1 to 10000.
  float ns = u < 0.3f ? 1.f + rng.next() * 100.f : u < 0.45f ? 1000.f : 10000.f;
  sp.bsdf = Bsdf::make(n, RGB{rng.next() * 0.5f, rng.next() * 0.5f, rng.next() * 0.5f},
                       glossy ? rgb(0.4f) : RGB{}, glossy ? ns : 1.f);
  return sp;
}

// A receiver near a random light of the tree, aimed so that it sees it: random receivers
// far from glossy lobes see almost nothing of a high-exponent lobe.
ShadingPoint receiverInLobe(const LightTreeView& v, Pcg32& rng) {
  const GlossyVpl& l = v.glossy[rng.nextBounded(uint32_t(v.lightCount))];
  ShadingPoint sp = randomReceiver(rng);
  Vec3f dir = normalize(l.axis + sampleUniformSphere(rng.next(), rng.next()) * (0.05f * rng.next()));
  sp.p = l.p + dir * (0.05f + 2.f * rng.next());
  Vec3f n = normalize(-dir + sampleUniformSphere(rng.next(), rng.next()) * 0.5f);
  sp.ng = n;
  sp.wo = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
  sp.bsdf = Bsdf::make(n, sp.bsdf.kd, sp.bsdf.ks, sp.bsdf.ns);
  return sp;
}

// The cluster r's bound at sp is at least the sum of its lights' contributions, and at least
// each light's estimate as the cluster's representative (any light may be drawn). `seen`:
// the largest channel of the sum.
void expectClusterBoundHolds(const LightTreeView& v, NodeRef r, const ShadingPoint& sp, float clamp, float tolerance,
                             float& seen) {
  Cluster c = clusterOf(v, r);
  float bound = clusterErrorBound(c, v.kind, sp, clamp);
  std::vector<int32_t> lights;
  leavesUnder(v, r, lights);
  RGB sum{};
  for (int32_t j : lights) {
    RGB cj = vplContribution(sp, v, j, clamp);
    sum += cj;
    float asRep = maxComponent(cj) * c.intensity / lightIntensity(v, j);
    ASSERT_LE(asRep, bound * (1 + tolerance) + 1e-12f)
        << "light " << j << (v.kind == LightKind::Glossy
                                 ? " lobe " + std::to_string(int(lobeKind(v.glossy[j].lobe))) + " exponent " +
                                       std::to_string(v.glossy[j].exponent)
                                 : std::string());
  }
  ASSERT_LE(maxComponent(sum), bound * (1 + tolerance) + 1e-12f);
  seen = maxComponent(sum);
}

TEST(Bounds, NeverBelowTheTrueContributionOfAnyLightInTheCluster) {
  Pcg32 rng = makeRng(11, 11);
  for (LightKind kind : {LightKind::Omni, LightKind::Oriented, LightKind::Directional, LightKind::Glossy}) {
    LightTree tree = kind == LightKind::Glossy ? LightTree::build(randomGlossyLights(3000, 3), 1)
                                               : LightTree::build(randomLights(kind, 2000, 3), kind, 1);
    LightTreeView v = tree.view();
    int nonzero = 0, trials = 0;
    for (float clamp : {kInfinity, 5.f}) {
      for (int trial = 0; trial < (kind == LightKind::Glossy ? 3000 : 300); ++trial) {
        ShadingPoint sp = kind == LightKind::Glossy && trial % 2 ? receiverInLobe(v, rng) : randomReceiver(rng);
        // Internal nodes, and for glossy lights leaves too (a single sharp lobe).
        bool leaf = kind == LightKind::Glossy && trial % 5 == 0;
        NodeRef r = leaf ? leafRef(int32_t(rng.nextBounded(uint32_t(v.lightCount))))
                         : NodeRef(rng.nextBounded(uint32_t(tree.nodes().size())));
        float seen = 0.f;
        ASSERT_NO_FATAL_FAILURE(expectClusterBoundHolds(v, r, sp, clamp, 1e-4f, seen))
            << "kind " << int(kind) << " trial " << trial << " receiver Ns " << sp.bsdf.ns;
        nonzero += seen > 0.f;
        ++trials;
      }
    }
    EXPECT_GT(nonzero, trials / 6) << "the receivers must actually see light, kind " << int(kind);
  }
}

// Random parameters of every non-delta BSDF type that a cut shades (microfacet conductors
// and plastics of both distributions, rough and smooth, with plastic's or Disney's base; the very glossy range included, which
// the renderer passes through but which the bound must still cover).
BsdfParams randomMaterial(Pcg32& rng) {
  BsdfParams p;
  float u = rng.next();
  p.distribution = rng.next() < 0.5f ? Microfacet::GGX : Microfacet::Beckmann;
  float alphas[] = {0.03f, 0.08f, 0.15f, 0.4f, 0.9f, 1.6f};
  p.alpha = alphas[rng.nextBounded(6)];
  p.ks = RGB{0.2f + 0.8f * rng.next(), 0.2f + 0.8f * rng.next(), 0.2f + 0.8f * rng.next()};
  if (u < 0.15f) {
    p.type = BsdfType::RoughDiffuse;
    p.kd = RGB{rng.next(), rng.next(), rng.next()};
    p.ks = RGB{};
  } else if (u < 0.5f) {
    p.type = BsdfType::Conductor;
    p.etaC = RGB{0.2f + 2 * rng.next(), 0.2f + 2 * rng.next(), 0.2f + 2 * rng.next()};
    p.kC = RGB{4 * rng.next(), 4 * rng.next(), 4 * rng.next()};
  } else {
    p.type = BsdfType::Plastic;
    p.kd = RGB{rng.next(), rng.next(), rng.next()};
    p.eta = 1.1f + rng.next();
    p.nonlinear = rng.next() < 0.5f;
    if (rng.next() < 0.3f) p.alpha = 0.f;
    if (rng.next() < 0.3f) p.disneyRoughness = rng.next();  // Mitsuba's principled base
  }
  p.finalize();
  return p;
}

// Glossy VPLs of every lobe kind: Phong, plastic bases and microfacet lobes of `params`.
std::vector<GlossyVpl> randomGeneralGlossyLights(int n, const std::vector<BsdfParams>& params, uint64_t seed) {
  Pcg32 rng = makeRng(seed, 3);
  std::vector<GlossyVpl> out;
  while (int(out.size()) < n) {
    GlossyVpl v;
    v.p = Vec3f{rng.next() * 4 - 2, rng.next() * 4 - 2, rng.next() * 4 - 2};
    v.n = sampleUniformSphere(rng.next(), rng.next());
    Vec3f ns = v.n;
    if (rng.next() < 0.3f) {
      ns = normalize(v.n + sampleUniformSphere(rng.next(), rng.next()) * 0.3f);
      v.shadingNormal = encodeOctahedral(ns);
      ns = decodeOctahedral(v.shadingNormal);
    }
    Vec3f wIn = Frame::fromNormal(ns).toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
    uint32_t m = rng.nextBounded(uint32_t(params.size()));
    Bsdf b = Bsdf::make(ns, params[m], params[m].kd, true);
    float s = rng.next() < 0.1f ? 20.f : 1.f;
    RGB flux{rng.next() * s, rng.next() * s, rng.next() * s};
    v.axis = wIn;
    v.exponent = 0.f;
    if (b.type == BsdfType::RoughDiffuse) {
      v.power = flux * orenNayarEmissionScale(b, wIn);
      v.lobe = packLobe(EmissionLobe::OrenNayar, m);
    } else if (b.type == BsdfType::Plastic && rng.next() < 0.5f) {
      v.power = flux * plasticBaseEmissionScale(b, wIn);
      v.lobe = packLobe(EmissionLobe::PlasticBase, m);
    } else if (!b.smooth()) {
      v.power = flux * microfacetEmissionScale(b, wIn);
      v.lobe = packLobe(EmissionLobe::Microfacet, m);
    } else {
      continue;
    }
    if (rng.next() < 0.2f) {  // a Phong lobe in the same tree
      Bsdf ph = Bsdf::make(ns, RGB{}, rgb(1.f), 1.f + 200.f * rng.next());
      GlossyEmission e = ph.glossyEmission(wIn);
      v.axis = e.axis;
      v.exponent = e.exponent;
      v.power = flux;
      v.lobe = 0;
    }
    if (isBlack(v.power)) continue;
    out.push_back(v);
  }
  return out;
}

std::vector<BsdfParams> randomMaterials(Pcg32& rng) {
  std::vector<BsdfParams> params;
  for (int i = 0; i < 24; ++i) params.push_back(randomMaterial(rng));
  return params;
}

// 2000 random lights of `kind`, or 3000 glossy ones of the materials `params`.
LightTree randomTreeOf(LightKind kind, const std::vector<BsdfParams>& params) {
  return kind == LightKind::Glossy ? LightTree::build(randomGeneralGlossyLights(3000, params, 4), 2)
                                   : LightTree::build(randomLights(kind, 2000, 5), kind, 2);
}

// The glossy tree keeps its lobe classes (Phong, microfacet, the wide lobes) apart: only the
// few top nodes that join the classes mix them, and each class keeps its own subtree.
TEST(LightTree, GlossyLobeClassesStayApart) {
  Pcg32 rng = makeRng(29, 29);
  std::vector<BsdfParams> params = randomMaterials(rng);
  LightTree tree = LightTree::build(randomGeneralGlossyLights(3000, params, 8), 3);
  const std::vector<GlossyVpl>& lights = tree.glossy();
  std::set<int> present;
  for (const GlossyVpl& v : lights) present.insert(glossyLobeClass(v));
  ASSERT_EQ(present.size(), size_t(kGlossyLobeClasses)) << "the test's lights have every class";
  int mixed = 0;
  std::function<uint32_t(NodeRef)> classes = [&](NodeRef r) -> uint32_t {  // a bit per class under r
    if (isLeaf(r)) return 1u << glossyLobeClass(lights[size_t(leafLight(r))]);
    const LightTreeNode& n = tree.nodes()[size_t(r)];
    uint32_t c = classes(n.child[0]) | classes(n.child[1]);
    mixed += (c & (c - 1)) != 0;
    return c;
  };
  EXPECT_EQ(classes(tree.view().root), (1u << kGlossyLobeClasses) - 1);
  EXPECT_EQ(mixed, kGlossyLobeClasses - 1);
}

TEST(Bounds, NeverBelowTheTrueContributionForEveryBsdf) {
  Pcg32 rng = makeRng(13, 13);
  std::vector<BsdfParams> params = randomMaterials(rng);
  for (LightKind kind : {LightKind::Oriented, LightKind::Directional, LightKind::Omni, LightKind::Glossy}) {
    LightTree tree = randomTreeOf(kind, params);
    LightTreeView v = tree.view();
    v.params = params.data();
    int nonzero = 0, trials = 0;
    for (float clamp : {kInfinity, 5.f}) {
      for (int trial = 0; trial < 1500; ++trial) {
        ShadingPoint sp = randomReceiver(rng);
        if (kind == LightKind::Glossy && trial % 2) {
          // Near a light, facing it.
          const GlossyVpl& l = v.glossy[rng.nextBounded(uint32_t(v.lightCount))];
          Vec3f dir = normalize(l.n + sampleUniformSphere(rng.next(), rng.next()) * 0.5f);
          sp.p = l.p + dir * (0.05f + 2.f * rng.next());
          sp.ng = normalize(-dir + sampleUniformSphere(rng.next(), rng.next()) * 0.5f);
        }
        const BsdfParams& p = params[rng.nextBounded(uint32_t(params.size()))];
        Vec3f ns = sp.ng;
        if (rng.next() < 0.3f) ns = normalize(sp.ng + sampleUniformSphere(rng.next(), rng.next()) * 0.3f);
        sp.bsdf = Bsdf::make(ns, p, p.kd, true);
        sp.wo = sp.bsdf.frame.toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
        if (dot(sp.wo, sp.ng) <= 0.f) continue;
        bool leaf = trial % 5 == 0;
        NodeRef r = leaf ? leafRef(int32_t(rng.nextBounded(uint32_t(v.lightCount))))
                         : NodeRef(rng.nextBounded(uint32_t(tree.nodes().size())));
        float seen = 0.f;
        ASSERT_NO_FATAL_FAILURE(expectClusterBoundHolds(v, r, sp, clamp, 1e-3f, seen))
            << "kind " << int(kind) << " trial " << trial << " receiver type " << int(p.type) << " alpha " << p.alpha;
        nonzero += seen > 0.f;
        ++trials;
      }
    }
    EXPECT_GT(nonzero, trials / 8) << "the receivers must actually see light, kind " << int(kind);
  }
}

// A refined node's two children are bounded together (clusterErrorBound2: on the CPU their
// box-cosine bounds in SSE lanes): the same values as one at a time, for every light kind and
// BSDF, both clamps, receivers near and far.
TEST(Bounds, ChildrenBoundedTogetherAsOneAtATime) {
  Pcg32 rng = makeRng(17, 17);
  std::vector<BsdfParams> params = randomMaterials(rng);
  for (LightKind kind : {LightKind::Oriented, LightKind::Directional, LightKind::Omni, LightKind::Glossy}) {
    LightTree tree = randomTreeOf(kind, params);
    LightTreeView v = tree.view();
    v.params = params.data();
    int positive = 0, zero = 0;
    for (float clamp : {kInfinity, 5.f}) {
      for (int trial = 0; trial < 1500; ++trial) {
        ShadingPoint sp = randomReceiver(rng);
        if (trial % 2) sp.p = sp.p * 0.05f;  // among the lights: boxes around the point
        if (trial % 3) {  // the other BSDF types (else Phong, glossy or not)
          const BsdfParams& p = params[rng.nextBounded(uint32_t(params.size()))];
          sp.bsdf = Bsdf::make(sp.ng, p, p.kd, true);
          sp.wo = sp.bsdf.frame.toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
        }
        Receiver rc = Receiver::make(sp);
        const LightTreeNode& node = tree.nodes()[rng.nextBounded(uint32_t(tree.nodes().size()))];
        Cluster c[2] = {clusterOf(v, node.child[0]), clusterOf(v, node.child[1])};
        float together[2];
        clusterErrorBound2(c, kind, rc, clamp, together);
        for (int k = 0; k < 2; ++k) {
          float alone = clusterErrorBound(c[k], kind, rc, clamp);
          // Bit for bit (no build fuses multiply-adds: CMakeLists.txt).
          EXPECT_EQ(together[k], alone) << "kind " << int(kind) << " trial " << trial;
          positive += alone > 0.f;
          zero += alone == 0.f;
        }
      }
    }
    EXPECT_GT(positive, 500) << int(kind);
    if (kind != LightKind::Omni) {
      EXPECT_GT(zero, 50) << int(kind);  // facing away
    }
  }
}

// Lights queued four at a time (ShadowBatch::add4: on the CPU oriented VPLs' geometry and
// shadow rays in SSE lanes) get what one at a time gives: the same slots, values and rays.
TEST(Lightcut, FourLightsQueuedTogetherAsOneAtATime) {
  Pcg32 rng = makeRng(19, 19);
  std::vector<BsdfParams> params = randomMaterials(rng);
  for (LightKind kind : {LightKind::Oriented, LightKind::Omni}) {
    LightTree tree = LightTree::build(randomLights(kind, 2000, 7), kind, 3);
    LightTreeView v = tree.view();
    const LightTreeView* lanes[4] = {&v, &v, &v, &v};
    int queued = 0, dropped = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      ShadingPoint sp = randomReceiver(rng);
      if (trial % 2) sp.p = sp.p * 0.05f;  // among the lights
      if (trial % 3 == 0) {
        const BsdfParams& p = params[rng.nextBounded(uint32_t(params.size()))];
        sp.bsdf = Bsdf::make(sp.ng, p, p.kd, true);
        sp.wo = sp.bsdf.frame.toWorld(sampleCosineHemisphere(rng.next(), rng.next()));
      }
      float clamp = trial % 4 == 0 ? kInfinity : 2.f;
      int m = 1 + int(rng.nextBounded(4));
      int32_t lights[4];
      for (int k = 0; k < m; ++k) lights[k] = int32_t(rng.nextBounded(uint32_t(v.lightCount)));
      detail::ShadowBatch together, alone;
      int raysTogether = 0, raysAlone = 0, slots[4];
      together.add4(lanes, lights, m, sp, clamp, raysTogether, slots);
      for (int k = 0; k < m; ++k) {
        int slot = alone.add(v, lights[k], sp, clamp, raysAlone);
        ASSERT_EQ(slots[k], slot) << "trial " << trial << " lane " << k;
        if (slot < 0) {
          ++dropped;
          continue;
        }
        ++queued;
        EXPECT_EQ(together.value[slot].r, alone.value[slot].r);
        EXPECT_EQ(together.value[slot].b, alone.value[slot].b);
        const Ray &a = together.rays[slot], &b = alone.rays[slot];
        EXPECT_TRUE(a.o.x == b.o.x && a.o.y == b.o.y && a.o.z == b.o.z && a.d.x == b.d.x && a.d.y == b.d.y &&
                    a.d.z == b.d.z && a.tmax == b.tmax)
            << "trial " << trial << " lane " << k;
      }
      EXPECT_EQ(raysTogether, raysAlone);
    }
    EXPECT_GT(queued, 1000) << int(kind);
    EXPECT_GT(dropped, 1000) << int(kind);
  }
}

// The bound is not only safe but useful: on clusters of sharp lobes seen from outside the
// lobes, it is far below the diffuse-style bound that ignores the lobe (exponent 0).
TEST(Bounds, GlossyClusterBoundFollowsTheLobe) {
  std::vector<GlossyVpl> lights;
  Pcg32 rng = makeRng(5, 5);
  for (int i = 0; i < 256; ++i) {
    GlossyVpl v;
    v.p = Vec3f{rng.next() * 0.2f, rng.next() * 0.2f, 0.f};
    v.n = Vec3f{0, 0, 1};
    v.axis = Vec3f{0, 0, 1};
    v.exponent = 1000.f;
    v.power = rgb(1.f);
    lights.push_back(v);
  }
  LightTree tree = LightTree::build(lights, 9);
  LightTreeView v = tree.view();
  Cluster c = clusterOf(v, v.root);
  ShadingPoint above, aside;
  above.p = Vec3f{0.1f, 0.1f, 2.f};
  aside.p = Vec3f{2.f, 0.1f, 1.f};  // 63 degrees off the lobe axis
  for (ShadingPoint* sp : {&above, &aside}) {
    Vec3f n = normalize(Vec3f{0.1f, 0.1f, 0.f} - sp->p);
    sp->ng = n;
    sp->wo = n;
    sp->bsdf = Bsdf::make(n, rgb(0.5f), RGB{}, 1.f);
  }
  float bAbove = clusterErrorBound(c, LightKind::Glossy, above, kInfinity);
  float bAside = clusterErrorBound(c, LightKind::Glossy, aside, kInfinity);
  Cluster flat = c;
  flat.exponent = 0.f;
  EXPECT_GT(bAbove, 0.f);
  EXPECT_LT(bAside, 1e-6f * clusterErrorBound(flat, LightKind::Glossy, aside, kInfinity));
}

// Every light of every tree lies under exactly one cluster of the cut, for cuts shaded by
// independent representatives and by their own; and the cut, its value and its shadow rays
// are the same whether visibility comes one ray at a time or in batches (packets).
TEST(Lightcut, CutIsAPartitionOfTheLights) {
  Scene scene = loadScene(test::sourcePath("scenes/cornell-glossy/cornell-glossy.json")).scene;
  scene.pointLights.push_back({Vec3f{0.3f, 0.2f, 1.f}, rgb(2.f)});
  scene.hasEnvironment = true;  // the open front lets some sky in
  scene.environment.radiance = rgb(0.3f);
  scene.finalize();
  Tracer tracer(scene);
  VplSettings vs;
  vs.count = 5000;
  VplSet set = generateVpls(scene, tracer, vs);
  LightTrees built = buildLightTrees(VplSet(set), 3);
  const LightTree* trees = built.tree;
  const LightTreeView* views = built.view;
  for (int k = 0; k < kLightKinds; ++k) ASSERT_GT(trees[k].lightCount(), 0u) << k;
  CutSettings cs;
  cs.clamp = 20.f;
  RecordingWorkspace rec(cs.maxCut + 8);
  const CutWorkspace& ws = rec.ws;
  const std::vector<int32_t>& cutTrees = rec.trees;
  const std::vector<NodeRef>& cutRefs = rec.refs;
  const int& cutCount = rec.count;
  auto visible = [&](const Ray& r) { return !tracer.occluded(r); };
  // lightcut() with the visibility callable that takes batches (Embree packets), as the
  // renderer's does, gives the same cut and the same value.
  TracerVisibility batched{tracer};
  std::vector<int32_t> singleTrees(cs.maxCut + 8);
  std::vector<NodeRef> singleRefs(cs.maxCut + 8);
  Pcg32 rng = makeRng(4, 4);
  for (int i = 0; i < 50; ++i) {
    ShadingPoint sp;
    if (!randomShadingPoint(scene, tracer, rng, sp)) continue;
    for (bool independent : {true, false}) {
      cs.independentShadingReps = independent;
      CutResult single = lightcut(views, kLightKinds, sp, cs, ws, visible);
      std::copy(cutTrees.begin(), cutTrees.begin() + cutCount, singleTrees.begin());
      std::copy(cutRefs.begin(), cutRefs.begin() + cutCount, singleRefs.begin());
      const int singleCount = cutCount;
      CutResult r = lightcut(views, kLightKinds, sp, cs, ws, batched);
      EXPECT_EQ(cutCount, r.cutSize);
      ASSERT_EQ(cutCount, singleCount);
      EXPECT_TRUE(std::equal(cutRefs.begin(), cutRefs.begin() + cutCount, singleRefs.begin()));
      EXPECT_TRUE(std::equal(cutTrees.begin(), cutTrees.begin() + cutCount, singleTrees.begin()));
      EXPECT_EQ(r.radiance.r, single.radiance.r);
      EXPECT_EQ(r.radiance.g, single.radiance.g);
      EXPECT_EQ(r.radiance.b, single.radiance.b);
      EXPECT_EQ(r.shadowRays, single.shadowRays);
      std::vector<int> seen[kLightKinds];
      for (int k = 0; k < kLightKinds; ++k) seen[k].assign(trees[k].lightCount(), 0);
      for (int c = 0; c < cutCount; ++c) {
        std::vector<int32_t> lights;
        leavesUnder(views[cutTrees[c]], cutRefs[c], lights);
        for (int32_t j : lights) seen[cutTrees[c]][size_t(j)]++;
      }
      for (int k = 0; k < kLightKinds; ++k)
        for (size_t j = 0; j < seen[k].size(); ++j) ASSERT_EQ(seen[k][j], 1) << "tree " << k << " light " << j;
    }
  }
}

// shadeCut() at the point that chose the cut gives what lightcut() gave there (both shade each
// cluster by its independent representative, a leaf exactly), with single rays and batches;
// cutFits() accepts a cut at the point that chose it within its own largest bound.
TEST(Lightcut, ShadingARecordedCutWhereItWasChosenGivesTheCutsValue) {
  Scene scene = loadScene(test::sourcePath("scenes/cornell-glossy/cornell-glossy.json")).scene;
  scene.pointLights.push_back({Vec3f{0.3f, 0.2f, 1.f}, rgb(2.f)});
  scene.finalize();
  Tracer tracer(scene);
  VplSettings vs;
  vs.count = 5000;
  LightTrees built = buildLightTrees(generateVpls(scene, tracer, vs), 5);
  const LightTreeView* views = built.view;
  ASSERT_GT(built.tree[int(LightKind::Glossy)].lightCount(), 0u);
  CutSettings cs;
  cs.clamp = 20.f;
  cs.maxCut = 200;
  RecordingWorkspace rec(cs.maxCut + 8);
  const int32_t* cutTrees = rec.trees.data();
  const NodeRef* cutRefs = rec.refs.data();
  const int& cutCount = rec.count;
  auto visible = [&](const Ray& r) { return !tracer.occluded(r); };
  TracerVisibility batched{tracer};
  Pcg32 rng = makeRng(5, 5);
  int tested = 0, unrefined = 0;
  for (int i = 0; i < 60; ++i) {
    ShadingPoint sp;
    if (!randomShadingPoint(scene, tracer, rng, sp)) continue;
    CutResult cut = lightcut(views, kLightKinds, sp, cs, rec.ws, batched);
    CutResult shaded = shadeCut(views, cutTrees, cutRefs, cutCount, sp, cs.clamp, visible);
    CutResult shadedBatched = shadeCut(views, cutTrees, cutRefs, cutCount, sp, cs.clamp, batched);
    EXPECT_EQ(shaded.cutSize, cut.cutSize);
    EXPECT_LE(shaded.shadowRays, cut.shadowRays);
    EXPECT_EQ(shadedBatched.radiance.r, shaded.radiance.r);
    EXPECT_EQ(shadedBatched.shadowRays, shaded.shadowRays);
    const float tol = 1e-4f * maxComponent(cut.radiance) + 1e-7f;
    EXPECT_NEAR(shaded.radiance.r, cut.radiance.r, tol) << i;
    EXPECT_NEAR(shaded.radiance.g, cut.radiance.g, tol) << i;
    EXPECT_NEAR(shaded.radiance.b, cut.radiance.b, tol) << i;
    // Its unrefined clusters' bounds are at most the largest left, and some exceed half of it.
    for (int k = 0; k <= kLightKinds; ++k)
      EXPECT_TRUE(cutFits(views, cutTrees, cutRefs, cutCount, sp, cs.clamp, cut.maxBound, k));
    if (cut.maxBound > 0.f) {
      ++unrefined;
      EXPECT_FALSE(cutFits(views, cutTrees, cutRefs, cutCount, sp, cs.clamp, 0.5f * cut.maxBound,
                           kLightKinds));
    }
    ++tested;
  }
  EXPECT_GT(tested, 30);
  EXPECT_GT(unrefined, 10);
}

// Where maxCut stops it (error ratio 0), a cut is the greedy one of Walter 2005: the cluster
// with the largest bound refined first, whatever the order its shadow rays are traced in (the
// refinement's rays wait in batches). A breadth-first order, which batching by whole heap
// levels gives, spends the budget on far clusters and left sunpatch's per-iteration variance
// 7x higher while the cut's size and mean error looked unchanged.
TEST(Lightcut, TheCutRefinesTheLargestBoundFirst) {
  Scene scene = loadScene(test::sourcePath("scenes/cornell-glossy/cornell-glossy.json")).scene;
  Tracer tracer(scene);
  VplSettings vs;
  vs.count = 5000;
  LightTrees built = buildLightTrees(generateVpls(scene, tracer, vs), 7);
  const LightTreeView* views = built.view;
  CutSettings cs;
  cs.clamp = 20.f;
  cs.errorRatio = 0.f;
  cs.maxCut = 60;
  RecordingWorkspace rec(cs.maxCut + 8);
  TracerVisibility batched{tracer};
  Pcg32 rng = makeRng(7, 7);
  int tested = 0;
  for (int i = 0; i < 40; ++i) {
    ShadingPoint sp;
    if (!randomShadingPoint(scene, tracer, rng, sp)) continue;
    lightcut(views, kLightKinds, sp, cs, rec.ws, batched);
    std::set<std::pair<int32_t, NodeRef>> got;
    for (int c = 0; c < rec.count; ++c) got.insert({rec.trees[size_t(c)], rec.refs[size_t(c)]});
    // The greedy cut by bounds alone: refine the largest positive bound until maxCut clusters.
    Receiver rc = Receiver::make(sp);
    std::multimap<float, std::pair<int32_t, NodeRef>, std::greater<float>> open;
    std::set<std::pair<int32_t, NodeRef>> want;
    int size = 0;
    auto add = [&](int32_t t, NodeRef r) {
      float b = clusterErrorBound(clusterOf(views[t], r), views[t].kind, rc, cs.clamp);
      if (isLeaf(r) || !(b > 0.f))
        want.insert({t, r});
      else
        open.insert({b, {t, r}});
    };
    for (int t = 0; t < kLightKinds; ++t)
      if (views[t].lightCount > 0) {
        add(t, views[t].root);
        ++size;
      }
    while (!open.empty() && size < cs.maxCut) {
      auto [t, r] = open.begin()->second;
      open.erase(open.begin());
      add(t, views[t].nodes[r].child[0]);
      add(t, views[t].nodes[r].child[1]);
      ++size;
    }
    for (const auto& [b, c] : open) want.insert(c);
    EXPECT_EQ(got, want) << "point " << i;
    ++tested;
  }
  EXPECT_GT(tested, 20);
}

}  // namespace
}  // namespace plc
