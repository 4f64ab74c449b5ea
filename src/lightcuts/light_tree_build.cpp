// Top-down binned light-tree build (12 bins per axis, pbrt-v4 style), with Walter 2005's
// cluster metric as the split cost: intensity * (diagonal^2 + c^2 * spread-of-normals^2).
// O(n log n), parallel over subtrees. Internal nodes are indexed by the gap between the two
// leaf ranges they split, so the layout is the same for any thread count.
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>

#include "core/rng.h"
#include "lightcuts/light_tree_builder.h"

namespace plc {
namespace {

constexpr int kBins = 12;
constexpr uint32_t kParallelRange = 4096;

struct BinInfo {
  Bounds3f box, normals;
  double intensity = 0;
  uint32_t count = 0;
  void add(const BinInfo& o) {
    box.expand(o.box);
    normals.expand(o.normals);
    intensity += o.intensity;
    count += o.count;
  }
};

struct Builder {
  LightKind kind;
  const std::vector<Vpl>& lights;
  std::vector<uint32_t>& order;
  std::vector<LightTreeNode>& nodes;
  uint64_t seed;
  float orientWeight;  // c^2 of Walter's metric: the root box diagonal squared

  Vec3f key(uint32_t i) const { return kind == LightKind::Directional ? lights[i].n : lights[i].p; }
  // Split coordinates: position axes, and for oriented lights also the normal's axes, so
  // that lights at one place facing apart (two sides of a wall) land in different subtrees.
  int splitAxes() const { return kind == LightKind::Oriented ? 6 : 3; }
  float coord(uint32_t i, int axis) const { return axis < 3 ? key(i)[axis] : lights[i].n[axis - 3]; }

  double metric(const BinInfo& b) const {
    if (b.count == 0) return 0;
    Vec3f e = b.box.extent();
    double m = double(lengthSquared(e));
    if (kind == LightKind::Oriented) m += double(orientWeight) * 0.25 * double(lengthSquared(b.normals.extent()));
    return b.intensity * m;
  }

  // Partitions order[b, e) and returns the split position m, b < m < e.
  uint32_t split(uint32_t b, uint32_t e) {
    float cmin[6], cmax[6];
    for (int a = 0; a < 6; ++a) {
      cmin[a] = kInfinity;
      cmax[a] = -kInfinity;
    }
    for (uint32_t i = b; i < e; ++i)
      for (int a = 0; a < splitAxes(); ++a) {
        float c = coord(order[i], a);
        cmin[a] = std::min(cmin[a], c);
        cmax[a] = std::max(cmax[a], c);
      }
    double bestCost = 1e300;
    int bestAxis = -1, bestBin = 0;
    for (int axis = 0; axis < splitAxes(); ++axis) {
      float lo = cmin[axis], ext = cmax[axis] - cmin[axis];
      if (!(ext > 0.f)) continue;
      BinInfo bins[kBins];
      float scale = kBins / ext;
      for (uint32_t i = b; i < e; ++i) {
        const Vpl& v = lights[order[i]];
        int bi = std::min(kBins - 1, int((coord(order[i], axis) - lo) * scale));
        bins[bi].box.expand(key(order[i]));
        bins[bi].normals.expand(v.n);
        bins[bi].intensity += lightIntensity(v);
        bins[bi].count++;
      }
      BinInfo right[kBins];
      right[kBins - 1] = bins[kBins - 1];
      for (int i = kBins - 2; i >= 0; --i) {
        right[i] = right[i + 1];
        right[i].add(bins[i]);
      }
      BinInfo left;
      for (int i = 0; i < kBins - 1; ++i) {
        left.add(bins[i]);
        if (left.count == 0 || right[i + 1].count == 0) continue;
        double cost = metric(left) + metric(right[i + 1]);
        if (cost < bestCost) {
          bestCost = cost;
          bestAxis = axis;
          bestBin = i;
        }
      }
    }
    uint32_t m = b + (e - b) / 2;
    if (bestAxis >= 0) {
      float lo = cmin[bestAxis], scale = kBins / (cmax[bestAxis] - cmin[bestAxis]);
      auto* mid = std::partition(order.data() + b, order.data() + e, [&](uint32_t i) {
        return std::min(kBins - 1, int((coord(i, bestAxis) - lo) * scale)) <= bestBin;
      });
      m = uint32_t(mid - order.data());
    }
    if (m <= b || m >= e) m = b + (e - b) / 2;  // all keys equal: any split is as good
    return m;
  }

  Cluster clusterAt(NodeRef r) const {
    Cluster c;
    if (isLeaf(r)) {
      const Vpl& v = lights[order[uint32_t(leafLight(r))]];
      c.box.lo = c.box.hi = key(order[uint32_t(leafLight(r))]);
      c.cone = DirectionCone{v.n, 1.f};
      c.intensity = lightIntensity(v);
      c.rep = leafLight(r);
    } else {
      const LightTreeNode& n = nodes[size_t(r)];
      c = Cluster{n.box, n.cone, n.intensity, n.rep};
    }
    return c;
  }

  NodeRef build(uint32_t b, uint32_t e) {
    if (e - b == 1) return leafRef(int32_t(b));
    uint32_t m = split(b, e);
    NodeRef l, r;
    if (e - b > kParallelRange)
      tbb::parallel_invoke([&] { l = build(b, m); }, [&] { r = build(m, e); });
    else {
      l = build(b, m);
      r = build(m, e);
    }
    int32_t k = int32_t(m - 1);
    Cluster cl = clusterAt(l), cr = clusterAt(r);
    LightTreeNode& n = nodes[size_t(k)];
    n.box = cl.box;
    n.box.expand(cr.box);
    n.cone = kind == LightKind::Omni ? DirectionCone::sphere() : coneUnion(cl.cone, cr.cone);
    n.intensity = cl.intensity + cr.intensity;
    // Walter 2005 sec. 4: keep a child's representative with probability proportional to
    // its intensity, so each light represents the node with probability I_j / I_node.
    Pcg32 rng = makeRng(seed, uint64_t(kind), uint64_t(k));
    float pl = cl.intensity / (cl.intensity + cr.intensity);
    n.rep = rng.next() < pl ? cl.rep : cr.rep;
    n.child[0] = l;
    n.child[1] = r;
    return k;
  }
};

int depthOf(const std::vector<LightTreeNode>& nodes, NodeRef r) {
  if (isLeaf(r)) return 0;
  return 1 + std::max(depthOf(nodes, nodes[size_t(r)].child[0]), depthOf(nodes, nodes[size_t(r)].child[1]));
}

}  // namespace

LightTree LightTree::build(std::vector<Vpl> lights, LightKind kind, uint64_t seed) {
  auto t0 = std::chrono::steady_clock::now();
  LightTree tree;
  tree.m_kind = kind;
  lights.erase(std::remove_if(lights.begin(), lights.end(), [](const Vpl& v) { return !(lightIntensity(v) > 0.f); }),
               lights.end());
  uint32_t n = uint32_t(lights.size());
  if (n > 0) {
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    tree.m_nodes.resize(n - 1);
    Bounds3f all;
    for (const Vpl& v : lights) all.expand(kind == LightKind::Directional ? v.n : v.p);
    Builder b{kind, lights, order, tree.m_nodes, seed, lengthSquared(all.extent())};
    tree.m_root = b.build(0, n);
    tree.m_lights.resize(n);
    for (uint32_t i = 0; i < n; ++i) tree.m_lights[i] = lights[order[i]];
  }
  tree.m_stats.lights = n;
  tree.m_stats.nodes = tree.m_nodes.size();
  tree.m_stats.depth = n > 1 ? depthOf(tree.m_nodes, tree.m_root) : 0;
  tree.m_stats.bytes = tree.m_lights.size() * sizeof(Vpl) + tree.m_nodes.size() * sizeof(LightTreeNode);
  tree.m_stats.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return tree;
}

LightTreeView LightTree::view() const {
  LightTreeView v;
  v.kind = m_kind;
  v.lights = m_lights.data();
  v.nodes = m_nodes.data();
  v.lightCount = int32_t(m_lights.size());
  v.root = m_root;
  return v;
}

}  // namespace plc
