#pragma once
// Clamping relaxation (Davidovic et al. 2012): iteration i (1-based) clamps the geometry
// term at b_i = b_1 * i^alpha. Any alpha in (0, 1) is consistent: the clamping bias falls
// with b_i while the variance of the running average still falls (per-iteration variance
// grows sub-linearly). alpha = 0 keeps b_1 forever and converges to a biased image; alpha >= 1
// lets the variance grow as fast as the average can shrink it.
#include <cmath>

#include "core/platform.h"

namespace plc {

struct ClampSchedule {
  float b1 = 1.f;
  float alpha = 2.f / 3.f;

  // Bound for 1-based iteration i.
  PLC_HOST_DEVICE float bound(int iteration) const {
    return alpha == 0.f ? b1 : b1 * powf(float(iteration < 1 ? 1 : iteration), alpha);
  }
};

}  // namespace plc
