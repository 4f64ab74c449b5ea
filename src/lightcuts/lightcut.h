#pragma once
// Cut selection and cluster shading (Walter 2005 sec. 4): start from the roots of the
// trees, keep a max-heap on the clusters' error bounds, and refine the largest while it
// exceeds errorRatio times the current estimate, up to maxCut clusters. Each cluster is
// shaded by a representative j: estimate = (f_j G_j V_j power_j / I_j) * I_cluster, an
// unbiased estimate of the cluster's sum when P(j) = I_j / I_cluster. A refined node's
// representative lives on in one child, so a refinement costs one new shadow ray.
//
// The cut itself depends on the representatives' values (a low estimate refines further,
// a high one stops early), so shading the final cut with the same representatives that chose
// it is biased upward (tests/stat/lightcuts_test.cpp measures it). With independentShadingReps
// (the default) each cluster of the final cut is shaded by the node's second representative,
// drawn at build time by the same rule but independently of the first: independent of the
// cut, hence unbiased, at up to one more shadow ray per cluster. Being fixed per tree, its
// error is coherent across neighbouring pixels, as in Walter 2005, rather than noise.
//
// A glossy VPL's value at a point depends on its lobe's direction, which a representative
// drawn by intensity ignores: where a cluster holds a few VPLs whose lobes point at the
// point, the estimate is usually low and rarely a spike of the whole cluster's intensity (a
// heavy tail: on the Bitterli staircase the image means of 4 iterations spread by 0.9%; by 12%
// before the glossy tree kept its lobe classes apart, light_tree_build.cpp). With
// CutWorkspace::repRng a glossy cluster of the final cut is shaded instead by a light drawn at
// the point, down the tree by the children's bounds there (detail::sampleClusterLight), in the
// manner of Yuksel's stochastic lightcuts (2019): still independent of the cut, so unbiased.
//
// Shadow rays go to the visibility callable kShadowBatch at a time where it takes batches (an
// Embree packet on the CPU): refinement goes on by bounds while its rays wait (a waiting value
// is needed only by the stopping test), so that it refines the clusters one ray at a time would.
//
// Kernel code: no allocation, the heap lives in caller-provided memory; visibility is a
// callable so that each backend brings its own ray tracer.
#include <type_traits>

#include "core/rng.h"
#include "lightcuts/bounds.h"

namespace plc {

// Shadow rays go to the visibility callable in batches of up to this many (one Embree packet).
constexpr int kShadowBatch = 8;
static_assert(kLightKinds <= kShadowBatch, "the roots' rays are one batch");

struct CutSettings {
  float errorRatio = 0.02f;
  int maxCut = 1000;
  float clamp = kInfinity;  // bound b on the geometry term
  bool independentShadingReps = true;  // shade by the independent shadingRep (see above)
};

struct CutEntry {
  float bound;
  NodeRef ref;
  int32_t tree;
  int32_t rep;
  RGB perIntensity;     // f G V power / I of the representative, once its shadow ray is traced
  int32_t pending = -1;  // >= 0: that ray waits in the shadow batch (its slot); perIntensity unset
};

struct CutWorkspace {
  CutEntry* heap;
  int capacity;  // at least maxCut + number of trees
  // Optional: the final cut's clusters (tree, ref), for tests and visualisation.
  int32_t* cutTrees = nullptr;
  NodeRef* cutRefs = nullptr;
  int* cutCount = nullptr;
  // Optional: shade the final cut's clusters of glossy VPLs by lights drawn at the shading
  // point (detail::sampleClusterLight) from this generator, instead of their build-time
  // shadingRep (LightcutsSettings::sampledReps).
  Pcg32* repRng = nullptr;
};

struct CutResult {
  RGB radiance;
  int cutSize = 0;
  int shadowRays = 0;
  float maxBound = 0.f;  // lightcut(): the largest error bound among the cut's unrefined clusters
};

namespace detail {

PLC_HOST_DEVICE PLC_INLINE void heapPush(CutEntry* h, int& n, const CutEntry& e) {
  int i = n++;
  while (i > 0) {
    int parent = (i - 1) / 2;
    if (h[parent].bound >= e.bound) break;
    h[i] = h[parent];
    i = parent;
  }
  h[i] = e;
}

PLC_HOST_DEVICE PLC_INLINE CutEntry heapPop(CutEntry* h, int& n) {
  CutEntry top = h[0];
  CutEntry last = h[--n];
  int i = 0;
  while (true) {
    int c = 2 * i + 1;
    if (c >= n) break;
    if (c + 1 < n && h[c + 1].bound > h[c].bound) ++c;
    if (h[c].bound <= last.bound) break;
    h[i] = h[c];
    i = c;
  }
  if (n > 0) h[i] = last;
  return top;
}

// The visibility of `count` rays: the callable's batch form, operator()(const Ray*, int,
// bool* visible), where it has one (an Embree packet on the CPU), else one ray at a time.
template <typename Visibility>
PLC_HOST_DEVICE PLC_INLINE void visibleBatch(const Visibility& visible, const Ray* rays, int count, bool* out) {
  if constexpr (std::is_invocable_v<const Visibility&, const Ray*, int, bool*>)
    visible(rays, count, out);
  else
    for (int i = 0; i < count; ++i) out[i] = visible(rays[i]);
}

// Shadow rays toward lights, with what each light gives if it is visible, traced
// kShadowBatch at a time. Room for two per refined cluster: the tree builder gives every
// node one child with its representative (one new ray per refinement), but a tree without
// that property must not overflow it.
struct ShadowBatch {
  static constexpr int kCapacity = 2 * kShadowBatch;
  Ray rays[kCapacity];
  RGB value[kCapacity];  // f G power, unoccluded
  bool visible[kCapacity];
  int count = 0;
  // Queues light j's shadow ray where it could contribute: its slot, or -1 (it gives nothing).
  PLC_HOST_DEVICE PLC_INLINE int add(const LightTreeView& t, int32_t j, const ShadingPoint& sp, float clamp,
                                     int& shadowRays) {
    RGB c = vplContribution(sp, t, j, clamp);
    if (isBlack(c)) return -1;
    ++shadowRays;
    rays[count] = vplShadowRay(sp, t, j);
    value[count] = c;
    return count++;
  }
  // add() for up to four lights (trees[k], lights[k]) at once, their slots in slots[k]: the
  // same values, on the CPU the oriented VPLs' geometry in SSE lanes.
  PLC_HOST_DEVICE PLC_FORCEINLINE void add4(const LightTreeView* const* trees, const int32_t* lights, int m,
                                            const ShadingPoint& sp, float clamp, int& shadowRays, int* slots) {
#if PLC_SSE
    bool oriented = m > 1;
    for (int k = 0; k < m; ++k) oriented = oriented && trees[k]->kind == LightKind::Oriented;
    if (oriented) {
      addOriented4(*trees[0], lights, m, sp, clamp, shadowRays, slots);
      return;
    }
#endif
    for (int k = 0; k < m; ++k) slots[k] = add(*trees[k], lights[k], sp, clamp, shadowRays);
  }
#if PLC_SSE
  // vplContribution() of up to four oriented VPLs of tree t, by the same operations in the
  // same order; the BSDF and the shadow ray per light, as add() does.
  PLC_FORCEINLINE void addOriented4(const LightTreeView& t, const int32_t* lights, int m, const ShadingPoint& sp,
                                    float clamp, int& shadowRays, int* slots) {
    using sse::dot3;
    using sse::select;
    const Vpl* v[4];
    for (int k = 0; k < 4; ++k) v[k] = &t.lights[lights[k < m ? k : 0]];
    __m128 qx = sse::lanes(v, [](const Vpl& l) { return l.p.x; }), qy = sse::lanes(v, [](const Vpl& l) { return l.p.y; }),
           qz = sse::lanes(v, [](const Vpl& l) { return l.p.z; });
    __m128 nqx = sse::lanes(v, [](const Vpl& l) { return l.n.x; }), nqy = sse::lanes(v, [](const Vpl& l) { return l.n.y; }),
           nqz = sse::lanes(v, [](const Vpl& l) { return l.n.z; });
    __m128 px = _mm_set1_ps(sp.p.x), py = _mm_set1_ps(sp.p.y), pz = _mm_set1_ps(sp.p.z);
    __m128 ngx = _mm_set1_ps(sp.ng.x), ngy = _mm_set1_ps(sp.ng.y), ngz = _mm_set1_ps(sp.ng.z);
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.f);
    __m128 dx = _mm_sub_ps(qx, px), dy = _mm_sub_ps(qy, py), dz = _mm_sub_ps(qz, pz);
    __m128 d2 = dot3(dx, dy, dz, dx, dy, dz);
    __m128 ok = _mm_cmpgt_ps(d2, zero);  // !(d2 > 0): nothing
    __m128 invD = _mm_div_ps(one, _mm_sqrt_ps(d2));
    __m128 invD2 = _mm_mul_ps(invD, invD);
    __m128 wx = _mm_mul_ps(dx, invD), wy = _mm_mul_ps(dy, invD), wz = _mm_mul_ps(dz, invD);
    const Vec3f& n = sp.bsdf.frame.n;
    __m128 cosX = dot3(wx, wy, wz, _mm_set1_ps(n.x), _mm_set1_ps(n.y), _mm_set1_ps(n.z));
    __m128 cosY = _mm_xor_ps(dot3(wx, wy, wz, nqx, nqy, nqz), _mm_set1_ps(-0.f));
    ok = _mm_and_ps(ok, _mm_cmpnle_ps(cosY, zero));  // cosY <= 0: nothing
    __m128 g = _mm_min_ps(_mm_mul_ps(_mm_mul_ps(cosX, cosY), invD2), _mm_set1_ps(clamp));
    __m128 cosNg = dot3(wx, wy, wz, ngx, ngy, ngz);
    ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpnle_ps(g, zero), _mm_cmpnle_ps(cosNg, zero)));
    int mask = _mm_movemask_ps(ok);
    if (!mask) {
      for (int k = 0; k < m; ++k) slots[k] = -1;
      return;
    }
    // The shadow rays, as spawnShadowRay(sp.p, sp.ng, v.p, v.n) makes them: from sp.p moved off
    // its surface toward the light, to the VPL moved off its own toward sp.p.
    float eps = rayOffsetScale(sp.p);
    __m128 up = _mm_cmpge_ps(dot3(dx, dy, dz, ngx, ngy, ngz), zero);
    __m128 ox = select(up, _mm_set1_ps(sp.p.x + sp.ng.x * eps), _mm_set1_ps(sp.p.x - sp.ng.x * eps));
    __m128 oy = select(up, _mm_set1_ps(sp.p.y + sp.ng.y * eps), _mm_set1_ps(sp.p.y - sp.ng.y * eps));
    __m128 oz = select(up, _mm_set1_ps(sp.p.z + sp.ng.z * eps), _mm_set1_ps(sp.p.z - sp.ng.z * eps));
    // rayOffsetScale(q) = 2e-5 (1 + maxComponent(vabs(q)))
    __m128 epsQ = _mm_mul_ps(_mm_set1_ps(2e-5f),
                             _mm_add_ps(one, _mm_max_ps(sse::abs(qx), _mm_max_ps(sse::abs(qy), sse::abs(qz)))));
    __m128 back = _mm_cmpge_ps(dot3(_mm_sub_ps(px, qx), _mm_sub_ps(py, qy), _mm_sub_ps(pz, qz), nqx, nqy, nqz), zero);
    __m128 ex = _mm_mul_ps(nqx, epsQ), ey = _mm_mul_ps(nqy, epsQ), ez = _mm_mul_ps(nqz, epsQ);
    __m128 flat = _mm_and_ps(_mm_and_ps(_mm_cmpeq_ps(nqx, zero), _mm_cmpeq_ps(nqy, zero)), _mm_cmpeq_ps(nqz, zero));
    __m128 tx = select(flat, qx, select(back, _mm_add_ps(qx, ex), _mm_sub_ps(qx, ex)));
    __m128 ty = select(flat, qy, select(back, _mm_add_ps(qy, ey), _mm_sub_ps(qy, ey)));
    __m128 tz = select(flat, qz, select(back, _mm_add_ps(qz, ez), _mm_sub_ps(qz, ez)));
    __m128 ddx = _mm_sub_ps(tx, ox), ddy = _mm_sub_ps(ty, oy), ddz = _mm_sub_ps(tz, oz);
    __m128 len = _mm_sqrt_ps(dot3(ddx, ddy, ddz, ddx, ddy, ddz));
    __m128 inv = _mm_div_ps(one, len);
    alignas(16) float gs[4], xs[4], ys[4], zs[4], r[7][4];
    _mm_store_ps(gs, g);
    _mm_store_ps(xs, wx);
    _mm_store_ps(ys, wy);
    _mm_store_ps(zs, wz);
    _mm_store_ps(r[0], ox);
    _mm_store_ps(r[1], oy);
    _mm_store_ps(r[2], oz);
    _mm_store_ps(r[3], _mm_mul_ps(ddx, inv));
    _mm_store_ps(r[4], _mm_mul_ps(ddy, inv));
    _mm_store_ps(r[5], _mm_mul_ps(ddz, inv));
    _mm_store_ps(r[6], _mm_mul_ps(len, _mm_set1_ps(1.f - 1e-5f)));
    for (int k = 0; k < m; ++k) {
      slots[k] = -1;
      Vec3f wi{xs[k], ys[k], zs[k]};
      if (!(mask & (1 << k)) || !aboveShadingNormal(v[k]->shadingNormal, -wi)) continue;
      RGB c = sp.bsdf.eval(sp.wo, wi) * v[k]->power * gs[k];
      if (isBlack(c)) continue;
      ++shadowRays;
      rays[count] = Ray{Vec3f{r[0][k], r[1][k], r[2][k]}, Vec3f{r[3][k], r[4][k], r[5][k]}, r[6][k]};
      value[count] = c;
      slots[k] = count++;
    }
  }
#endif
  template <typename Visibility>
  PLC_HOST_DEVICE PLC_INLINE void trace(const Visibility& v) {
    for (int i = 0; i < count; i += kShadowBatch)
      visibleBatch(v, rays + i, count - i < kShadowBatch ? count - i : kShadowBatch, visible + i);
  }
  // f G V power / I of light j, queued in `slot` (or -1), once traced.
  PLC_HOST_DEVICE PLC_INLINE RGB result(const LightTreeView& t, int32_t j, int slot) const {
    if (slot < 0 || !visible[slot]) return RGB{};
    return value[slot] * (1.f / lightIntensity(t, j));
  }
};

// A light whose shadow ray waits in the batch (its slot), and the intensity its f G V power / I
// is scaled by: a settled leaf of lightcut(), a cluster of shadeCut().
struct Queued {
  int32_t tree, light, slot;
  float intensity;
};

// The refinement's rays wait in `batch` while refinement goes on by bounds alone: a cluster's
// value is needed only for the running estimate (the stopping test) and by the child that
// inherits its representative, which inherits the pending slot too. Traces them and fills in
// every waiting value, adding each to the estimate.
template <typename Visibility>
PLC_HOST_DEVICE PLC_INLINE void resolvePending(const LightTreeView* trees, CutEntry* heap, int n, ShadowBatch& batch,
                                               Queued* settled, int& settledCount, RGB& total,
                                               const Visibility& visible) {
  if (batch.count == 0) return;
  batch.trace(visible);
  for (int i = 0; i < n; ++i) {
    CutEntry& h = heap[i];
    if (h.pending < 0) continue;
    const LightTreeView& t = trees[h.tree];
    h.perIntensity = batch.result(t, h.rep, h.pending);
    h.pending = -1;
    total += h.perIntensity * t.nodes[h.ref].intensity;
  }
  for (int i = 0; i < settledCount; ++i)
    total += batch.result(trees[settled[i].tree], settled[i].light, settled[i].slot) * settled[i].intensity;
  settledCount = 0;
  batch.count = 0;
}

// A light of the cluster under node r drawn at sp by descending the tree: each child with
// probability proportional to its importance at sp (a node its error bound, a leaf its own
// unoccluded value), so that the lights whose lobes and distances make them bright at sp are
// drawn more often than their intensity alone would. Returns the light, and in `weight`
// I_j / P(j): its f G V power / I times the weight is an unbiased estimate of the cluster's sum
// at sp (the bounds are never below the true values, so a child of importance 0 contributes
// nothing). -1 where the cluster provably contributes nothing.
PLC_HOST_DEVICE PLC_INLINE int32_t sampleClusterLight(const LightTreeView& t, NodeRef r, const ShadingPoint& sp,
                                                      const Receiver& rc, float clamp, Pcg32& rng, float& weight) {
  double p = 1.0;
  while (!isLeaf(r)) {
    const LightTreeNode& node = t.nodes[r];
    float w[2];
    if (!isLeaf(node.child[0]) && !isLeaf(node.child[1])) {
      Cluster c[2] = {clusterOf(t, node.child[0]), clusterOf(t, node.child[1])};
      clusterErrorBound2(c, t.kind, rc, clamp, w);
    } else {
      for (int k = 0; k < 2; ++k) {
        NodeRef ch = node.child[k];
        w[k] = isLeaf(ch) ? maxComponent(vplContribution(sp, t, leafLight(ch), clamp))
                          : clusterErrorBound(clusterOf(t, ch), t.kind, rc, clamp);
      }
    }
    if (!(w[0] > 0.f)) w[0] = 0.f;
    if (!(w[1] > 0.f)) w[1] = 0.f;
    float sum = w[0] + w[1];
    if (!(sum > 0.f)) return -1;
    int k = w[0] > 0.f && (w[1] == 0.f || rng.next() * sum < w[0]) ? 0 : 1;
    p *= double(w[k]) / double(sum);
    r = node.child[k];
  }
  int32_t j = leafLight(r);
  weight = float(double(lightIntensity(t, j)) / p);
  return j;
}

PLC_HOST_DEVICE PLC_INLINE void recordCluster(const CutWorkspace& ws, int32_t tree, NodeRef ref) {
  if (!ws.cutCount) return;
  ws.cutTrees[*ws.cutCount] = tree;
  ws.cutRefs[*ws.cutCount] = ref;
  ++*ws.cutCount;
}

}  // namespace detail

// trees: one per light kind (treeCount <= kLightKinds; the rest are not read).
template <typename Visibility>
PLC_HOST_DEVICE CutResult lightcut(const LightTreeView* trees, int treeCount, const ShadingPoint& sp,
                                   const CutSettings& s, CutWorkspace ws, const Visibility& visible) {
  if (treeCount > kLightKinds) treeCount = kLightKinds;
  CutResult res;
  RGB total{};
  int n = 0;
  if (ws.cutCount) *ws.cutCount = 0;
  Receiver rc = Receiver::make(sp);
  detail::ShadowBatch batch;
  detail::Queued settled[detail::ShadowBatch::kCapacity];
  int settledCount = 0;
  // The roots (at most kLightKinds <= kShadowBatch of them): their representatives' rays at once.
  for (int t = 0; t < treeCount; ++t) {
    if (trees[t].lightCount == 0) continue;
    Cluster c = clusterOf(trees[t], trees[t].root);
    float bound = clusterErrorBound(c, trees[t].kind, rc, s.clamp);
    ++res.cutSize;
    if (!(bound > 0.f)) {  // nothing in this tree can reach the point
      detail::recordCluster(ws, t, trees[t].root);
      continue;
    }
    int slot = batch.add(trees[t], c.rep, sp, s.clamp, res.shadowRays);
    if (!isLeaf(trees[t].root)) {
      detail::heapPush(ws.heap, n, CutEntry{bound, trees[t].root, t, c.rep, RGB{}, slot});
    } else {
      detail::recordCluster(ws, t, trees[t].root);
      if (slot >= 0) settled[settledCount++] = detail::Queued{t, c.rep, slot, c.intensity};
    }
  }
  detail::resolvePending(trees, ws.heap, n, batch, settled, settledCount, total, visible);
  // Refinement, the largest bound first (Walter 2005). Its shadow rays wait until kShadowBatch
  // - 1 of them are queued (a refinement queues at most two), or the stopping test would stop
  // on an estimate that lacks them: the cut is then what one ray at a time would choose where
  // maxCut stops it, and at most a few clusters larger where the error ratio does (its
  // estimate lags by the waiting rays). Either way the shading below is independent of it.
  while (n > 0 && res.cutSize < s.maxCut && n + 2 <= ws.capacity) {
    if (ws.heap[0].bound <= s.errorRatio * maxComponent(total)) {
      if (batch.count == 0) break;
      detail::resolvePending(trees, ws.heap, n, batch, settled, settledCount, total, visible);
      continue;
    }
    CutEntry e = detail::heapPop(ws.heap, n);
    const LightTreeView& tree = trees[e.tree];
    const LightTreeNode& node = tree.nodes[e.ref];
    if (e.pending < 0) total = total - e.perIntensity * node.intensity;  // a pending value is not in it
    // The children's bounds, both at once; a leaf needs none: its light's own value is exact
    // (zero where it cannot reach sp).
    Cluster children[2] = {clusterOf(tree, node.child[0]), clusterOf(tree, node.child[1])};
    float bounds[2] = {1.f, 1.f};
    if (!isLeaf(node.child[0]) && !isLeaf(node.child[1]))
      clusterErrorBound2(children, tree.kind, rc, s.clamp, bounds);
    else
      for (int k = 0; k < 2; ++k)
        if (!isLeaf(node.child[k])) bounds[k] = clusterErrorBound(children[k], tree.kind, rc, s.clamp);
    for (int k = 0; k < 2; ++k) {
      NodeRef r = node.child[k];
      const Cluster& c = children[k];
      float bound = bounds[k];
      RGB u{};
      int slot = -1;
      if (c.rep == e.rep) {  // the inherited representative: no new shadow ray
        u = e.perIntensity;
        slot = e.pending;
      } else if (bound > 0.f) {
        slot = batch.add(tree, c.rep, sp, s.clamp, res.shadowRays);
      }
      if (!isLeaf(r) && bound > 0.f) {
        if (slot < 0) total += u * c.intensity;
        detail::heapPush(ws.heap, n, CutEntry{bound, r, e.tree, c.rep, u, slot});
        // Refining it will read its children: start fetching them (the tree is far larger
        // than the caches, and the heap order leaves time).
        const LightTreeNode& rn = tree.nodes[r];
        for (int g = 0; g < 2; ++g)
          if (isLeaf(rn.child[g]) && tree.glossy)
            PLC_PREFETCH(&tree.glossy[leafLight(rn.child[g])]);
          else if (isLeaf(rn.child[g]))
            PLC_PREFETCH(&tree.lights[leafLight(rn.child[g])]);
          else
            PLC_PREFETCH(&tree.nodes[rn.child[g]]);
      } else {
        detail::recordCluster(ws, e.tree, r);  // settled: exact, or contributing nothing
        if (slot >= 0)
          settled[settledCount++] = detail::Queued{e.tree, c.rep, slot, c.intensity};
        else
          total += u * c.intensity;
      }
    }
    ++res.cutSize;
    if (batch.count >= kShadowBatch - 1 || settledCount + 2 > detail::ShadowBatch::kCapacity)
      detail::resolvePending(trees, ws.heap, n, batch, settled, settledCount, total, visible);
  }
  detail::resolvePending(trees, ws.heap, n, batch, settled, settledCount, total, visible);
  res.maxBound = n > 0 ? ws.heap[0].bound : 0.f;
  if (s.independentShadingReps) {
    // The heap holds exactly the cut's clusters that are neither leaves (exact) nor bounded
    // by zero (contributing nothing): shade each with an independent representative, their
    // shadow rays kShadowBatch at a time.
    // Windows of up to kWindow heap entries, their lights queued four at a time (add4) until
    // kShadowBatch rays wait (at most kShadowBatch + 3 <= the batch's capacity).
    // With ws.repRng a glossy cluster's light is drawn at sp instead (detail::sampleClusterLight),
    // with its weight I_j / P(j) in place of the cluster's intensity.
    constexpr int kWindow = 2 * kShadowBatch;
    constexpr int kSameLight = -2, kNothing = -3;
    int slots[kWindow];
    int32_t lights[kWindow];
    float weights[kWindow];
    for (int first = 0; first < n;) {
      int w = 0;
      batch.count = 0;
      while (first + w < n && w < kWindow && batch.count < kShadowBatch) {
        const LightTreeView* laneTree[4];
        int32_t laneLight[4];
        int laneEntry[4], laneSlot[4], m = 0;
        for (; m < 4 && first + w < n && w < kWindow; ++w) {
          const CutEntry& e = ws.heap[first + w];
          detail::recordCluster(ws, e.tree, e.ref);
          const LightTreeNode& node = trees[e.tree].nodes[e.ref];
          int32_t j = node.shadingRep;
          weights[w] = node.intensity;
          if (ws.repRng && trees[e.tree].kind == LightKind::Glossy) {
            j = detail::sampleClusterLight(trees[e.tree], e.ref, sp, rc, s.clamp, *ws.repRng, weights[w]);
            if (j < 0) {
              slots[w] = kNothing;
              continue;
            }
          }
          lights[w] = j;
          slots[w] = kSameLight;  // the same light as the cut's: its value is known
          if (j == e.rep) continue;
          laneTree[m] = &trees[e.tree];
          laneLight[m] = j;
          laneEntry[m++] = w;
        }
        batch.add4(laneTree, laneLight, m, sp, s.clamp, res.shadowRays, laneSlot);
        for (int k = 0; k < m; ++k) slots[laneEntry[k]] = laneSlot[k];
      }
      batch.trace(visible);
      for (int k = 0; k < w; ++k) {
        const CutEntry& f = ws.heap[first + k];
        const LightTreeView& tree = trees[f.tree];
        const LightTreeNode& node = tree.nodes[f.ref];
        // The cut's own light at the cluster's intensity: its term is in the total already.
        if (slots[k] == kSameLight && weights[k] == node.intensity) continue;
        RGB value = slots[k] == kNothing ? RGB{} : slots[k] == kSameLight ? f.perIntensity
                                                                          : batch.result(tree, lights[k], slots[k]);
        total = total - f.perIntensity * node.intensity + value * weights[k];
      }
      first += w;
    }
    batch.count = 0;
  }
  else
    for (int i = 0; i < n; ++i) detail::recordCluster(ws, ws.heap[i].tree, ws.heap[i].ref);
  // Rounding in the running sum can leave tiny negatives.
  res.radiance = RGB{maxf(total.r, 0.f), maxf(total.g, 0.f), maxf(total.b, 0.f)};
  return res;
}

// Whether a cut chosen elsewhere fits sp: none of its clusters of `kind` (every kind:
// kLightKinds) has an error bound at sp above `limit`. Leaves are exact and always fit.
PLC_HOST_DEVICE PLC_INLINE bool cutFits(const LightTreeView* trees, const int32_t* cutTrees, const NodeRef* cutRefs,
                                        int cutCount, const ShadingPoint& sp, float clamp, float limit, int kind) {
  Receiver rc = Receiver::make(sp);
  for (int i = 0; i < cutCount; ++i) {
    const LightTreeView& t = trees[cutTrees[i]];
    if (isLeaf(cutRefs[i]) || (kind != kLightKinds && int(t.kind) != kind)) continue;
    if (clusterErrorBound(clusterOf(t, cutRefs[i]), t.kind, rc, clamp) > limit) return false;
  }
  return true;
}

// A cut chosen elsewhere (at a neighbouring shading point, by lightcut() with the workspace's
// cutTrees/cutRefs), shaded at sp: every cluster by its shadingRep (a leaf by its light,
// exactly), their shadow rays kShadowBatch at a time. Unbiased at sp whatever point chose the
// cut, since the cut depends only on the trees and their first representatives, and the
// shading representatives are drawn independently of both (lightcut.h's top). Walter et al.
// 2006 (multidimensional lightcuts) and the reconstruction cuts of Walter 2005 sec. 5 reuse
// cuts across neighbouring points the same way; here without interpolation, so the estimate
// stays unbiased and only its variance depends on how well the cut fits sp.
// With repRng, each glossy cluster's light is drawn at sp (detail::sampleClusterLight), as
// lightcut() does with CutWorkspace::repRng.
template <typename Visibility>
PLC_HOST_DEVICE CutResult shadeCut(const LightTreeView* trees, const int32_t* cutTrees, const NodeRef* cutRefs,
                                   int cutCount, const ShadingPoint& sp, float clamp, const Visibility& visible,
                                   Pcg32* repRng = nullptr) {
  CutResult res;
  res.cutSize = cutCount;
  RGB total{};
  Receiver rc;  // the draws' bounds need it
  if (repRng) rc = Receiver::make(sp);
  detail::ShadowBatch batch;
  detail::Queued queued[detail::ShadowBatch::kCapacity];
  int w = 0;
  // The lights four at a time (add4), traced once kShadowBatch rays wait.
  for (int i = 0; i < cutCount;) {
    const LightTreeView* laneTree[4];
    int32_t laneLight[4];
    int laneTreeIndex[4], laneSlot[4];
    float laneIntensity[4];
    int m = 0;
    for (; m < 4 && i < cutCount; ++i, ++m) {
      const LightTreeView& t = trees[cutTrees[i]];
      NodeRef r = cutRefs[i];
      if (isLeaf(r)) {
        laneLight[m] = leafLight(r);
        laneIntensity[m] = lightIntensity(t, laneLight[m]);
      } else if (repRng && t.kind == LightKind::Glossy) {
        laneLight[m] = detail::sampleClusterLight(t, r, sp, rc, clamp, *repRng, laneIntensity[m]);
        if (laneLight[m] < 0) {  // nothing of it reaches sp
          --m;
          continue;
        }
      } else {
        laneLight[m] = t.nodes[r].shadingRep;
        laneIntensity[m] = t.nodes[r].intensity;
      }
      laneTree[m] = &t;
      laneTreeIndex[m] = cutTrees[i];
    }
    batch.add4(laneTree, laneLight, m, sp, clamp, res.shadowRays, laneSlot);
    for (int k = 0; k < m; ++k)
      if (laneSlot[k] >= 0) queued[w++] = detail::Queued{laneTreeIndex[k], laneLight[k], laneSlot[k], laneIntensity[k]};
    if (batch.count < kShadowBatch && i < cutCount) continue;
    batch.trace(visible);
    for (int k = 0; k < w; ++k)
      total += batch.result(trees[queued[k].tree], queued[k].light, queued[k].slot) * queued[k].intensity;
    batch.count = 0;
    w = 0;
  }
  res.radiance = total;
  return res;
}

// Every light of every tree, each with its own shadow ray: the ground truth of the cut.
template <typename Visibility>
PLC_HOST_DEVICE CutResult bruteForceVpls(const LightTreeView* trees, int treeCount, const ShadingPoint& sp, float clamp,
                                         const Visibility& visible) {
  CutResult res;
  RGB total{};
  for (int t = 0; t < treeCount; ++t)
    for (int32_t j = 0; j < trees[t].lightCount; ++j) {
      RGB c = vplContribution(sp, trees[t], j, clamp);
      if (isBlack(c)) continue;
      ++res.shadowRays;
      if (visible(vplShadowRay(sp, trees[t], j))) total += c;
    }
  res.cutSize = 0;
  for (int t = 0; t < treeCount; ++t) res.cutSize += trees[t].lightCount;
  res.radiance = total;
  return res;
}

}  // namespace plc
