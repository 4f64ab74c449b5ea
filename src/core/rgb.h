#pragma once
// Linear RGB radiometric quantity (three independent channels).
#include "core/math.h"

namespace plc {

struct RGB {
  float r = 0, g = 0, b = 0;
  PLC_HOST_DEVICE float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
  PLC_HOST_DEVICE float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
};

PLC_HOST_DEVICE PLC_INLINE RGB rgb(float v) { return RGB{v, v, v}; }
PLC_HOST_DEVICE PLC_INLINE RGB operator+(RGB a, RGB b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
PLC_HOST_DEVICE PLC_INLINE RGB operator-(RGB a, RGB b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
PLC_HOST_DEVICE PLC_INLINE RGB operator*(RGB a, RGB b) { return {a.r * b.r, a.g * b.g, a.b * b.b}; }
PLC_HOST_DEVICE PLC_INLINE RGB operator*(RGB a, float s) { return {a.r * s, a.g * s, a.b * s}; }
PLC_HOST_DEVICE PLC_INLINE RGB operator*(float s, RGB a) { return {a.r * s, a.g * s, a.b * s}; }
PLC_HOST_DEVICE PLC_INLINE RGB operator/(RGB a, float s) { return a * (1.f / s); }
PLC_HOST_DEVICE PLC_INLINE RGB& operator+=(RGB& a, RGB b) { return a = a + b; }
PLC_HOST_DEVICE PLC_INLINE RGB& operator*=(RGB& a, RGB b) { return a = a * b; }
PLC_HOST_DEVICE PLC_INLINE RGB& operator*=(RGB& a, float s) { return a = a * s; }
PLC_HOST_DEVICE PLC_INLINE float maxComponent(RGB a) { return maxf(a.r, maxf(a.g, a.b)); }
PLC_HOST_DEVICE PLC_INLINE float average(RGB a) { return (a.r + a.g + a.b) * (1.f / 3.f); }
PLC_HOST_DEVICE PLC_INLINE float luminance(RGB a) { return 0.2126f * a.r + 0.7152f * a.g + 0.0722f * a.b; }
PLC_HOST_DEVICE PLC_INLINE bool isBlack(RGB a) { return a.r == 0.f && a.g == 0.f && a.b == 0.f; }
PLC_HOST_DEVICE PLC_INLINE bool isFinite(RGB a) { return isFiniteF(a.r) && isFiniteF(a.g) && isFiniteF(a.b); }
PLC_HOST_DEVICE PLC_INLINE RGB rgbMin(RGB a, float s) { return {minf(a.r, s), minf(a.g, s), minf(a.b, s)}; }

}  // namespace plc
