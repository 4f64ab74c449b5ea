#pragma once
// One integrator's pass: what the progressive driver calls once per pass/iteration.
#include <cstdint>
#include <string>

#include "image/image.h"

namespace plc {

struct PassResult {
  Image image;
  uint64_t rays = 0;
  uint64_t nonFinite = 0;  // samples dropped because they were NaN or infinite
};

class PassRenderer {
 public:
  virtual ~PassRenderer() = default;
  // Renders pass `index` (0-based); independent of every other pass.
  virtual PassResult renderPass(int index) = 0;
  virtual std::string name() const = 0;
};

}  // namespace plc
