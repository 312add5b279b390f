// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* Lane types for the parallel-bond kernel (bond_kernel.h): the kernel is written once
   for T = double (one bond), T = v2d (two bonds side by side in an SSE2 register, the
   x86-64 baseline) and T = v4d (four bonds in an AVX register, used where the CPU has
   AVX2). Every lane goes through the same IEEE operations in the same order (no fused
   multiply-adds: the build targets no FMA instruction set), so all widths give the bits
   of the scalar form. */

#ifndef ICE_BOND_LANES_H
#define ICE_BOND_LANES_H

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <cmath>
#include <cstring>

#define ALWAYS_INLINE inline __attribute__((always_inline))
#pragma GCC diagnostic ignored "-Wpsabi"  // v4d values pass only between inlined functions

namespace IceBond {

typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef decltype(v2d{} < v2d{}) v2l;  // lane masks: the types of vector comparisons
typedef decltype(v4d{} < v4d{}) v4l;
template <class T> using Mask = decltype(T{} < T{});  // bool for double

// gather(f): the lanes f(0), f(1), ... of one value
template <class T> struct Lanes;
template <> struct Lanes<double> {
  enum { L = 1 };
  template <class F> static ALWAYS_INLINE double gather(const F &f) { return f(0); }
};
template <> struct Lanes<v2d> {
  enum { L = 2 };
  template <class F> static ALWAYS_INLINE v2d gather(const F &f) { return v2d{f(0), f(1)}; }
};
template <> struct Lanes<v4d> {
  enum { L = 4 };
  template <class F> static ALWAYS_INLINE v4d gather(const F &f) { return v4d{f(0), f(1), f(2), f(3)}; }
};

ALWAYS_INLINE double lane(double v, int) { return v; }
template <class T> ALWAYS_INLINE double lane(const T &v, int l) { return v[l]; }
ALWAYS_INLINE bool lane_true(bool m, int) { return m; }
template <class M> ALWAYS_INLINE bool lane_true(const M &m, int l) { return m[l] != 0; }
ALWAYS_INLINE bool all(bool m) { return m; }
#ifdef __SSE2__
ALWAYS_INLINE bool all(const v2l &m) { return _mm_movemask_pd((__m128d)m) == 3; }
ALWAYS_INLINE bool any(const v2l &m) { return _mm_movemask_pd((__m128d)m) != 0; }
ALWAYS_INLINE v2d vsqrt(const v2d &v) { return _mm_sqrt_pd(v); }
#else
ALWAYS_INLINE bool all(const v2l &m) { return (m[0] & m[1]) != 0; }
ALWAYS_INLINE bool any(const v2l &m) { return (m[0] | m[1]) != 0; }
ALWAYS_INLINE v2d vsqrt(const v2d &v) { return v2d{std::sqrt(v[0]), std::sqrt(v[1])}; }
#endif
ALWAYS_INLINE bool all(const v4l &m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
ALWAYS_INLINE bool any(bool m) { return m; }
ALWAYS_INLINE bool any(const v4l &m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
ALWAYS_INLINE bool mor(bool p, bool q) { return p || q; }
template <class M> ALWAYS_INLINE M mor(const M &p, const M &q) { return p | q; }
ALWAYS_INLINE double select(bool m, double p, double q) { return m ? p : q; }
template <class M, class T> ALWAYS_INLINE T select(const M &m, const T &p, const T &q) { return m ? p : q; }
ALWAYS_INLINE double vsqrt(double v) { return std::sqrt(v); }
ALWAYS_INLINE v4d vsqrt(const v4d &v)  // two correctly rounded halves: SSE2 intrinsics inline anywhere
{
  const v2d lo = vsqrt(v2d{v[0], v[1]}), hi = vsqrt(v2d{v[2], v[3]});
  return v4d{lo[0], lo[1], hi[0], hi[1]};
}
ALWAYS_INLINE double vabs(double v) { return std::fabs(v); }
ALWAYS_INLINE v2d vabs(const v2d &v) { return (v2d)((v2l)v & 0x7fffffffffffffffL); }
ALWAYS_INLINE v4d vabs(const v4d &v) { return (v4d)((v4l)v & 0x7fffffffffffffffL); }
ALWAYS_INLINE bool is_finite(double v) { return std::isfinite(v); }
template <class T> ALWAYS_INLINE auto is_finite(const T &v) -> decltype(v < v) { return v - v == 0.0; }

// A 3-vector held in registers: the bond kernel loads each per-atom or per-bond
// vector once and stores it once.
template <class T> struct V3 {
  T x, y, z;
};
typedef V3<double> Vec3;
template <class T> ALWAYS_INLINE V3<T> operator+(const V3<T> &a, const V3<T> &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> ALWAYS_INLINE V3<T> operator-(const V3<T> &a, const V3<T> &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T, class S> ALWAYS_INLINE V3<T> operator*(const S &s, const V3<T> &a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> ALWAYS_INLINE T dot(const V3<T> &a, const V3<T> &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> ALWAYS_INLINE V3<T> cross(const V3<T> &a, const V3<T> &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3 load(const double *p) { return {p[0], p[1], p[2]}; }
// the 3-vectors p(0), p(1), ... (one per lane) as one V3<T>
template <class T, class F> ALWAYS_INLINE V3<T> gather3(const F &p)
{
  return {Lanes<T>::gather([&](int l) { return p(l)[0]; }), Lanes<T>::gather([&](int l) { return p(l)[1]; }),
          Lanes<T>::gather([&](int l) { return p(l)[2]; })};
}

// Transposes rows r0..r3 of L lanes: out + l * stride receives (r0, r1, r2, r3) of
// lane l, four doubles at a 32-byte boundary.
ALWAYS_INLINE void transpose4(double r0, double r1, double r2, double r3, double *out, int)
{
  out[0] = r0;
  out[1] = r1;
  out[2] = r2;
  out[3] = r3;
}
ALWAYS_INLINE void transpose4(const v2d &r0, const v2d &r1, const v2d &r2, const v2d &r3, double *out, int stride)
{
  const v2l lo = {0, 2}, hi = {1, 3};
  const v2d c00 = __builtin_shuffle(r0, r1, lo), c01 = __builtin_shuffle(r2, r3, lo);
  const v2d c10 = __builtin_shuffle(r0, r1, hi), c11 = __builtin_shuffle(r2, r3, hi);
  std::memcpy(out, &c00, sizeof(v2d));
  std::memcpy(out + 2, &c01, sizeof(v2d));
  std::memcpy(out + stride, &c10, sizeof(v2d));
  std::memcpy(out + stride + 2, &c11, sizeof(v2d));
}
ALWAYS_INLINE void transpose4(const v4d &r0, const v4d &r1, const v4d &r2, const v4d &r3, double *out, int stride)
{
  const v4l even = {0, 4, 2, 6}, odd = {1, 5, 3, 7}, low = {0, 1, 4, 5}, high = {2, 3, 6, 7};
  const v4d t0 = __builtin_shuffle(r0, r1, even), t1 = __builtin_shuffle(r0, r1, odd);
  const v4d t2 = __builtin_shuffle(r2, r3, even), t3 = __builtin_shuffle(r2, r3, odd);
  const v4d c0 = __builtin_shuffle(t0, t2, low), c1 = __builtin_shuffle(t1, t3, low);
  const v4d c2 = __builtin_shuffle(t0, t2, high), c3 = __builtin_shuffle(t1, t3, high);
  std::memcpy(out, &c0, sizeof(v4d));
  std::memcpy(out + stride, &c1, sizeof(v4d));
  std::memcpy(out + 2 * stride, &c2, sizeof(v4d));
  std::memcpy(out + 3 * stride, &c3, sizeof(v4d));
}

// p[0..2] += v[0..2], or -= (the same as += -1.0 * v), x and y in one SSE2 operation
template <bool subtract> ALWAYS_INLINE void add3(double *p, const double *v)
{
  v2d pxy, vxy;
  std::memcpy(&pxy, p, sizeof(pxy));
  std::memcpy(&vxy, v, sizeof(vxy));
  pxy = subtract ? pxy - vxy : pxy + vxy;
  std::memcpy(p, &pxy, sizeof(pxy));
  p[2] = subtract ? p[2] - v[2] : p[2] + v[2];
}

}  // namespace IceBond

#endif
