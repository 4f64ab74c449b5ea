#pragma once
// The light tree (Walter 2005 sec. 4): a binary tree over one kind of VPL. Internal nodes
// hold a bounding box, a cone of normals (oriented), directions (directional) or lobe axes
// (glossy, with the smallest lobe exponent in a parallel array), the
// summed intensity, and a representative light picked at random in proportion to
// intensity, and a second one drawn independently. Flat arrays of PODs, read as they are
// by CPU and GPU kernels.
#include <cstdint>

#include "core/bbox.h"
#include "core/cone.h"
#include "material/bsdf.h"
#include "vpl/vpl.h"

namespace plc {

// A child reference: >= 0 an internal node, < 0 the leaf holding light ~ref.
using NodeRef = int32_t;
PLC_HOST_DEVICE PLC_INLINE bool isLeaf(NodeRef r) { return r < 0; }
PLC_HOST_DEVICE PLC_INLINE int32_t leafLight(NodeRef r) { return ~r; }
PLC_HOST_DEVICE PLC_INLINE NodeRef leafRef(int32_t light) { return ~light; }

struct alignas(64) LightTreeNode {  // one cache line
  Bounds3f box;         // positions; for directional lights the direction vectors
  DirectionCone cone;   // normals (oriented), directions (directional), lobe axes (glossy), the sphere (omni)
  float intensity;      // sum over the lights of maxComponent(power)
  int32_t rep;          // representative light: chooses the cut
  int32_t shadingRep;   // a second, independent one: shades the cut (lightcut.h)
  NodeRef child[2];
  float exponent;       // glossy: the smallest lobe exponent under the node; 0 otherwise
};
static_assert(sizeof(LightTreeNode) == 64, "a node is one cache line");

// What the kernels read.
struct LightTreeView {
  LightKind kind = LightKind::Omni;
  const Vpl* lights = nullptr;          // omni, oriented, directional
  const GlossyVpl* glossy = nullptr;    // glossy
  const LightTreeNode* nodes = nullptr;
  const BsdfParams* params = nullptr;   // glossy: the scene's materials (non-Phong lobes read them)
  int32_t lightCount = 0;
  NodeRef root = 0;
};

// The cluster a reference stands for (a leaf is a cluster of one light).
struct Cluster {
  Bounds3f box;
  DirectionCone cone;
  float intensity;
  int32_t rep, shadingRep;
  float exponent = 0.f;  // glossy: the smallest lobe exponent
};

PLC_HOST_DEVICE PLC_FORCEINLINE float lightIntensity(const LightTreeView& t, int32_t j) {
  return t.kind == LightKind::Glossy ? lightIntensity(t.glossy[j]) : lightIntensity(t.lights[j]);
}

PLC_HOST_DEVICE PLC_FORCEINLINE Cluster clusterOf(const LightTreeView& t, NodeRef r) {
  Cluster c;
  if (isLeaf(r) && t.kind == LightKind::Glossy) {
    const GlossyVpl& v = t.glossy[leafLight(r)];
    c.box.lo = c.box.hi = v.p;
    c.cone = DirectionCone{lightOrientation(v), 1.f};
    c.intensity = lightIntensity(v);
    c.rep = c.shadingRep = leafLight(r);
    c.exponent = v.exponent;
  } else if (isLeaf(r)) {
    const Vpl& v = t.lights[leafLight(r)];
    Vec3f key = t.kind == LightKind::Directional ? v.n : v.p;
    c.box.lo = key;
    c.box.hi = key;
    c.cone = DirectionCone{v.n, 1.f};
    c.intensity = lightIntensity(v);
    c.rep = c.shadingRep = leafLight(r);
  } else {
    const LightTreeNode& n = t.nodes[r];
    c.box = n.box;
    c.cone = n.cone;
    c.intensity = n.intensity;
    c.rep = n.rep;
    c.shadingRep = n.shadingRep;
    c.exponent = n.exponent;
  }
  return c;
}

}  // namespace plc
