#pragma once
// Four-lane arithmetic for the hot loops (radio's field kernels, optim's sliding fit): GNU vector
// types with a fixed lane order, and the AVX2 clones of the loops that use them.
#include <cstring>

namespace rftaxis::simd {

/// Four doubles as one value (GNU vector extension, GCC and Clang): element-wise IEEE arithmetic,
/// one AVX2 register or two SSE2 registers. For the lane sums, where the auto-vectoriser would
/// otherwise vectorise across blocks of lanes and shuffle.
using Lanes4 = double __attribute__((vector_size(32)));

// Helpers take and give Lanes4 by reference: passing a 32-byte vector by value is ABI-sensitive
// (-Wpsabi) when the default target has no AVX; inlined, they cost nothing.
inline void load4(Lanes4& v, const double* p) { std::memcpy(&v, p, sizeof v); }
inline void store4(double* p, const Lanes4& v) { std::memcpy(p, &v, sizeof v); }
/// Every lane set to x.
inline void splat4(Lanes4& v, double x) { v = Lanes4{x, x, x, x}; }
/// (v0 + v1) + (v2 + v3): the fixed order in which lane sums are combined.
inline double combine4(const Lanes4& v) { return (v[0] + v[1]) + (v[2] + v[3]); }

}  // namespace rftaxis::simd

// Loops worth an AVX2 copy carry RFTAXIS_SIMD_CLONES: the compiler emits a default (SSE2) and an
// AVX2 version and the loader picks one for the CPU (GNU ifunc). AVX2 without FMA: same results.
#if defined(__x86_64__) && defined(__linux__) && defined(__has_attribute)
#if __has_attribute(target_clones) && !defined(RFTAXIS_NO_SIMD_CLONES)
#define RFTAXIS_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef RFTAXIS_SIMD_CLONES
#define RFTAXIS_SIMD_CLONES
#endif
