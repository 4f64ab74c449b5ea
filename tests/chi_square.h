#pragma once
// Chi-square test of a direction sampler against its pdf, over (cos theta, phi) cells of the
// whole sphere (Wenzel Jakob's approach in Mitsuba's test suite, with pooled small cells).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/math.h"
#include "core/rng.h"

namespace plc::test {

// Chi-square of observed against expected counts per cell, cells expected below 5 pooled
// into one (as usual for chi-square); dof = cells - 1.
inline double chiSquareOfCounts(const std::vector<double>& observed, const std::vector<double>& expected, int* dof) {
  double chi2 = 0, pooledObs = 0, pooledExp = 0;
  int cells = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (expected[i] < 5) {
      pooledObs += observed[i];
      pooledExp += expected[i];
      continue;
    }
    chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++cells;
  }
  if (pooledExp >= 5) {
    chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
    ++cells;
  }
  *dof = cells - 1;
  return chi2;
}

// Chi-square statistic of sampled directions against a pdf over (cos theta, phi) bins of
// the full sphere; the expected counts come from integrating the pdf numerically.
template <typename SampleFn, typename PdfFn>
inline double chiSquareSphere(SampleFn sample, PdfFn pdf, int n, int thetaBins, int phiBins, int* dof) {
  std::vector<double> observed(size_t(thetaBins * phiBins), 0.0), expected(observed.size(), 0.0);
  Pcg32 rng = makeRng(7, 1);
  for (int i = 0; i < n; ++i) {
    Vec3f w;
    if (!sample(rng, w)) continue;
    float ct = clampf(w.z, -1.f, 1.f);
    float phi = atan2f(w.y, w.x);
    if (phi < 0) phi += 2 * kPi;
    int tb = std::min(thetaBins - 1, int((1.f - ct) * 0.5f * thetaBins));
    int pb = std::min(phiBins - 1, int(phi / (2 * kPi) * phiBins));
    observed[size_t(tb * phiBins + pb)] += 1;
  }
  const int sub = 16;
  for (int tb = 0; tb < thetaBins; ++tb)
    for (int pb = 0; pb < phiBins; ++pb) {
      double acc = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          double ct = 1.0 - 2.0 * (tb + (a + 0.5) / sub) / thetaBins;
          double phi = 2 * M_PI * (pb + (b + 0.5) / sub) / phiBins;
          double st = std::sqrt(std::max(0.0, 1 - ct * ct));
          acc += pdf(Vec3f{float(st * std::cos(phi)), float(st * std::sin(phi)), float(ct)});
        }
      // Each (cos theta, phi) cell has solid angle (2/thetaBins) * (2 pi/phiBins).
      expected[size_t(tb * phiBins + pb)] = acc / (sub * sub) * (2.0 / thetaBins) * (2 * M_PI / phiBins) * n;
    }
  return chiSquareOfCounts(observed, expected, dof);
}

// Upper bound on chi-square for a tiny false-alarm rate: mean + 6 standard deviations.
inline double chiSquareLimit(int dof) { return dof + 6.0 * std::sqrt(2.0 * dof); }

}  // namespace plc::test
