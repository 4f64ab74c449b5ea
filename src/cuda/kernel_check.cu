// Kept honest for the GPU: instantiates the kernel headers (bounds, cut selection, cluster
// shading, VPL shading, BSDF evaluation and sampling, RNG) inside __global__ functions, so
// that any STL container, virtual call or exception in kernel code breaks the build. A
// compile check only; the CUDA backend is a later issue. Visibility is the one thing a
// backend brings: here a stand-in that sees everything.
#include "core/rng.h"
#include "core/sampling.h"
#include "lightcuts/bounds.h"
#include "lightcuts/light_tree.h"
#include "lightcuts/lightcut.h"
#include "lightcuts/vpl_shading.h"
#include "material/bsdf.h"

namespace {

struct SeesEverything {
  __device__ bool operator()(const plc::Ray& ray) const { return ray.tmax > 0.f; }
};

// The batch form, which lightcut() uses where a backend has one.
struct SeesEverythingInBatches {
  __device__ void operator()(const plc::Ray* rays, int count, bool* visible) const {
    for (int i = 0; i < count; ++i) visible[i] = rays[i].tmax > 0.f;
  }
};

}  // namespace

__global__ void plcLightcutCheck(const plc::LightTreeView* trees, const plc::ShadingPoint* points,
                                 plc::CutEntry* heaps, int capacity, int32_t* cutTrees, plc::NodeRef* cutRefs,
                                 int* cutCounts, plc::RGB* out, int n) {
  int i = int(blockIdx.x * blockDim.x + threadIdx.x);
  if (i >= n) return;
  plc::Pcg32 rng = plc::makeRng(1, uint64_t(i));
  plc::CutSettings settings;
  plc::CutWorkspace ws{heaps + size_t(i) * size_t(capacity), capacity};
  plc::CutResult cut = plc::lightcut(trees, plc::kLightKinds, points[i], settings, ws, SeesEverything{});
  plc::CutResult batched = plc::lightcut(trees, plc::kLightKinds, points[i], settings, ws, SeesEverythingInBatches{});
  // Cut sharing: a cut recorded at one point, tested and shaded at the next.
  plc::CutWorkspace rec{heaps + size_t(i) * size_t(capacity), capacity, cutTrees + size_t(i) * size_t(capacity),
                        cutRefs + size_t(i) * size_t(capacity), cutCounts + i};
  plc::CutResult chosen = plc::lightcut(trees, plc::kLightKinds, points[i], settings, rec, SeesEverythingInBatches{});
  const plc::ShadingPoint& next = points[(i + 1) % n];
  if (plc::cutFits(trees, rec.cutTrees, rec.cutRefs, *rec.cutCount, next, settings.clamp, 2.f * chosen.maxBound,
                   int(plc::LightKind::Glossy)))
    cut.radiance += plc::shadeCut(trees, rec.cutTrees, rec.cutRefs, *rec.cutCount, next, settings.clamp,
                                  SeesEverythingInBatches{}).radiance;
  // Glossy clusters shaded by lights drawn at the point (--sampled-reps), in both.
  plc::Pcg32 repRng = plc::makeRng(2, uint64_t(i));
  ws.repRng = &repRng;
  cut.radiance += plc::lightcut(trees, plc::kLightKinds, points[i], settings, ws, SeesEverythingInBatches{}).radiance;
  cut.radiance += plc::shadeCut(trees, rec.cutTrees, rec.cutRefs, *rec.cutCount, next, settings.clamp,
                                SeesEverythingInBatches{}, &repRng).radiance;
  plc::CutResult brute = plc::bruteForceVpls(trees, plc::kLightKinds, points[i], settings.clamp, SeesEverything{});
  plc::Cluster c = plc::clusterOf(trees[0], trees[0].root);
  float bound = plc::clusterErrorBound(c, trees[0].kind, points[i], settings.clamp);
  plc::RGB f;
  plc::BsdfSample bs;
  if (points[i].bsdf.sample(points[i].wo, rng.next(), rng.next(), rng.next(), bs)) f = bs.weight;
  // The microfacet types: a rough conductor and a rough plastic, sampled and evaluated, and
  // the glossy VPL lobe a light path leaves on them.
  plc::BsdfParams metal;
  metal.type = plc::BsdfType::Conductor;
  metal.alpha = 0.2f;
  metal.ks = plc::rgb(1.f);
  plc::Bsdf mb = plc::Bsdf::make(points[i].bsdf.frame.n, metal, plc::RGB{}, true);
  if (mb.sample(points[i].wo, rng.next(), rng.next(), rng.next(), bs, plc::Transport::Importance))
    f += mb.eval(points[i].wo, bs.wi) * mb.pdf(points[i].wo, bs.wi);
  plc::GlossyVpl mv{points[i].p, points[i].ng, plc::microfacetEmissionScale(mb, points[i].wo), plc::kFlatShadingNormal,
                    points[i].wo, 0.f, plc::packLobe(plc::EmissionLobe::Microfacet, 0)};
  f += plc::vplContribution(points[i], mv, settings.clamp, &metal);
  // Full-BSDF VPLs: the glossy lobe a light path leaves, and the adjoint factor.
  plc::GlossyEmission ge = points[i].bsdf.glossyEmission(points[i].wo);
  float adjoint = plc::adjointShadingFactor(points[i].wo, points[i].bsdf.frame.n, points[i].ng);
  plc::GlossyVpl gv{points[i].p, points[i].ng, ge.weight * adjoint, plc::encodeOctahedral(points[i].bsdf.frame.n),
                    ge.axis, ge.exponent};
  f += plc::vplContribution(points[i], gv, settings.clamp);
  plc::Vec3f d = plc::sampleUniformSphere(rng.next(), rng.next());
  plc::Vec2f b = plc::sampleTriangleBarycentrics(rng.next(), rng.next());
  // Sampled direct light through a rectangular portal: the spherical rectangle.
  plc::SphericalRect sr{};
  plc::Vec3f q{};
  if (plc::makeSphericalRect(plc::Vec3f{-1, -1, 2}, plc::Vec3f{2, 0, 0}, plc::Vec3f{0, 2, 0}, points[i].p, sr))
    q = plc::sampleSphericalRect(sr, rng.next(), rng.next());
  out[i] = cut.radiance + batched.radiance + brute.radiance + f + plc::rgb(bound + d.x + b.x + q.z);
}
