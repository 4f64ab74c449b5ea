#include "scene/sky.h"

#include <cmath>

#include "scene/scene.h"

namespace plc {
namespace {

// CIE 1931 colour matching functions, the multi-lobe Gaussian fit of Wyman, Sloan and Shirley
// 2013 ("Simple Analytic Approximations to the CIE XYZ Color Matching Functions").
double lobe(double l, double mu, double s1, double s2) {
  double t = (l - mu) / (l < mu ? s1 : s2);
  return std::exp(-0.5 * t * t);
}
void cmf(double l, double& x, double& y, double& z) {
  x = 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) - 0.065 * lobe(l, 501.1, 20.4, 26.2);
  y = 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1);
  z = 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8);
}

RGB xyzToRgb(double X, double Y, double Z) {
  return RGB{float(3.2406 * X - 1.5372 * Y - 0.4986 * Z), float(-0.9689 * X + 1.8758 * Y + 0.0415 * Z),
             float(0.0557 * X - 0.2040 * Y + 1.0570 * Z)};
}

RGB clampNegative(RGB c) { return RGB{maxf(c.r, 0.f), maxf(c.g, 0.f), maxf(c.b, 0.f)}; }

// Perez et al.'s luminance distribution with Preetham's coefficients for turbidity T.
struct Perez {
  double a, b, c, d, e;
  double operator()(double cosTheta, double gamma, double cosGamma) const {
    return (1.0 + a * std::exp(b / cosTheta)) * (1.0 + c * std::exp(d * gamma) + e * cosGamma * cosGamma);
  }
};

}  // namespace

RGB preethamSky(const SkySettings& s, Vec3f w) {
  double T = s.turbidity;
  double cosTheta = dot(w, s.up);
  if (!(cosTheta > 0.0)) return RGB{};
  cosTheta = std::max(cosTheta, 1e-3);
  double cosS = std::clamp(double(dot(s.toSun, s.up)), -1.0, 1.0), thetaS = std::acos(cosS);
  double cosGamma = std::clamp(double(dot(w, s.toSun)), -1.0, 1.0), gamma = std::acos(cosGamma);
  Perez Y{0.1787 * T - 1.4630, -0.3554 * T + 0.4275, -0.0227 * T + 5.3251, 0.1206 * T - 2.5771, -0.0670 * T + 0.3703};
  Perez x{-0.0193 * T - 0.2592, -0.0665 * T + 0.0008, -0.0004 * T + 0.2125, -0.0641 * T - 0.8989, -0.0033 * T + 0.0452};
  Perez y{-0.0167 * T - 0.2608, -0.0950 * T + 0.0092, -0.0079 * T + 0.2102, -0.0441 * T - 1.6537, -0.0109 * T + 0.0529};
  // Zenith luminance (kcd/m^2) and chromaticity.
  double chi = (4.0 / 9.0 - T / 120.0) * (M_PI - 2.0 * thetaS);
  double Yz = (4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192;
  double t3 = thetaS * thetaS * thetaS, t2 = thetaS * thetaS, T2 = T * T;
  double xz = T2 * (0.00166 * t3 - 0.00375 * t2 + 0.00209 * thetaS) +
              T * (-0.02903 * t3 + 0.06377 * t2 - 0.03202 * thetaS + 0.00394) +
              (0.11693 * t3 - 0.21196 * t2 + 0.06052 * thetaS + 0.25886);
  double yz = T2 * (0.00275 * t3 - 0.00610 * t2 + 0.00317 * thetaS) +
              T * (-0.04214 * t3 + 0.08970 * t2 - 0.04153 * thetaS + 0.00516) +
              (0.15346 * t3 - 0.26756 * t2 + 0.06670 * thetaS + 0.26688);
  double cosS0 = std::max(cosS, 1e-3);
  double lum = Yz * Y(cosTheta, gamma, cosGamma) / Y(1.0, thetaS, cosS0);
  double cx = xz * x(cosTheta, gamma, cosGamma) / x(1.0, thetaS, cosS0);
  double cy = yz * y(cosTheta, gamma, cosGamma) / y(1.0, thetaS, cosS0);
  if (!(lum > 0.0) || !(cy > 0.0)) return RGB{};
  // kcd/m^2 to radiance per nm of a flat spectrum: Y = 683 lm/W * 106.857 nm * L.
  double Yr = lum * 1000.0 / (683.0 * 106.857);
  return clampNegative(xyzToRgb(cx * Yr / cy, Yr, (1.0 - cx - cy) * Yr / cy));
}

RGB sunRadiance(float zenith, float turbidity) {
  double thetaDeg = double(zenith) * 180.0 / M_PI;
  if (thetaDeg >= 93.0) return RGB{};
  // Kasten's relative optical air mass.
  double m = 1.0 / (std::cos(double(zenith)) + 0.15 * std::pow(93.885 - thetaDeg, -1.253));
  double beta = 0.04608 * turbidity - 0.04586, alpha = 1.3, ozone = 0.35;  // cm
  const double h = 6.62607015e-34, c = 2.99792458e8, k = 1.380649e-23, Tsun = 5778.0;
  double X = 0, Y = 0, Z = 0, norm = 0;
  for (double l = 380.0; l <= 780.0; l += 1.0) {
    double lm = l * 1e-9, um = l * 1e-3;
    double planck = 2.0 * h * c * c / std::pow(lm, 5) / (std::exp(h * c / (lm * k * Tsun)) - 1.0) * 1e-9;  // per nm
    double rayleigh = std::exp(-0.008735 * std::pow(um, -4.08) * m);
    double aerosol = std::exp(-beta * std::pow(um, -alpha) * m);
    double ko = 0.134 * std::exp(-0.5 * ((l - 603.0) / 55.0) * ((l - 603.0) / 55.0));  // Chappuis band, 1/cm
    double L = planck * rayleigh * aerosol * std::exp(-ko * ozone * m);
    double xb, yb, zb;
    cmf(l, xb, yb, zb);
    X += L * xb;
    Y += L * yb;
    Z += L * zb;
    norm += yb;
  }
  return clampNegative(xyzToRgb(X / norm, Y / norm, Z / norm));
}

void bakeSky(const SkySettings& s, EnvironmentLight& env) {
  // The map's +y is the zenith; x and z complete a frame.
  Frame f = Frame::fromNormal(s.up);
  env.axes[0] = f.s;
  env.axes[1] = s.up;
  env.axes[2] = cross(f.s, s.up);
  env.width = std::max(2, s.resolution);
  env.height = std::max(1, env.width / 2);
  env.texels.assign(size_t(env.width) * size_t(env.height), RGB{});
  for (int y = 0; y < env.height; ++y)
    for (int x = 0; x < env.width; ++x) {
      Vec3f w = env.toWorld(EnvironmentLight::uvToDirection(
          Vec2f{(float(x) + 0.5f) / float(env.width), (float(y) + 0.5f) / float(env.height)}));
      env.texels[size_t(y) * size_t(env.width) + size_t(x)] = preethamSky(s, w);
    }
  env.radiance = rgb(s.skyScale);
}

DirectionalLight makeSun(const SkySettings& s) {
  float zenith = std::acos(clampf(dot(s.toSun, s.up), -1.f, 1.f));
  float solid = 2.f * kPi * (1.f - std::cos(kSunRadius));
  DirectionalLight dl{-s.toSun, sunRadiance(zenith, s.turbidity) * (solid * s.sunScale)};
  float radius = kSunRadius * s.sunRadiusScale;
  dl.cosRadius = radius > 0.f ? std::cos(radius) : 1.f;
  return dl;
}

}  // namespace plc
