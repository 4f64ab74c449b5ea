#pragma once
// Sampling routines (pdfs w.r.t. solid angle unless stated).
#include "core/frame.h"
#include "core/math.h"

namespace plc {

// Local frame, z up. pdf = cos(theta)/pi.
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleCosineHemisphere(float u1, float u2) {
  float r = sqrtf(u1);
  float phi = 2.f * kPi * u2;
  return Vec3f{r * cosf(phi), r * sinf(phi), safeSqrt(1.f - u1)};
}
PLC_HOST_DEVICE PLC_INLINE float cosineHemispherePdf(float cosTheta) { return cosTheta > 0.f ? cosTheta * kInvPi : 0.f; }

// pdf = 1/(4 pi).
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleUniformSphere(float u1, float u2) {
  float z = 1.f - 2.f * u1;
  float r = safeSqrt(1.f - z * z);
  float phi = 2.f * kPi * u2;
  return Vec3f{r * cosf(phi), r * sinf(phi), z};
}

// Direction uniform in the cone of directions within angle acos(cosMax) of the local z axis:
// pdf 1 / (2 pi (1 - cosMax)), uniformConeSolidAngle's inverse.
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleUniformCone(float u1, float u2, float cosMax) {
  float z = 1.f - u1 * (1.f - cosMax), r = safeSqrt(1.f - z * z), phi = 2.f * kPi * u2;
  return Vec3f{r * cosf(phi), r * sinf(phi), z};
}
PLC_HOST_DEVICE PLC_INLINE float uniformConeSolidAngle(float cosMax) { return 2.f * kPi * (1.f - cosMax); }

// Uniform point on the unit disk (concentric map, Shirley & Chiu 1997).
PLC_HOST_DEVICE PLC_INLINE Vec2f sampleConcentricDisk(float u1, float u2) {
  float a = 2.f * u1 - 1.f, b = 2.f * u2 - 1.f;
  if (a == 0.f && b == 0.f) return Vec2f{0.f, 0.f};
  float r, phi;
  if (fabsf(a) > fabsf(b)) {
    r = a;
    phi = (kPi / 4.f) * (b / a);
  } else {
    r = b;
    phi = (kPi / 2.f) - (kPi / 4.f) * (a / b);
  }
  return Vec2f{r * cosf(phi), r * sinf(phi)};
}

// Direction around the local z axis with pdf (n+1)/(2 pi) cos^n(alpha): the modified
// Phong lobe's own shape (Lafortune & Willems 1994).
PLC_HOST_DEVICE PLC_INLINE Vec3f samplePhongLobe(float u1, float u2, float exponent) {
  float cosA = powf(u1, 1.f / (exponent + 1.f));
  float sinA = safeSqrt(1.f - cosA * cosA);
  float phi = 2.f * kPi * u2;
  return Vec3f{sinA * cosf(phi), sinA * sinf(phi), cosA};
}
PLC_HOST_DEVICE PLC_INLINE float phongLobePdf(float cosAlpha, float exponent) {
  return cosAlpha > 0.f ? (exponent + 1.f) * kInv2Pi * powf(cosAlpha, exponent) : 0.f;
}

// Uniform barycentrics (b1, b2) on a triangle; the point is (1-b1-b2) v0 + b1 v1 + b2 v2.
PLC_HOST_DEVICE PLC_INLINE Vec2f sampleTriangleBarycentrics(float u1, float u2) {
  float su = sqrtf(u1);
  return Vec2f{1.f - su, u2 * su};
}

// Veach's power heuristic, beta = 2.
PLC_HOST_DEVICE PLC_INLINE float powerHeuristic(float pdfA, float pdfB) {
  float a = pdfA * pdfA, b = pdfB * pdfB;
  return a + b > 0.f ? a / (a + b) : 0.f;
}

// Binary search in a normalized CDF of n+1 entries (cdf[0] = 0, cdf[n] = 1): index i with
// cdf[i] <= u < cdf[i+1], skipping zero-probability entries.
PLC_HOST_DEVICE PLC_INLINE int sampleCdf(const float* cdf, int n, float u) {
  int lo = 0, hi = n;  // invariant: cdf[lo] <= u < cdf[hi]
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (cdf[mid] <= u)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

// A piecewise-constant density on [0, 1) with n cells of value func[i] (pbrt's
// Distribution1D): cdf holds n+1 entries, cdf[0] = 0 and cdf[n] = 1, and `integral` is the
// mean of func. Returns x (continuous, uniform within its cell), its density and its cell.
PLC_HOST_DEVICE PLC_INLINE float samplePiecewiseConstant(const float* func, const float* cdf, int n, float integral,
                                                         float u, float& pdf, int& cell) {
  int i = sampleCdf(cdf, n, u);
  float width = cdf[i + 1] - cdf[i];
  float du = width > 0.f ? (u - cdf[i]) / width : 0.5f;
  cell = i;
  pdf = integral > 0.f ? func[i] / integral : 0.f;
  float x = (float(i) + du) / float(n);
  return x < 1.f ? x : 0.99999994f;
}

// A rectangle as seen from a point, sampled uniformly by solid angle (Urena, Fajardo and
// King 2013, "An Area-Preserving Parametrization for Spherical Rectangles"). The setup and
// the mapping run in double: the solid angle is a small difference of angles near pi/2.
struct SphericalRect {
  Vec3f o, x, y, z;  // the viewpoint; the frame of the rectangle's edges, z away from it
  double x0, x1, y0, y1, z0;  // the rectangle in that frame: [x0, x1] x [y0, y1] at z = z0 < 0
  double b0, b1, k;
  float solidAngle;
};

// false if the rectangle (corner s, orthogonal edges ex, ey) has no solid angle from o.
PLC_HOST_DEVICE PLC_INLINE bool makeSphericalRect(Vec3f s, Vec3f ex, Vec3f ey, Vec3f o, SphericalRect& r) {
  float exl = length(ex), eyl = length(ey);
  if (!(exl > 0.f) || !(eyl > 0.f)) return false;
  r.o = o;
  r.x = ex * (1.f / exl);
  r.y = ey * (1.f / eyl);
  r.z = cross(r.x, r.y);
  Vec3f d = s - o;
  r.z0 = double(dot(d, r.z));
  if (r.z0 > 0.0) {
    r.z = -r.z;
    r.z0 = -r.z0;
  }
  if (!(r.z0 < 0.0)) return false;  // o in the rectangle's plane
  r.x0 = double(dot(d, r.x));
  r.y0 = double(dot(d, r.y));
  r.x1 = r.x0 + double(exl);
  r.y1 = r.y0 + double(eyl);
  // Unit normals of the planes through o and each edge.
  auto planeNormal = [](double ax, double ay, double bx, double by, double z0, double n[3]) {
    double cx = ay * z0 - z0 * by, cy = z0 * bx - ax * z0, cz = ax * by - ay * bx;
    double l = sqrt(cx * cx + cy * cy + cz * cz);
    n[0] = cx / l;
    n[1] = cy / l;
    n[2] = cz / l;
  };
  double n0[3], n1[3], n2[3], n3[3];
  planeNormal(r.x0, r.y0, r.x1, r.y0, r.z0, n0);
  planeNormal(r.x1, r.y0, r.x1, r.y1, r.z0, n1);
  planeNormal(r.x1, r.y1, r.x0, r.y1, r.z0, n2);
  planeNormal(r.x0, r.y1, r.x0, r.y0, r.z0, n3);
  auto angle = [](const double a[3], const double b[3]) {
    double c = -(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
    return acos(c < -1.0 ? -1.0 : (c > 1.0 ? 1.0 : c));
  };
  double g0 = angle(n0, n1), g1 = angle(n1, n2), g2 = angle(n2, n3), g3 = angle(n3, n0);
  r.b0 = n0[2];
  r.b1 = n2[2];
  r.k = 2.0 * 3.14159265358979323846 - g2 - g3;
  double sa = g0 + g1 - r.k;
  r.solidAngle = float(sa);
  return sa > 0.0 && r.solidAngle > 0.f && r.solidAngle < 4.f * kPi;
}

// The point of the rectangle in the direction (u, v) maps to; pdf 1 / solidAngle.
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleSphericalRect(const SphericalRect& r, float u, float v) {
  double au = double(u) * double(r.solidAngle) + r.k;
  double fu = (cos(au) * r.b0 - r.b1) / sin(au);
  double cu = (fu > 0.0 ? 1.0 : -1.0) / sqrt(fu * fu + r.b0 * r.b0);
  cu = cu < -1.0 ? -1.0 : (cu > 1.0 ? 1.0 : cu);
  double su = sqrt(1.0 - cu * cu);
  double xu = su > 1e-12 ? -(cu * r.z0) / su : (cu > 0.0 ? r.x1 : r.x0);
  xu = xu < r.x0 ? r.x0 : (xu > r.x1 ? r.x1 : xu);
  double dd = sqrt(xu * xu + r.z0 * r.z0);
  double h0 = r.y0 / sqrt(dd * dd + r.y0 * r.y0), h1 = r.y1 / sqrt(dd * dd + r.y1 * r.y1);
  double hv = h0 + double(v) * (h1 - h0), hv2 = hv * hv;
  double yv = hv2 < 1.0 - 1e-12 ? (hv * dd) / sqrt(1.0 - hv2) : r.y1;
  yv = yv < r.y0 ? r.y0 : (yv > r.y1 ? r.y1 : yv);
  return r.o + r.x * float(xu) + r.y * float(yv) + r.z * float(r.z0);
}

}  // namespace plc
