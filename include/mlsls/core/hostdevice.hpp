// Host-device annotation for pointwise math shared by CPU loops and CUDA kernels.
// Under nvcc MLSLS_HD expands to __host__ __device__; elsewhere to nothing.
#pragma once

#if defined(__CUDACC__)
#define MLSLS_HD __host__ __device__
#define MLSLS_INLINE __host__ __device__ __forceinline__
#else
#define MLSLS_HD
#define MLSLS_INLINE inline
#endif
