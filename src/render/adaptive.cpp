#include "render/adaptive.h"

#include <algorithm>
#include <cmath>

namespace plc {

// A camera sample's cost beyond its rays (surface points, BSDFs, the direct light's
// sampling), in rays: 1, 4 and 16 gave the same variance at equal time on the Bitterli
// staircase and classroom within their noise.
constexpr double kShadingCost = 4.0;

namespace {

double positive(float v) { return std::isfinite(v) && v > 0.f ? double(v) : 0.0; }

// Per pixel, the 3x3 means of the pilot's variances (sigma: their square root) and
// luminances (mean), a sample's cost (its rays and kShadingCost); e, 1% of the mean luminance.
struct Smoothed {
  std::vector<double> sigma, cost, mean;
  double e = 1.0;
};

Smoothed smoothed(const std::vector<PilotPixel>& pilot, int width, int height) {
  const size_t count = size_t(width) * size_t(height);
  Smoothed s{std::vector<double>(count), std::vector<double>(count), std::vector<double>(count)};
  double meanSum = 0.0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double v = 0.0, m = 0.0;
      int k = 0;
      for (int yy = std::max(0, y - 1); yy <= std::min(height - 1, y + 1); ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(width - 1, x + 1); ++xx) {
          const PilotPixel& q = pilot[size_t(yy) * size_t(width) + size_t(xx)];
          v += positive(q.variance);
          m += positive(q.luminance);
          ++k;
        }
      size_t i = size_t(y) * size_t(width) + size_t(x);
      s.sigma[i] = std::sqrt(v / double(k));
      s.mean[i] = m / double(k);
      meanSum += s.mean[i];
      s.cost[i] = kShadingCost + positive(pilot[i].raysPerSample);
    }
  s.e = meanSum > 0.0 ? 0.01 * meanSum / double(count) : 1.0;
  return s;
}

}  // namespace

std::vector<uint16_t> allocateSamples(const std::vector<PilotPixel>& pilot, int width, int height,
                                      const SampleAllocation& a) {
  const size_t count = size_t(width) * size_t(height);
  const int lo = std::max(1, std::min(a.minSpp, a.spp)), hi = std::max(a.spp, a.maxSpp);
  std::vector<uint16_t> out(count, uint16_t(std::clamp(a.spp, lo, hi)));
  if (pilot.size() != count || count == 0) return out;
  // sigma: the 3x3 mean variance's square root times sqrt(w), w from the 3x3 mean luminance.
  Smoothed sm = smoothed(pilot, width, height);
  std::vector<double>& sigma = sm.sigma;
  const std::vector<double>& cost = sm.cost;
  const std::vector<double>& mean = sm.mean;
  const double e = sm.e;
  double costSum = 0.0, weightSum = 0.0;
  for (size_t i = 0; i < count; ++i) {
    if (a.brightness != 0.f) sigma[i] *= std::pow(mean[i] + e, -0.5 * double(a.brightness));
    costSum += cost[i];
    weightSum += sigma[i] * std::sqrt(cost[i]);
  }
  if (!(weightSum > 0.0) || !std::isfinite(weightSum)) return out;
  // n_p = clamp(lambda s_p / sqrt(c_p), lo, hi), lambda such that sum_p n_p c_p = spp sum_p c_p
  // (bisection: the sum grows with lambda).
  const double budget = double(a.spp) * costSum;
  auto spent = [&](double lambda) {
    double s = 0.0;
    for (size_t i = 0; i < count; ++i) s += std::clamp(lambda * sigma[i] / std::sqrt(cost[i]), double(lo), double(hi)) * cost[i];
    return s;
  };
  double l0 = 0.0, l1 = budget / weightSum;  // unclamped, l1 spends the budget exactly
  while (spent(l1) < budget && l1 < 1e30) l1 *= 2.0;
  for (int it = 0; it < 60; ++it) {
    double m = 0.5 * (l0 + l1);
    (spent(m) < budget ? l0 : l1) = m;
  }
  for (size_t i = 0; i < count; ++i) {
    double n = std::clamp(l1 * sigma[i] / std::sqrt(cost[i]), double(lo), double(hi));
    out[i] = uint16_t(std::clamp(int(std::lround(n)), lo, hi));
  }
  return out;
}

SppChoice chooseSpp(const std::vector<PilotPixel>& pilot, const std::vector<CutPilot>& first,
                    const std::vector<CutPilot>& second, const std::vector<uint16_t>& counts0, int k0, int width, int height, float brightness,
                    double fixedCost, int lo, int hi) {
  const size_t count = size_t(width) * size_t(height);
  lo = std::max(1, lo);
  hi = std::max(lo, hi);
  SppChoice c;
  c.spp = std::clamp(k0, lo, hi);
  if (pilot.size() != count || first.size() != count || second.size() != count || counts0.size() != count ||
      count == 0 || k0 < 1)
    return c;
  const Smoothed sm = smoothed(pilot, width, height);
  double vc = 0.0, s = 0.0, a = std::max(0.0, fixedCost), cs = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const PilotPixel& q = pilot[i];
    const double w = brightness != 0.f ? std::pow(sm.mean[i] + sm.e, -double(brightness)) : 1.0;
    const double u = double(std::max<uint16_t>(counts0[i], 1)) / double(k0);
    double d = double(first[i].luminance) - double(second[i].luminance);
    if (std::isfinite(d)) vc += w * 0.5 * d * d;
    s += w * positive(q.variance) / u;
    a += positive(first[i].rays);
    cs += u * sm.cost[i];
  }
  c.cutVariance = vc;
  c.sampleVariance = s;
  c.fixedCost = a;
  c.sampleCost = cs;
  if (!(s > 0.0) || !std::isfinite(s)) {
    c.spp = lo;
  } else if (!(vc > 0.0) || !std::isfinite(vc) || !(cs > 0.0)) {
    c.spp = hi;
  } else {
    const double k = std::sqrt(s * a / (vc * cs));
    c.spp = std::isfinite(k) ? int(std::lround(std::clamp(k, double(lo), double(hi)))) : hi;
  }
  return c;
}

}  // namespace plc
