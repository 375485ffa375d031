// TSG_HD marks the small physics functions that run on the host and, compiled by nvcc, on the
// device. Everything per-node that a backend needs is written once with it (docs/architecture.md).
#pragma once

#if defined(__CUDACC__)
#define TSG_HD __host__ __device__ inline
#else
#define TSG_HD inline
#endif
