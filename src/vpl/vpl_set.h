#pragma once
// One iteration's VPLs, by kind (host side).
#include <cstddef>
#include <vector>

#include "vpl/vpl.h"

namespace plc {

// Everything one iteration's VPLs take: built, used and freed whole.
struct VplSet {
  std::vector<Vpl> lights[kLightKinds];
  size_t indirect = 0;  // how many of the oriented VPLs are indirect
  size_t lightPaths = 0;

  std::vector<Vpl>& of(LightKind k) { return lights[int(k)]; }
  const std::vector<Vpl>& of(LightKind k) const { return lights[int(k)]; }
  size_t size() const { return lights[0].size() + lights[1].size() + lights[2].size(); }
  size_t bytes() const { return size() * sizeof(Vpl); }
};

}  // namespace plc
