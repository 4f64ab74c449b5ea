#pragma once
// PCG32 (O'Neill 2014) and a splitmix64 hash for counter-based seeding: every
// (seed, iteration, pixel, sample) gets its own stream, so images do not depend on
// the thread count or the schedule.
#include <cstdint>

#include "core/platform.h"

namespace plc {

PLC_HOST_DEVICE PLC_INLINE uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

PLC_HOST_DEVICE PLC_INLINE uint64_t hashCombine(uint64_t a, uint64_t b) { return mix64(a ^ mix64(b)); }

struct Pcg32 {
  uint64_t state = 0x853c49e6748fea9bull;
  uint64_t inc = 0xda3e39cb94b95bdbull;

  PLC_HOST_DEVICE void seed(uint64_t initState, uint64_t stream) {
    state = 0u;
    inc = (stream << 1u) | 1u;
    nextU32();
    state += initState;
    nextU32();
  }
  PLC_HOST_DEVICE uint32_t nextU32() {
    uint64_t old = state;
    state = old * 6364136223846793005ull + inc;
    uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
  }
  // Uniform float in [0, 1): 24 random mantissa bits, never returns 1.
  PLC_HOST_DEVICE float next() { return float(nextU32() >> 8) * 0x1p-24f; }
  // Uniform integer in [0, n).
  PLC_HOST_DEVICE uint32_t nextBounded(uint32_t n) { return uint32_t((uint64_t(nextU32()) * n) >> 32); }
};

// A generator for one independent stream, identified by up to four counters.
PLC_HOST_DEVICE PLC_INLINE Pcg32 makeRng(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  Pcg32 rng;
  uint64_t h = hashCombine(hashCombine(hashCombine(mix64(seed), a), b), c);
  rng.seed(h, mix64(h ^ 0x5851f42d4c957f2dull));
  return rng;
}

}  // namespace plc
