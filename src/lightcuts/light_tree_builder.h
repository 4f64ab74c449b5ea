#pragma once
// Building a light tree on the host: flat arrays that the kernels read through a
// LightTreeView.
#include <cstddef>
#include <vector>

#include "lightcuts/light_tree.h"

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

  LightTreeView view() const;
  LightKind kind() const { return m_kind; }
  const std::vector<Vpl>& lights() const { return m_lights; }
  const std::vector<LightTreeNode>& nodes() const { return m_nodes; }
  NodeRef root() const { return m_root; }
  const LightTreeStats& stats() const { return m_stats; }

 private:
  LightKind m_kind = LightKind::Omni;
  std::vector<Vpl> m_lights;
  std::vector<LightTreeNode> m_nodes;
  NodeRef m_root = 0;
  LightTreeStats m_stats;
};

}  // namespace plc
