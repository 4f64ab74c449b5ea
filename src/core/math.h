#pragma once
// Small vector math for kernels: plain structs and free functions, usable under nvcc.
#include <cmath>
#include <cstdint>

#include "core/platform.h"

namespace plc {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInv2Pi = 0.15915494309189533577f;
constexpr float kInv4Pi = 0.07957747154594766788f;
constexpr float kInfinity = 3.402823466e+38f;  // FLT_MAX, used as "no hit"

PLC_HOST_DEVICE PLC_INLINE float minf(float a, float b) { return a < b ? a : b; }
PLC_HOST_DEVICE PLC_INLINE float maxf(float a, float b) { return a > b ? a : b; }
PLC_HOST_DEVICE PLC_INLINE float clampf(float v, float lo, float hi) { return minf(maxf(v, lo), hi); }
PLC_HOST_DEVICE PLC_INLINE float sqr(float v) { return v * v; }
PLC_HOST_DEVICE PLC_FORCEINLINE float safeSqrt(float v) { return sqrtf(maxf(v, 0.f)); }
PLC_HOST_DEVICE PLC_INLINE bool isFiniteF(float v) { return v - v == 0.f; }

struct Vec2f {
  float x = 0, y = 0;
};

struct Vec3f {
  float x = 0, y = 0, z = 0;
  PLC_HOST_DEVICE float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  PLC_HOST_DEVICE float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

PLC_HOST_DEVICE PLC_INLINE Vec3f vec3(float x, float y, float z) { return Vec3f{x, y, z}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator*(float s, Vec3f a) { return {a.x * s, a.y * s, a.z * s}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator*(Vec3f a, Vec3f b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f operator/(Vec3f a, float s) { return a * (1.f / s); }
PLC_HOST_DEVICE PLC_INLINE Vec3f& operator+=(Vec3f& a, Vec3f b) { return a = a + b; }
PLC_HOST_DEVICE PLC_INLINE Vec3f& operator-=(Vec3f& a, Vec3f b) { return a = a - b; }
PLC_HOST_DEVICE PLC_INLINE Vec3f& operator*=(Vec3f& a, float s) { return a = a * s; }
PLC_HOST_DEVICE PLC_INLINE float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
PLC_HOST_DEVICE PLC_INLINE Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
PLC_HOST_DEVICE PLC_INLINE float lengthSquared(Vec3f a) { return dot(a, a); }
PLC_HOST_DEVICE PLC_INLINE float length(Vec3f a) { return sqrtf(dot(a, a)); }
PLC_HOST_DEVICE PLC_INLINE Vec3f normalize(Vec3f a) {
  float l = length(a);
  return l > 0.f ? a * (1.f / l) : a;
}
PLC_HOST_DEVICE PLC_INLINE Vec3f vmin(Vec3f a, Vec3f b) { return {minf(a.x, b.x), minf(a.y, b.y), minf(a.z, b.z)}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f vmax(Vec3f a, Vec3f b) { return {maxf(a.x, b.x), maxf(a.y, b.y), maxf(a.z, b.z)}; }
PLC_HOST_DEVICE PLC_INLINE Vec3f vabs(Vec3f a) { return {fabsf(a.x), fabsf(a.y), fabsf(a.z)}; }
PLC_HOST_DEVICE PLC_INLINE float maxComponent(Vec3f a) { return maxf(a.x, maxf(a.y, a.z)); }
PLC_HOST_DEVICE PLC_INLINE bool isFinite(Vec3f a) { return isFiniteF(a.x) && isFiniteF(a.y) && isFiniteF(a.z); }
// Angle between two unit vectors, accurate for small angles too (acos of a float dot
// product only resolves about 3e-4 rad near 0).
PLC_HOST_DEVICE PLC_INLINE float angleBetween(Vec3f a, Vec3f b) { return atan2f(length(cross(a, b)), dot(a, b)); }
// Mirror direction of w about n (both pointing away from the surface).
PLC_HOST_DEVICE PLC_INLINE Vec3f reflect(Vec3f w, Vec3f n) { return 2.f * dot(w, n) * n - w; }

}  // namespace plc
