#pragma once
// Building a light tree on the host: flat arrays that the kernels read through a
// LightTreeView.
#include <chrono>
#include <cstddef>
#include <vector>

#include "lightcuts/light_tree.h"
#include "vpl/vpl_set.h"

namespace plc {

struct LightTreeStats {
  size_t lights = 0, nodes = 0, bytes = 0;
  int depth = 0;
  double buildSeconds = 0;
};

class LightTree {
 public:
  // Builds over `lights` (reordered into leaf order; lights of zero power are dropped).
  // The representatives are drawn from `seed`: a fresh seed gives a fresh tree.
  static LightTree build(std::vector<Vpl> lights, LightKind kind, uint64_t seed);
  // The glossy tree.
  static LightTree build(std::vector<GlossyVpl> lights, uint64_t seed);

  LightTreeView view() const;
  LightKind kind() const { return m_kind; }
  const std::vector<Vpl>& lights() const { return m_lights; }  // omni, oriented, directional
  const std::vector<GlossyVpl>& glossy() const { return m_glossy; }
  size_t lightCount() const { return m_lights.size() + m_glossy.size(); }
  const std::vector<LightTreeNode>& nodes() const { return m_nodes; }
  NodeRef root() const { return m_root; }
  const LightTreeStats& stats() const { return m_stats; }

 private:
  LightKind m_kind = LightKind::Omni;
  void finishStats(std::chrono::steady_clock::time_point t0);

  std::vector<Vpl> m_lights;
  std::vector<GlossyVpl> m_glossy;
  std::vector<LightTreeNode> m_nodes;
  NodeRef m_root = 0;
  LightTreeStats m_stats;
};

// One tree per kind over one iteration's VPLs (the set is consumed), with their views.
struct LightTrees {
  LightTree tree[kLightKinds];
  LightTreeView view[kLightKinds];  // into tree[]: valid after a move, not after a copy
  std::vector<BsdfParams> params;   // the VPL set's own materials (VplSet::ownParams), if any
  LightTrees() = default;
  LightTrees(LightTrees&&) = default;
  LightTrees& operator=(LightTrees&&) = default;
  LightTrees(const LightTrees&) = delete;
  size_t bytes() const;
};
LightTrees buildLightTrees(VplSet&& set, uint64_t seed);

}  // namespace plc
