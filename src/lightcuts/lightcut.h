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
// Kernel code: no allocation, the heap lives in caller-provided memory; visibility is a
// callable so that each backend brings its own ray tracer.
#include "lightcuts/bounds.h"

namespace plc {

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
  RGB perIntensity;  // f G V power / I of the representative
};

struct CutWorkspace {
  CutEntry* heap;
  int capacity;  // at least maxCut + number of trees
  // Optional: the final cut's clusters (tree, ref), for tests and visualisation.
  int32_t* cutTrees = nullptr;
  NodeRef* cutRefs = nullptr;
  int* cutCount = nullptr;
};

struct CutResult {
  RGB radiance;
  int cutSize = 0;
  int shadowRays = 0;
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

// f G V power / I for light j, tracing its shadow ray only when it could contribute.
template <typename Visibility>
PLC_HOST_DEVICE PLC_INLINE RGB perIntensity(const LightTreeView& t, int32_t j, const ShadingPoint& sp, float clamp,
                                            const Visibility& visible, int& shadowRays) {
  RGB c = vplContribution(sp, t, j, clamp);
  if (isBlack(c)) return RGB{};
  ++shadowRays;
  if (!visible(vplShadowRay(sp, t, j))) return RGB{};
  return c * (1.f / lightIntensity(t, j));
}

PLC_HOST_DEVICE PLC_INLINE void recordCluster(const CutWorkspace& ws, int32_t tree, NodeRef ref) {
  if (!ws.cutCount) return;
  ws.cutTrees[*ws.cutCount] = tree;
  ws.cutRefs[*ws.cutCount] = ref;
  ++*ws.cutCount;
}

}  // namespace detail

template <typename Visibility>
PLC_HOST_DEVICE CutResult lightcut(const LightTreeView* trees, int treeCount, const ShadingPoint& sp,
                                   const CutSettings& s, CutWorkspace ws, const Visibility& visible) {
  CutResult res;
  RGB total{};
  int n = 0;
  if (ws.cutCount) *ws.cutCount = 0;
  Receiver rc = Receiver::make(sp);
  for (int t = 0; t < treeCount; ++t) {
    if (trees[t].lightCount == 0) continue;
    Cluster c = clusterOf(trees[t], trees[t].root);
    float bound = clusterErrorBound(c, trees[t].kind, rc, s.clamp);
    ++res.cutSize;
    if (!(bound > 0.f)) {  // nothing in this tree can reach the point
      detail::recordCluster(ws, t, trees[t].root);
      continue;
    }
    RGB u = detail::perIntensity(trees[t], c.rep, sp, s.clamp, visible, res.shadowRays);
    total += u * c.intensity;
    if (!isLeaf(trees[t].root))
      detail::heapPush(ws.heap, n, CutEntry{bound, trees[t].root, t, c.rep, u});
    else
      detail::recordCluster(ws, t, trees[t].root);
  }
  while (n > 0 && res.cutSize < s.maxCut && n + 2 <= ws.capacity) {
    if (ws.heap[0].bound <= s.errorRatio * maxComponent(total)) break;
    CutEntry e = detail::heapPop(ws.heap, n);
    const LightTreeView& tree = trees[e.tree];
    const LightTreeNode& node = tree.nodes[e.ref];
    total = total - e.perIntensity * node.intensity;
    for (int k = 0; k < 2; ++k) {
      NodeRef r = node.child[k];
      Cluster c = clusterOf(tree, r);
      float bound = clusterErrorBound(c, tree.kind, rc, s.clamp);
      RGB u{};
      if (c.rep == e.rep)
        u = e.perIntensity;  // the inherited representative: no new shadow ray
      else if (bound > 0.f)
        u = detail::perIntensity(tree, c.rep, sp, s.clamp, visible, res.shadowRays);
      total += u * c.intensity;
      if (!isLeaf(r) && bound > 0.f) {
        detail::heapPush(ws.heap, n, CutEntry{bound, r, e.tree, c.rep, u});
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
      }
      else
        detail::recordCluster(ws, e.tree, r);  // settled: exact, or contributing nothing
    }
    ++res.cutSize;
  }
  if (s.independentShadingReps) {
    // The heap holds exactly the cut's clusters that are neither leaves (exact) nor bounded
    // by zero (contributing nothing): shade each with an independent representative.
    for (int i = 0; i < n; ++i) {
      const CutEntry& e = ws.heap[i];
      detail::recordCluster(ws, e.tree, e.ref);
      const LightTreeView& tree = trees[e.tree];
      const LightTreeNode& node = tree.nodes[e.ref];
      int32_t j = node.shadingRep;
      if (j == e.rep) continue;  // the same light: its value is known
      float intensity = node.intensity;
      total = total - e.perIntensity * intensity +
              detail::perIntensity(tree, j, sp, s.clamp, visible, res.shadowRays) * intensity;
    }
  }
  else
    for (int i = 0; i < n; ++i) detail::recordCluster(ws, ws.heap[i].tree, ws.heap[i].ref);
  // Rounding in the running sum can leave tiny negatives.
  res.radiance = RGB{maxf(total.r, 0.f), maxf(total.g, 0.f), maxf(total.b, 0.f)};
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
