#pragma once
// One macro makes a plain header usable from CPU and CUDA (pbrt-v4's PBRT_CPU_GPU idea).
#if defined(__CUDACC__)
#define PLC_HOST_DEVICE __host__ __device__
#define PLC_INLINE __forceinline__
#else
#define PLC_HOST_DEVICE
#define PLC_INLINE inline
#endif

// The small helpers of the cut's inner loop (bounds, cluster unpacking, VPL shading): always
// inlined, so that the compiler's size budget for the large cut function does not decide it.
#if defined(__CUDACC__)
#define PLC_FORCEINLINE __forceinline__
#elif defined(__GNUC__) || defined(__clang__)
#define PLC_FORCEINLINE inline __attribute__((always_inline))
#else
#define PLC_FORCEINLINE inline
#endif

// Keeps a rarely taken branch's body out of a hot loop (the BSDF types other than Phong in
// the cut's inner loop, say).
#if defined(__CUDACC__)
#define PLC_NOINLINE __noinline__
#elif defined(__GNUC__) || defined(__clang__)
#define PLC_NOINLINE __attribute__((noinline))
#else
#define PLC_NOINLINE
#endif

// A hint to fetch memory the kernel will read soon (no effect where unsupported).
#if defined(__CUDA_ARCH__) || !(defined(__GNUC__) || defined(__clang__))
#define PLC_PREFETCH(address) ((void)(address))
#else
#define PLC_PREFETCH(address) __builtin_prefetch(address)
#endif

// SSE lanes for the CPU's kernels (lightcuts/bounds.h: four box-cosine bounds at once). CUDA
// and other CPUs take the scalar code, which gives the same values.
#if !defined(__CUDACC__) && (defined(__SSE2__) || defined(_M_X64))
#define PLC_SSE 1
#include <immintrin.h>
#else
#define PLC_SSE 0
#endif
