#pragma once
// Adaptive camera samples: how many camera samples each pixel takes per iteration, from a
// pilot pass. A pixel's estimate is the mean of its n camera samples' own light (emission,
// sampled direct light, compensation, gather; the pixel's shared cut aside), whose variance
// is s^2 / n, s^2 the variance of one sample; a sample costs c (its rays). For a fixed cost
// sum_p n_p c_p, the sum over pixels of s_p^2 / n_p is least at n_p proportional to
// s_p / sqrt(c_p) (Neyman allocation). The counts are fixed for the whole render, before its
// first iteration, so every iteration stays independent of the others and unbiased.
#include <cstdint>
#include <vector>

namespace plc {

struct PilotPixel {
  float variance = 0.f;      // of one camera sample's luminance (n - 1 in the denominator)
  float raysPerSample = 0.f;  // the samples' own rays, per sample
};

struct SampleAllocation {
  int spp = 8;     // the mean: the cost of the uniform count, sum_p spp c_p, is kept
  int minSpp = 2;  // every pixel takes at least this many
  int maxSpp = 64;
};

// Per pixel (row-major), its camera samples per iteration. The pilot's variances are
// averaged over each pixel's 3x3 neighbourhood first (a pilot's own variance estimate from a
// few samples is noisy); a pixel's cost is its rays per sample, plus one for the shading.
// Where no pixel has any variance, every pixel takes spp.
std::vector<uint16_t> allocateSamples(const std::vector<PilotPixel>& pilot, int width, int height,
                                      const SampleAllocation& a);

}  // namespace plc
