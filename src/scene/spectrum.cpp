#include "scene/spectrum.h"

#include <algorithm>
#include <cmath>

namespace plc {
namespace {

// A Gaussian with one width below its mean and another above.
double lobe(double l, double mu, double below, double above) {
  double t = (l - mu) / (l < mu ? below : above);
  return std::exp(-0.5 * t * t);
}

}  // namespace

double cieX(double l) {
  return 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) - 0.065 * lobe(l, 501.1, 20.4, 26.2);
}
double cieY(double l) { return 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1); }
double cieZ(double l) { return 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8); }

double blackbodyRadiance(double lambda, double kelvin) {
  const double c = 299792458.0, k = 1.3806488e-23, h = 6.62606957e-34;
  double l = lambda * 1e-9;
  return 2.0 * h * c * c * std::pow(l, -5.0) / ((std::exp(h * c / (k * l * kelvin)) - 1.0) * 1e9);
}

RGB xyzToRgb(const double xyz[3]) {
  double x = xyz[0], y = xyz[1], z = xyz[2];
  double r = 3.240479 * x - 1.537150 * y - 0.498535 * z;
  double g = -0.969256 * x + 1.875991 * y + 0.041556 * z;
  double b = 0.055648 * x - 0.204043 * y + 1.057311 * z;
  return RGB{float(std::max(0.0, r)), float(std::max(0.0, g)), float(std::max(0.0, b))};
}

RGB sampledSpectrumToRgb(const std::vector<SpectrumSample>& s) {
  double xyz[3];
  spectrumXyz(
      [&](double l) {
        if (s.empty() || l < s.front().lambda || l > s.back().lambda) return 0.0;
        auto it = std::upper_bound(s.begin(), s.end(), l, [](double a, const SpectrumSample& b) { return a < b.lambda; });
        if (it == s.end()) return s.back().value;
        const SpectrumSample& b = *it;
        const SpectrumSample& a = *(it - 1);
        double t = b.lambda > a.lambda ? (l - a.lambda) / (b.lambda - a.lambda) : 0.0;
        return a.value + (b.value - a.value) * t;
      },
      xyz);
  return xyzToRgb(xyz);
}

RGB blackbodyToRgb(double kelvin) {
  double xyz[3];
  spectrumXyz([&](double l) { return blackbodyRadiance(l, kelvin); }, xyz);
  return xyzToRgb(xyz);
}

}  // namespace plc
