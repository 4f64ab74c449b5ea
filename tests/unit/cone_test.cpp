// Direction cones as the light tree stores them: octahedral axes and packed cones that still
// contain every direction of the cone they were packed from.
#include <gtest/gtest.h>

#include <cmath>

#include "core/cone.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/sampling.h"

namespace plc {
namespace {

TEST(Cone, OctahedralRoundTripIsWithin1e4Radians) {
  Pcg32 rng = makeRng(5, 5);
  float worst = 0.f;
  for (int i = 0; i < 200000; ++i) {
    Vec3f v = sampleUniformSphere(rng.next(), rng.next());
    worst = std::max(worst, angleBetween(v, decodeOctahedral(encodeOctahedral(v))));
  }
  // The axes and the octahedron's folds, where rounding is least kind.
  for (Vec3f v : {Vec3f{1, 0, 0}, Vec3f{-1, 0, 0}, Vec3f{0, 1, 0}, Vec3f{0, -1, 0}, Vec3f{0, 0, 1}, Vec3f{0, 0, -1},
                  normalize(Vec3f{1, 1, -1e-7f}), normalize(Vec3f{-1, 1, 1e-7f})})
    worst = std::max(worst, angleBetween(v, decodeOctahedral(encodeOctahedral(v))));
  RecordProperty("worst_radians", std::to_string(worst));
  EXPECT_LT(worst, 1e-4f);
  EXPECT_GT(worst, 0.f);  // it is a quantization
}

}  // namespace
}  // namespace plc
