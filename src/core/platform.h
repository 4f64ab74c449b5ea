#pragma once
// One macro makes a plain header usable from CPU and CUDA (pbrt-v4's PBRT_CPU_GPU idea).
#if defined(__CUDACC__)
#define PLC_HOST_DEVICE __host__ __device__
#define PLC_INLINE __forceinline__
#else
#define PLC_HOST_DEVICE
#define PLC_INLINE inline
#endif

// A hint to fetch memory the kernel will read soon (no effect where unsupported).
#if defined(__CUDA_ARCH__) || !(defined(__GNUC__) || defined(__clang__))
#define PLC_PREFETCH(address) ((void)(address))
#else
#define PLC_PREFETCH(address) __builtin_prefetch(address)
#endif
