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

// What a pixel's camera samples cannot average, in one iteration (autoSpp): its share of the
// pixel's estimate (luminance) from its cut or cuts and from what its emission samples see,
// and the rays those took.
struct CutPilot {
  float luminance = 0.f;
  float rays = 0.f;
};

// A pixel's compensation in the pilot (with the compensation rays chosen too, autoSpp), per
// camera sample: the variance of one compensation ray at its shading point, (c_1 - c_2)^2 / 2
// from its first two rays' luminances (times the sample's throughput); the covariance of the
// first ray, which shares the direct light's BSDF ray, with the rest of the sample's light L_o,
// from (L_o - the pixel's mean L_o)(c_1 - c_2) over n - 1 (c_2 is independent of L_o, with
// c_1's mean); and the rays one more
// compensation ray takes (its own and its path's). At Kc rays a sample's variance is
// Var(L_o) + (variance + 2 covariance) / Kc.
struct CompPilot {
  float variance = 0.f;
  float covariance = 0.f;
  float rays = 0.f;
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

// The mean camera samples per pixel per iteration (--spp where neither the command line nor
// the scene gives it), chosen from two iterations of k0 samples: the pilot (iteration 0, with
// its cut parts `first`) and the next (its cut parts `second`). Per pixel, an
// iteration's variance is V_c + s^2 / n: the cut's (the VPL set and the cut change every
// iteration, whatever the samples), estimated as (c_0 - c_1)^2 / 2 from the two cut parts'
// luminances, and the samples' own, s^2 from the pilot. With n_p = K u_p (u_p the
// allocation's shape at k0, counts0 / k0), an iteration costs A + K C: A the VPLs and trees
// (fixedCost) and the first cut parts' rays, C the samples' rays and shading (as
// allocateSamples counts them) at K = 1. Summed
// over pixels with the allocation's weights (brightness), variance times cost, (V_c + S / K)
// (A + K C), the image's error at equal time, is least at K = sqrt(S A / (V_c C)), rounded
// and clamped to [lo, hi] (hi where no cut varies, lo where no sample does).
// Whether the mean count can be chosen (chooseSpp): with adaptive samples, at least 2 of them
// in the first two iterations, and a cut at some of them but not at all.
inline bool sppCanBeChosen(bool adaptive, int spp, int cutSamples) {
  return adaptive && spp >= 2 && cutSamples > 0 && cutSamples < spp;
}

// With `comp` (one CompPilot per pixel, from the pilot at kp compensation rays per sample),
// the compensation rays Kc are chosen with K: summed over pixels as S is, with v_c the
// CompPilot variance plus twice its covariance, the samples' variance is then S - V / kp +
// V / Kc (S - V / kp held at 0 or more where V > 0; the whole at 0 or more) and their cost
// C + (Kc - kp) R, R the CompPilot rays scaled by the sample's cost per ray (its shading); (K,
// Kc) is the pair of least variance times cost, Kc in [lo, hi], K as above for each, the fewer
// rays at a tie.
struct CompChoiceInput {
  const std::vector<CompPilot>* pixels = nullptr;
  int kp = 2;
  int lo = 1, hi = 8;
};

struct SppChoice {
  int spp = 0;
  int compensationSamples = 0;                 // Kc where chosen (CompChoiceInput), else 0
  double cutVariance = 0, sampleVariance = 0;  // V_c and S, weighted sums over pixels
  double fixedCost = 0, sampleCost = 0;        // A and C, in rays
};
SppChoice chooseSpp(const std::vector<PilotPixel>& pilot, const std::vector<CutPilot>& first,
                    const std::vector<CutPilot>& second, const std::vector<uint16_t>& counts0, int k0, int width, int height, float brightness,
                    double fixedCost, int lo, int hi, const CompChoiceInput& comp = CompChoiceInput{});

// The pilot's per-pixel variances and rays per sample as they are at kc compensation rays a
// sample instead of the pilot's kp (the model above), for the allocation at the chosen pair.
void applyCompensationChoice(std::vector<PilotPixel>& pilot, const std::vector<CompPilot>& comp, int kp, int kc);

}  // namespace plc
