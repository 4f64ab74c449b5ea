// Top-down binned light-tree build (12 bins per axis, pbrt-v4 style), with Walter 2005's
// cluster metric as the split cost: intensity * (diagonal^2 + c^2 * spread-of-normals^2).
// O(n log n), parallel over subtrees and, for large ranges, within the binning pass. The
// VPLs themselves are partitioned (no index indirection: the passes stream through memory).
// Internal nodes are indexed by the gap between the two leaf ranges they split, so the
// layout is the same for any thread count. The glossy tree's first splits separate its lobe
// classes (vpl.h, glossyLobeClass; docs/lightcuts.md, "Light trees").
#include <tbb/blocked_range.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>

#include "core/rng.h"
#include "lightcuts/light_tree_builder.h"

namespace plc {
namespace {

constexpr int kBins = 12;
constexpr uint32_t kParallelRange = 4096;      // subtrees built as parallel tasks
constexpr uint32_t kParallelBinning = 131072;  // ranges binned by a parallel reduction
constexpr uint32_t kBinSamples = 4096;         // larger ranges choose their split from a stride sample
// Small ranges split at the median of their widest coordinate: binning's fixed cost per node
// (72 bins) would dominate the build there.
constexpr uint32_t kMedianRange = 32;
// Split coordinates: the 3 position axes, and for oriented lights the normal's 3 axes too,
// so that lights at one place facing apart (two sides of a wall) land in different subtrees.
constexpr int kMaxAxes = 6;

struct BinInfo {
  Bounds3f box, normals;
  float intensity = 0;
  uint32_t count = 0;
  void add(const BinInfo& o) {
    box.expand(o.box);
    normals.expand(o.normals);
    intensity += o.intensity;
    count += o.count;
  }
};

struct Bins {
  BinInfo bin[kMaxAxes][kBins];
};

// V is Vpl (omni, oriented, directional) or GlossyVpl.
template <typename V>
struct Builder {
  LightKind kind;
  std::vector<V>& lights;
  std::vector<LightTreeNode>& nodes;
  uint64_t seed;
  float orientWeight;  // c^2 of Walter's metric: the root box diagonal squared

  bool oriented() const { return kind == LightKind::Oriented || kind == LightKind::Glossy; }
  int axes() const { return oriented() ? 6 : 3; }
  Vec3f key(const V& v) const { return kind == LightKind::Directional ? v.n : v.p; }
  float coord(const V& v, int axis) const { return axis < 3 ? key(v)[axis] : lightOrientation(v)[axis - 3]; }

  double metric(const BinInfo& b) const {
    if (b.count == 0) return 0;
    double m = double(lengthSquared(b.box.extent()));
    if (oriented()) m += double(orientWeight) * 0.25 * double(lengthSquared(b.normals.extent()));
    return double(b.intensity) * m;
  }

  // The split coordinates' bounds of a range.
  struct CoordBounds {
    float lo[kMaxAxes], hi[kMaxAxes];
  };
  CoordBounds boundsOf(const BinInfo& b) const {
    CoordBounds c;
    for (int a = 0; a < 3; ++a) {
      c.lo[a] = b.box.lo[a];
      c.hi[a] = b.box.hi[a];
      c.lo[a + 3] = b.normals.lo[a];
      c.hi[a + 3] = b.normals.hi[a];
    }
    return c;
  }

  int binOf(const V& v, int axis, const float* lo, const float* scale) const {
    return std::min(kBins - 1, std::max(0, int((coord(v, axis) - lo[axis]) * scale[axis])));
  }

  // Partitions lights[b, e) (whose coordinate bounds are cb) and returns the split position
  // m, b < m < e, with the bounds of both sides.
  uint32_t split(uint32_t b, uint32_t e, const CoordBounds& cb, CoordBounds& leftBounds, CoordBounds& rightBounds) {
    if (e - b <= kMedianRange) return medianSplit(b, e, cb, leftBounds, rightBounds);
    const float* lo = cb.lo;
    float scale[kMaxAxes];
    for (int a = 0; a < kMaxAxes; ++a) {
      // A denormal extent would make the scale infinite and the bin index NaN.
      float sc = a < axes() && cb.hi[a] > lo[a] ? kBins / (cb.hi[a] - lo[a]) : 0.f;
      scale[a] = std::isfinite(sc) && sc < 1e30f ? sc : 0.f;
    }
    uint32_t stride = std::max<uint32_t>(1, (e - b) / kBinSamples);
    auto fill = [&](uint32_t from, uint32_t to, Bins& bins) {
      for (uint32_t i = from; i < to; i += stride) {
        const V& v = lights[i];
        Vec3f k = key(v), o = lightOrientation(v);
        float in = lightIntensity(v);
        for (int a = 0; a < axes(); ++a) {
          if (scale[a] == 0.f) continue;
          BinInfo& bi = bins.bin[a][binOf(v, a, lo, scale)];
          bi.box.expand(k);
          bi.normals.expand(o);
          bi.intensity += in;
          bi.count++;
        }
      }
    };
    Bins bins;
    fill(b, e, bins);
    double bestCost = 1e300;
    int bestAxis = -1, bestBin = 0;
    for (int a = 0; a < axes(); ++a) {
      if (scale[a] == 0.f) continue;
      BinInfo right[kBins];
      right[kBins - 1] = bins.bin[a][kBins - 1];
      for (int i = kBins - 2; i >= 0; --i) {
        right[i] = right[i + 1];
        right[i].add(bins.bin[a][i]);
      }
      BinInfo left;
      for (int i = 0; i < kBins - 1; ++i) {
        left.add(bins.bin[a][i]);
        if (left.count == 0 || right[i + 1].count == 0) continue;
        double cost = metric(left) + metric(right[i + 1]);
        if (cost < bestCost) {
          bestCost = cost;
          bestAxis = a;
          bestBin = i;
        }
      }
    }
    uint32_t m = b + (e - b) / 2;
    bool byBins = false;
    if (bestAxis >= 0) {
      auto* mid = std::partition(lights.data() + b, lights.data() + e,
                                 [&](const V& v) { return binOf(v, bestAxis, lo, scale) <= bestBin; });
      uint32_t pm = uint32_t(mid - lights.data());
      byBins = pm > b && pm < e;
      if (byBins) m = pm;
    }
    // Each side's exact bounds: from the bins when every light was binned, else a pass.
    if (byBins && stride == 1) {
      BinInfo l, r;
      for (int i = 0; i < kBins; ++i) (i <= bestBin ? l : r).add(bins.bin[bestAxis][i]);
      leftBounds = boundsOf(l);
      rightBounds = boundsOf(r);
    } else {
      leftBounds = scan(b, m);
      rightBounds = scan(m, e);
    }
    return m;
  }

  uint32_t medianSplit(uint32_t b, uint32_t e, const CoordBounds& cb, CoordBounds& leftBounds,
                       CoordBounds& rightBounds) {
    // Widest coordinate, normals weighted as in the metric (c/2 per unit of normal spread).
    float normalScale = oriented() ? 0.5f * sqrtf(orientWeight) : 0.f;
    int axis = 0;
    float widest = -1.f;
    for (int a = 0; a < axes(); ++a) {
      float w = (cb.hi[a] - cb.lo[a]) * (a < 3 ? 1.f : normalScale);
      if (w > widest) {
        widest = w;
        axis = a;
      }
    }
    uint32_t m = b + (e - b) / 2;
    std::nth_element(lights.data() + b, lights.data() + m, lights.data() + e,
                     [&](const V& x, const V& y) { return coord(x, axis) < coord(y, axis); });
    leftBounds = scan(b, m);
    rightBounds = scan(m, e);
    return m;
  }

  // Bounds by a pass over the range (parallel when large).
  CoordBounds scan(uint32_t b, uint32_t e) const {
    auto one = [&](uint32_t from, uint32_t to) {
      BinInfo bi;
      for (uint32_t i = from; i < to; ++i) {
        bi.box.expand(key(lights[i]));
        bi.normals.expand(lightOrientation(lights[i]));
      }
      return bi;
    };
    BinInfo all = e - b >= kParallelBinning
                      ? tbb::parallel_reduce(
                            tbb::blocked_range<uint32_t>(b, e, 16384), BinInfo{},
                            [&](const tbb::blocked_range<uint32_t>& br, BinInfo acc) {
                              acc.add(one(br.begin(), br.end()));
                              return acc;
                            },
                            [](BinInfo x, const BinInfo& y) {
                              x.add(y);
                              return x;
                            })
                      : one(b, e);
    return boundsOf(all);
  }

  // Splits at forced[0, forcedCount) (ascending) come first, in the middle one first: the
  // glossy tree's lobe classes (buildInto).
  NodeRef build(uint32_t b, uint32_t e, const CoordBounds& cb, const uint32_t* forced = nullptr, int forcedCount = 0) {
    if (e - b == 1) return leafRef(int32_t(b));
    CoordBounds lb, rb;
    uint32_t m;
    int lo = 0, hi = forcedCount;  // the forced splits inside (b, e)
    while (lo < hi && forced[lo] <= b) ++lo;
    while (hi > lo && forced[hi - 1] >= e) --hi;
    int mid = (lo + hi) / 2;
    if (lo < hi) {
      m = forced[mid];
      lb = scan(b, m);
      rb = scan(m, e);
    } else {
      m = split(b, e, cb, lb, rb);
    }
    NodeRef l, r;
    const uint32_t* lf = forced + lo;
    const uint32_t* rf = forced + mid + 1;
    int ln = lo < hi ? mid - lo : 0, rn = lo < hi ? hi - mid - 1 : 0;
    if (e - b > kParallelRange)
      tbb::parallel_invoke([&] { l = build(b, m, lb, lf, ln); }, [&] { r = build(m, e, rb, rf, rn); });
    else {
      l = build(b, m, lb, lf, ln);
      r = build(m, e, rb, rf, rn);
    }
    int32_t k = int32_t(m - 1);
    LightTreeView view;
    view.kind = kind;
    if constexpr (std::is_same_v<V, GlossyVpl>) {
      view.glossy = lights.data();
    } else {
      view.lights = lights.data();
    }
    view.nodes = nodes.data();
    Cluster cl = clusterOf(view, l), cr = clusterOf(view, r);
    LightTreeNode& n = nodes[size_t(k)];
    n.box = cl.box;
    n.box.expand(cr.box);
    n.cone = kind == LightKind::Omni ? DirectionCone::sphere() : coneUnion(cl.cone, cr.cone);
    n.intensity = cl.intensity + cr.intensity;
    // Walter 2005 sec. 4: keep a child's representative with probability proportional to
    // its intensity, so each light represents the node with probability I_j / I_node.
    Pcg32 rng = makeRng(seed, uint64_t(kind), uint64_t(k));
    n.rep = rng.next() * n.intensity < cl.intensity ? cl.rep : cr.rep;
    // The shading representative, by the same rule from the children's shading
    // representatives with draws of its own: independent of rep, hence of the cut.
    n.shadingRep = rng.next() * n.intensity < cl.intensity ? cl.shadingRep : cr.shadingRep;
    n.child[0] = l;
    n.child[1] = r;
    n.exponent = std::min(cl.exponent, cr.exponent);
    return k;
  }
};

int depthOf(const std::vector<LightTreeNode>& nodes, NodeRef r) {
  if (isLeaf(r)) return 0;
  return 1 + std::max(depthOf(nodes, nodes[size_t(r)].child[0]), depthOf(nodes, nodes[size_t(r)].child[1]));
}

template <typename V>
void buildInto(std::vector<V>& lights, LightKind kind, uint64_t seed, std::vector<LightTreeNode>& nodes,
               NodeRef& root) {
  lights.erase(std::remove_if(lights.begin(), lights.end(), [](const V& v) { return !(lightIntensity(v) > 0.f); }),
               lights.end());
  uint32_t n = uint32_t(lights.size());
  if (n == 0) return;
  nodes.resize(n - 1);
  Bounds3f all;
  for (const V& v : lights) all.expand(kind == LightKind::Directional ? v.n : v.p);
  Builder<V> b{kind, lights, nodes, seed, lengthSquared(all.extent())};
  // The glossy tree keeps its lobe classes apart below its top nodes (vpl.h, glossyLobeClass),
  // each class in the order the lights came (a tree of one class is the same as without).
  uint32_t forced[kGlossyLobeClasses];
  int forcedCount = 0;
  if constexpr (std::is_same_v<V, GlossyVpl>) {
    std::stable_sort(lights.begin(), lights.end(), [](const GlossyVpl& x, const GlossyVpl& y) {
      return glossyLobeClass(x) < glossyLobeClass(y);
    });
    for (uint32_t i = 1; i < n; ++i)
      if (glossyLobeClass(lights[i]) != glossyLobeClass(lights[i - 1])) forced[forcedCount++] = i;
  }
  root = b.build(0, n, b.scan(0, n), forced, forcedCount);
}

}  // namespace

LightTree LightTree::build(std::vector<Vpl> lights, LightKind kind, uint64_t seed) {
  auto t0 = std::chrono::steady_clock::now();
  LightTree tree;
  tree.m_kind = kind;
  buildInto(lights, kind, seed, tree.m_nodes, tree.m_root);
  tree.m_lights = std::move(lights);
  tree.finishStats(t0);
  return tree;
}

LightTree LightTree::build(std::vector<GlossyVpl> lights, uint64_t seed) {
  auto t0 = std::chrono::steady_clock::now();
  LightTree tree;
  tree.m_kind = LightKind::Glossy;
  buildInto(lights, LightKind::Glossy, seed, tree.m_nodes, tree.m_root);
  tree.m_glossy = std::move(lights);
  tree.finishStats(t0);
  return tree;
}

void LightTree::finishStats(std::chrono::steady_clock::time_point t0) {
  size_t n = lightCount();
  m_stats.lights = n;
  m_stats.nodes = m_nodes.size();
  m_stats.depth = n > 1 ? depthOf(m_nodes, m_root) : 0;
  m_stats.bytes = m_lights.size() * sizeof(Vpl) + m_glossy.size() * sizeof(GlossyVpl) +
                  m_nodes.size() * sizeof(LightTreeNode);
  m_stats.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

LightTrees buildLightTrees(VplSet&& set, uint64_t seed) {
  LightTrees t;
  for (int k = 0; k < 3; ++k) {
    t.tree[k] = LightTree::build(std::move(set.lights[k]), LightKind(k), seed);
    set.lights[k] = {};
  }
  t.tree[int(LightKind::Glossy)] = LightTree::build(std::move(set.glossy), seed);
  set.glossy = {};
  const BsdfParams* params = set.params;
  if (!set.ownParams.empty()) {
    t.params = std::move(set.ownParams);
    params = t.params.data();
  }
  for (int k = 0; k < kLightKinds; ++k) {
    t.view[k] = t.tree[k].view();
    t.view[k].params = params;
  }
  return t;
}

size_t LightTrees::bytes() const {
  size_t b = 0;
  for (const LightTree& x : tree) b += x.stats().bytes;
  return b + params.size() * sizeof(BsdfParams);
}

LightTreeView LightTree::view() const {
  LightTreeView v;
  v.kind = m_kind;
  v.lights = m_lights.empty() ? nullptr : m_lights.data();
  v.glossy = m_glossy.empty() ? nullptr : m_glossy.data();
  v.nodes = m_nodes.data();
  v.lightCount = int32_t(lightCount());
  v.root = m_root;
  return v;
}

}  // namespace plc
