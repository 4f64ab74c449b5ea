#pragma once
// Small SSE helpers for the CPU kernels' four-lane code (lightcuts/bounds.h, lightcut.h):
// each lane repeats the scalar code's operations in its order, so these mirror core/math.h.
#include "core/platform.h"

#if PLC_SSE
namespace plc {
namespace sse {

// a where m is set, else b (per lane).
PLC_FORCEINLINE __m128 select(__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }
// fabsf per lane.
PLC_FORCEINLINE __m128 abs(__m128 v) { return _mm_and_ps(v, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))); }
// dot(a, b) per lane, as core/math.h sums it: (x + y) + z.
PLC_FORCEINLINE __m128 dot3(__m128 ax, __m128 ay, __m128 az, __m128 bx, __m128 by, __m128 bz) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx), _mm_mul_ps(ay, by)), _mm_mul_ps(az, bz));
}
// The same float of four objects, one per lane: lanes(o, [](const T& x) { return x.p.x; }).
template <typename T, typename Get>
PLC_FORCEINLINE __m128 lanes(const T* const* o, Get get) {
  return _mm_setr_ps(get(*o[0]), get(*o[1]), get(*o[2]), get(*o[3]));
}

}  // namespace sse
}  // namespace plc
#endif
