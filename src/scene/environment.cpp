#include "scene/environment.h"

#include <algorithm>
#include <cmath>

namespace plc {

void Distribution2D::build(const std::vector<float>& f, int nu_, int nv_) {
  nu = nu_;
  nv = nv_;
  func = f;
  cdf.assign(size_t(nv) * size_t(nu + 1), 0.f);
  rowIntegral.assign(size_t(nv), 0.f);
  marginalCdf.assign(size_t(nv) + 1, 0.f);
  std::vector<double> rowSum(size_t(nv), 0.0);
  double total = 0.0;
  for (int y = 0; y < nv; ++y) {
    const float* row = &func[size_t(y) * size_t(nu)];
    float* c = &cdf[size_t(y) * size_t(nu + 1)];
    double run = 0.0;
    for (int x = 0; x < nu; ++x) run += double(row[x]);
    double acc = 0.0;
    for (int x = 0; x < nu; ++x) {
      acc += double(row[x]);
      c[x + 1] = run > 0.0 ? float(acc / run) : float(x + 1) / float(nu);
    }
    c[nu] = 1.f;
    rowSum[size_t(y)] = run;
    rowIntegral[size_t(y)] = float(run / nu);
    total += run;
  }
  double acc = 0.0;
  for (int y = 0; y < nv; ++y) {
    acc += rowSum[size_t(y)];
    marginalCdf[size_t(y) + 1] = total > 0.0 ? float(acc / total) : float(y + 1) / float(nv);
  }
  marginalCdf[size_t(nv)] = 1.f;
  integral = float(total / (double(nu) * double(nv)));
}

Vec2f Distribution2D::sample(float u1, float u2, float& pdf) const {
  float pv, pu;
  int row, cell;
  float v = samplePiecewiseConstant(rowIntegral.data(), marginalCdf.data(), nv, integral, u2, pv, row);
  float u = samplePiecewiseConstant(&func[size_t(row) * size_t(nu)], &cdf[size_t(row) * size_t(nu + 1)], nu,
                                    rowIntegral[size_t(row)], u1, pu, cell);
  pdf = pv * pu;
  return Vec2f{u, v};
}

float Distribution2D::pdf(Vec2f p) const {
  if (!(integral > 0.f)) return 0.f;
  int x = std::clamp(int(p.x * float(nu)), 0, nu - 1), y = std::clamp(int(p.y * float(nv)), 0, nv - 1);
  return func[size_t(y) * size_t(nu) + size_t(x)] / integral;
}

Vec2f EnvironmentLight::directionToUv(Vec3f d) {
  float u = atan2f(d.x, -d.z) * kInv2Pi;
  if (u < 0.f) u += 1.f;
  if (!(u < 1.f)) u = 0.f;
  float v = acosf(clampf(d.y, -1.f, 1.f)) * kInvPi;
  return Vec2f{u, v};
}

Vec3f EnvironmentLight::uvToDirection(Vec2f uv) {
  float phi = 2.f * kPi * uv.x, theta = kPi * uv.y;
  float s = sinf(theta);
  return Vec3f{sinf(phi) * s, cosf(theta), -cosf(phi) * s};
}

RGB EnvironmentLight::texel(Vec2f uv) const {
  int x = std::clamp(int(uv.x * float(width)), 0, width - 1), y = std::clamp(int(uv.y * float(height)), 0, height - 1);
  return texels[size_t(y) * size_t(width) + size_t(x)];
}

void EnvironmentLight::finalize() {
  if (!hasMap()) return;
  std::vector<float> f(size_t(width) * size_t(height));
  for (int y = 0; y < height; ++y) {
    float s = sinf(kPi * (float(y) + 0.5f) / float(height));
    for (int x = 0; x < width; ++x) {
      size_t i = size_t(y) * size_t(width) + size_t(x);
      f[i] = average(texels[i] * radiance) * s;
    }
  }
  distribution.build(f, width, height);
}

RGB EnvironmentLight::eval(Vec3f w) const {
  if (!hasMap()) return radiance;
  return radiance * texel(directionToUv(toLocal(w)));
}

bool EnvironmentLight::sample(float u1, float u2, Vec3f& w, float& pdf) const {
  float pdfUv;
  Vec2f uv = distribution.sample(u1, u2, pdfUv);
  if (!(pdfUv > 0.f)) return false;
  w = toWorld(uvToDirection(uv));
  // The pdf of the direction as pdf() finds it: on a texel's edge the sample and a lookup
  // could otherwise round to different texels.
  pdf = this->pdf(w);
  return pdf > 0.f;
}

float EnvironmentLight::pdf(Vec3f w) const {
  Vec3f d = toLocal(w);
  float s = sqrtf(d.x * d.x + d.z * d.z);
  if (!(s > 0.f)) return 0.f;
  return distribution.pdf(directionToUv(d)) / (2.f * kPi * kPi * s);
}

double EnvironmentLight::texelSolidAngle(int y) const {
  double t0 = M_PI * y / height, t1 = M_PI * (y + 1) / height;
  return 2.0 * M_PI / width * (std::cos(t0) - std::cos(t1));
}

// Sums over texels, each its solid angle and, for luminanceThrough, the cosine at its
// centre; a constant sky exactly.
double EnvironmentLight::luminanceThrough(Vec3f n) const {
  if (!hasMap()) return double(kPi) * luminance(radiance);
  double sum = 0.0;
  for (int y = 0; y < height; ++y) {
    double solid = texelSolidAngle(y);
    for (int x = 0; x < width; ++x) {
      Vec3f w = toWorld(uvToDirection(Vec2f{(float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height)}));
      float c = -dot(w, n);
      if (c > 0.f) sum += double(luminance(texels[size_t(y) * size_t(width) + size_t(x)] * radiance)) * c * solid;
    }
  }
  return sum;
}

double EnvironmentLight::luminanceIntegral() const {
  if (!hasMap()) return 4.0 * M_PI * luminance(radiance);
  double sum = 0.0;
  for (int y = 0; y < height; ++y) {
    double row = 0.0;
    for (int x = 0; x < width; ++x) row += double(luminance(texels[size_t(y) * size_t(width) + size_t(x)] * radiance));
    sum += row * texelSolidAngle(y);
  }
  return sum;
}

}  // namespace plc
