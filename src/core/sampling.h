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
// King 2013, "An Area-Preserving Parametrization for Spherical Rectangles"). The solid angle
// is a difference of angles near pi/2: in float its absolute error is about 1e-6, so the setup
// and the mapping run in float (as pbrt-v4's do) where the solid angle is at least
// kRectFloatSolidAngle, a relative error under 1e-4, and in double below it (distant or
// grazing rectangles).
constexpr float kRectFloatSolidAngle = 0.02f;

struct SphericalRect {
  Vec3f o, x, y, z;  // the viewpoint; the frame of the rectangle's edges, z away from it
  double x0, x1, y0, y1, z0;  // the rectangle in that frame: [x0, x1] x [y0, y1] at z = z0 < 0
  double b0, b1, k;
  float solidAngle;
  bool single;  // set up, and sampled, in float
};

namespace detail {
PLC_HOST_DEVICE PLC_FORCEINLINE float rectSqrt(float v) { return sqrtf(v); }
PLC_HOST_DEVICE PLC_FORCEINLINE double rectSqrt(double v) { return sqrt(v); }
PLC_HOST_DEVICE PLC_FORCEINLINE float rectCos(float v) { return cosf(v); }
PLC_HOST_DEVICE PLC_FORCEINLINE double rectCos(double v) { return cos(v); }
PLC_HOST_DEVICE PLC_FORCEINLINE float rectSin(float v) { return sinf(v); }
PLC_HOST_DEVICE PLC_FORCEINLINE double rectSin(double v) { return sin(v); }

// acos in float without a libm call: Abramowitz and Stegun 4.4.46 (error 2e-8 before float
// rounding), for the four angles of a spherical rectangle.
PLC_HOST_DEVICE PLC_FORCEINLINE float rectAcos(float v) {
  float a = fabsf(v);
  float p = -0.0012624911f;
  p = p * a + 0.0066700901f;
  p = p * a - 0.0170881256f;
  p = p * a + 0.0308918810f;
  p = p * a - 0.0501743046f;
  p = p * a + 0.0889789874f;
  p = p * a - 0.2145988016f;
  p = p * a + 1.5707963050f;
  float r = sqrtf(maxf(0.f, 1.f - a)) * p;
  return v < 0.f ? 3.14159265358979f - r : r;
}
PLC_HOST_DEVICE PLC_FORCEINLINE double rectAcos(double v) { return acos(v < -1.0 ? -1.0 : (v > 1.0 ? 1.0 : v)); }

// The angles of the spherical rectangle [x0, x1] x [y0, y1] at z0 < 0, in precision T:
// b0, b1, k and the solid angle. The planes through o and each edge have the unit normals
// n0 = (0, z0, -y0) / l0, n1 = (-z0, 0, x1) / l1, n2 = (0, -z0, y1) / l2, n3 = (z0, 0, -x0) / l3
// (Urena et al.), so that each angle between neighbours, acos(-n_i . n_j), is one product.
template <typename T>
PLC_HOST_DEVICE PLC_INLINE T rectAngles(T x0, T x1, T y0, T y1, T z0, T& b0, T& b1, T& k) {
  const T zz = z0 * z0;
  const T i0 = T(1) / rectSqrt(zz + y0 * y0), i1 = T(1) / rectSqrt(zz + x1 * x1);
  const T i2 = T(1) / rectSqrt(zz + y1 * y1), i3 = T(1) / rectSqrt(zz + x0 * x0);
  const T g0 = rectAcos(y0 * x1 * (i0 * i1)), g1 = rectAcos(-x1 * y1 * (i1 * i2));
  const T g2 = rectAcos(x0 * y1 * (i2 * i3)), g3 = rectAcos(-x0 * y0 * (i3 * i0));
  b0 = -y0 * i0;
  b1 = y1 * i2;
  k = T(2.0 * 3.14159265358979323846) - g2 - g3;
  return g0 + g1 - k;
}

template <typename T>
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleRect(const SphericalRect& r, float u, float v) {
  const T x0 = T(r.x0), x1 = T(r.x1), y0 = T(r.y0), y1 = T(r.y1), z0 = T(r.z0), b0 = T(r.b0), b1 = T(r.b1);
  T au = T(u) * T(r.solidAngle) + T(r.k);
  T fu = (rectCos(au) * b0 - b1) / rectSin(au);
  T cu = (fu > T(0) ? T(1) : T(-1)) / rectSqrt(fu * fu + b0 * b0);
  cu = cu < T(-1) ? T(-1) : (cu > T(1) ? T(1) : cu);
  T su = rectSqrt(T(1) - cu * cu);
  T xu = su > T(1e-12) ? -(cu * z0) / su : (cu > T(0) ? x1 : x0);
  xu = xu < x0 ? x0 : (xu > x1 ? x1 : xu);
  T dd2 = xu * xu + z0 * z0, dd = rectSqrt(dd2);
  T h0 = y0 / rectSqrt(dd2 + y0 * y0), h1 = y1 / rectSqrt(dd2 + y1 * y1);
  T hv = h0 + T(v) * (h1 - h0), hv2 = hv * hv;
  const T eps = sizeof(T) == sizeof(float) ? T(1e-6) : T(1e-12);
  T yv = hv2 < T(1) - eps ? (hv * dd) / rectSqrt(T(1) - hv2) : y1;
  yv = yv < y0 ? y0 : (yv > y1 ? y1 : yv);
  return r.o + r.x * float(xu) + r.y * float(yv) + r.z * float(z0);
}
}  // namespace detail

// false if the rectangle (corner s, orthogonal edges ex, ey) has no solid angle from o.
PLC_HOST_DEVICE PLC_INLINE bool makeSphericalRect(Vec3f s, Vec3f ex, Vec3f ey, Vec3f o, SphericalRect& r) {
  float exl = length(ex), eyl = length(ey);
  if (!(exl > 0.f) || !(eyl > 0.f)) return false;
  r.o = o;
  r.x = ex * (1.f / exl);
  r.y = ey * (1.f / eyl);
  r.z = cross(r.x, r.y);
  Vec3f d = s - o;
  float z0 = dot(d, r.z);
  if (z0 > 0.f) {
    r.z = -r.z;
    z0 = -z0;
  }
  if (!(z0 < 0.f)) return false;  // o in the rectangle's plane
  float x0 = dot(d, r.x), y0 = dot(d, r.y), x1 = x0 + exl, y1 = y0 + eyl;
  r.x0 = double(x0);
  r.y0 = double(y0);
  r.x1 = double(x1);
  r.y1 = double(y1);
  r.z0 = double(z0);
  float b0f, b1f, kf;
  float saf = detail::rectAngles<float>(x0, x1, y0, y1, z0, b0f, b1f, kf);
  r.single = saf >= kRectFloatSolidAngle;
  double sa;
  if (r.single) {
    r.b0 = double(b0f);
    r.b1 = double(b1f);
    r.k = double(kf);
    sa = double(saf);
  } else {
    sa = detail::rectAngles<double>(r.x0, r.x1, r.y0, r.y1, r.z0, r.b0, r.b1, r.k);
  }
  r.solidAngle = float(sa);
  return sa > 0.0 && r.solidAngle > 0.f && r.solidAngle < 4.f * kPi;
}

// The point of the rectangle in the direction (u, v) maps to; pdf 1 / solidAngle.
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleSphericalRect(const SphericalRect& r, float u, float v) {
  return r.single ? detail::sampleRect<float>(r, u, v) : detail::sampleRect<double>(r, u, v);
}

}  // namespace plc
