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

// A pixel's compensation variance that Kc divides (CompPilot: its variance plus twice its
// covariance; non-finite parts count as 0), and one more compensation ray's cost: its rays at
// the sample's cost per ray (its shading), kShadingCost + raysPerSample over raysPerSample.
double compVariance(const CompPilot& p) {
  const double v = positive(p.variance), cov = std::isfinite(p.covariance) ? double(p.covariance) : 0.0;
  return v + 2.0 * cov;
}

double compCost(const PilotPixel& q, const CompPilot& p) {
  const double rays = positive(q.raysPerSample);
  return positive(p.rays) * (rays > 0.0 ? (kShadingCost + rays) / rays : 1.0);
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
                    double fixedCost, int lo, int hi, const CompChoiceInput& comp) {
  const size_t count = size_t(width) * size_t(height);
  lo = std::max(1, lo);
  hi = std::max(lo, hi);
  SppChoice c;
  c.spp = std::clamp(k0, lo, hi);
  const bool chooseComp = comp.pixels && comp.pixels->size() == count && comp.kp >= 1;
  const int compLo = std::max(1, comp.lo), compHi = std::max(compLo, comp.hi);
  if (chooseComp) c.compensationSamples = std::clamp(comp.kp, compLo, compHi);
  if (pilot.size() != count || first.size() != count || second.size() != count || counts0.size() != count ||
      count == 0 || k0 < 1)
    return c;
  const Smoothed sm = smoothed(pilot, width, height);
  double vc = 0.0, s = 0.0, a = std::max(0.0, fixedCost), cs = 0.0, sc = 0.0, cc = 0.0;
  for (size_t i = 0; i < count; ++i) {
    const PilotPixel& q = pilot[i];
    const double w = brightness != 0.f ? std::pow(sm.mean[i] + sm.e, -double(brightness)) : 1.0;
    const double u = double(std::max<uint16_t>(counts0[i], 1)) / double(k0);
    double d = double(first[i].luminance) - double(second[i].luminance);
    if (std::isfinite(d)) vc += w * 0.5 * d * d;
    s += w * positive(q.variance) / u;
    a += positive(first[i].rays);
    cs += u * sm.cost[i];
    if (chooseComp) {
      const CompPilot& p = (*comp.pixels)[i];
      sc += w * compVariance(p) / u;
      cc += u * compCost(q, p);
    }
  }
  c.cutVariance = vc;
  c.sampleVariance = s;
  c.fixedCost = a;
  c.sampleCost = cs;
  // K for a sample variance S and cost C, and the variance times cost there.
  auto best = [&](double S, double C, double& objective) {
    int k;
    if (!(S > 0.0) || !std::isfinite(S)) {
      k = lo;
    } else if (!(vc > 0.0) || !std::isfinite(vc) || !(C > 0.0)) {
      k = hi;
    } else {
      const double kk = std::sqrt(S * a / (vc * C));
      k = std::isfinite(kk) ? int(std::lround(std::clamp(kk, double(lo), double(hi)))) : hi;
    }
    objective = (vc + S / double(k)) * (a + double(k) * C);
    return k;
  };
  double objective = 0.0;
  c.spp = best(s, cs, objective);
  if (!chooseComp || !std::isfinite(sc) || !std::isfinite(cc)) return c;
  // The samples' variance and cost at Kc compensation rays (above); the least objective wins,
  // the fewer rays at a tie.
  double rest = s - sc / double(comp.kp);
  if (sc > 0.0) rest = std::max(0.0, rest);
  double least = 0.0;
  for (int kc = compLo; kc <= compHi; ++kc) {
    const double S = std::max(0.0, rest + sc / double(kc)), C = std::max(0.0, cs + double(kc - comp.kp) * cc);
    double f = 0.0;
    const int k = best(S, C, f);
    if (kc == compLo || f < least) {
      least = f;
      c.spp = k;
      c.compensationSamples = kc;
      c.sampleVariance = S;
      c.sampleCost = C;
    }
  }
  return c;
}

void applyCompensationChoice(std::vector<PilotPixel>& pilot, const std::vector<CompPilot>& comp, int kp, int kc) {
  if (comp.size() != pilot.size() || kp < 1 || kc < 1) return;
  for (size_t i = 0; i < pilot.size(); ++i) {
    PilotPixel& q = pilot[i];
    const double v = double(q.variance) + compVariance(comp[i]) * (1.0 / double(kc) - 1.0 / double(kp));
    // The allocation's cost of a sample is kShadingCost + raysPerSample, as chooseSpp's C.
    const double r = positive(q.raysPerSample) + double(kc - kp) * compCost(q, comp[i]);
    if (std::isfinite(v)) q.variance = float(std::max(0.0, v));
    if (std::isfinite(r)) q.raysPerSample = float(std::max(0.0, r));
  }
}

}  // namespace plc
