#pragma once
// Adaptive camera samples: how many camera samples each pixel takes per iteration, from a
// pilot (LightcutsRenderer's first iteration). A pixel's estimate is the mean of its n camera samples' own light (emission,
// sampled direct light, compensation, gather; the pixel's shared cut aside), whose variance
// is s^2 / n, s^2 the variance of one sample; a sample costs c (its rays). For a fixed cost
// sum_p n_p c_p, the weighted sum over pixels of w_p s_p^2 / n_p is least at n_p proportional
// to s_p sqrt(w_p / c_p) (Neyman allocation). w_p = 1 / (m_p + e)^brightness, m_p the pixel's
// luminance: brightness 0 minimizes the image's mean squared error; 1 its error relative to
// the square root of the brightness, which is about how a tone-mapped (gamma 2.2) image shows
// noise and what Cycles' adaptive sampling measures; 2 its relative error. The counts are
// fixed before the iterations that use them, so each of those stays unbiased.
#include <cstdint>
#include <vector>

namespace plc {

struct PilotPixel {
  float variance = 0.f;      // of one camera sample's luminance (n - 1 in the denominator)
  float raysPerSample = 0.f;  // the samples' own rays, per sample
  float luminance = 0.f;      // the pixel's estimate in the pilot
};

struct SampleAllocation {
  int spp = 8;     // the mean: the cost of the uniform count, sum_p spp c_p, is kept
  int minSpp = 2;  // every pixel takes at least this many
  int maxSpp = 64;
  float brightness = 1.f;  // the weight's power (above)
};

// Per pixel (row-major), its camera samples per iteration. The pilot's variances and
// luminances are averaged over each pixel's 3x3 neighbourhood first (a pilot's own estimates
// from a few samples are noisy); e in the weight is 1% of the image's mean luminance; a
// pixel's cost is its rays per sample, plus 4 for the shading. Where no pixel has any
// variance, every pixel takes spp.
std::vector<uint16_t> allocateSamples(const std::vector<PilotPixel>& pilot, int width, int height,
                                      const SampleAllocation& a);

}  // namespace plc
