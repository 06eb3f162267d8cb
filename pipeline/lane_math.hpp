// The HLSL math of pipeline/hlsl.hpp on lanes: the same operations in the same order as the
// one-lane functions (glm's, for dot, cross, normalize and matrix times vector), so that a lane
// gives the bits the one-lane call gives. With -ffp-contract=off (the package's flags) nothing is
// fused at one width and not at another.
//
// log2, exp2 and pow are written here once, over lanes, and the one-lane forms in hlsl.hpp are
// lane 0 of the four-lane form: the C library's results differ from any vector code's in the
// last bits, so both widths take these.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "pipeline/lanes.hpp"

namespace tessera::pipeline {

namespace detail {
template <int N>
using LaneInts = typename LaneMask<N>::Vector;  ///< N 32-bit integers

template <int N>
inline LaneInts<N> float_bits(Lanes<N> x) {  // the same bits, as integers
    return std::bit_cast<LaneInts<N>>(x.v);
}
template <int N>
inline Lanes<N> bits_float(LaneInts<N> i) {  // the same bits, as floats
    return Lanes<N>(std::bit_cast<typename Lanes<N>::Vector>(i));
}
template <int N>
inline Lanes<N> to_float(LaneInts<N> i) {
    return Lanes<N>(__builtin_convertvector(i, typename Lanes<N>::Vector));
}
/// 2^k as a float for integers -126 <= k <= 127.
template <int N>
inline Lanes<N> power_of_two(LaneInts<N> k) {
    return bits_float<N>((k + 127) << 23);
}
}  // namespace detail

/// sqrt lane by lane (correctly rounded, as std::sqrt).
template <int N>
inline Lanes<N> sqrt(Lanes<N> x) {
    Lanes<N> r;
    for (int i = 0; i < N; ++i) r[i] = __builtin_sqrtf(x[i]);
    return r;
}
/// HLSL rsqrt: 1 / sqrt(x), as hlsl::rsqrt.
template <int N>
inline Lanes<N> rsqrt(Lanes<N> x) {
    return Lanes<N>(1.0f) / sqrt(x);
}
/// HLSL saturate: clamp to [0, 1], NaN to 0 (hlsl::saturate).
template <int N>
inline Lanes<N> saturate(Lanes<N> x) {
    return select(x > 0.0f, select(x < 1.0f, x, Lanes<N>(1.0f)), Lanes<N>(0.0f));
}
/// HLSL abs.
template <int N>
inline Lanes<N> abs(Lanes<N> x) {
    return select(x < 0.0f, -x, x);
}
/// HLSL min and max as hlsl.hpp's (D3D's float rules: a NaN operand gives the other operand).
///@{
template <int N>
inline Lanes<N> min(Lanes<N> a, Lanes<N> b) {
    return select((a < b) | (b != b), a, b);
}
template <int N>
inline Lanes<N> max(Lanes<N> a, Lanes<N> b) {
    return select((a > b) | (b != b), a, b);
}
///@}
/// HLSL lerp(x, y, s) = x + s * (y - x), as hlsl::lerp.
template <int N>
inline Lanes<N> lerp(Lanes<N> x, Lanes<N> y, Lanes<N> s) {
    return x + s * (y - x);
}

/// Component-wise saturate and lerp of lane vectors.
///@{
template <int K, int N>
inline LaneVec<K, Lanes<N>> saturate(const LaneVec<K, Lanes<N>>& v) {
    LaneVec<K, Lanes<N>> r;
    for (int i = 0; i < K; ++i) r[i] = saturate(v[i]);
    return r;
}
template <int K, int N>
inline LaneVec<K, Lanes<N>> lerp(const LaneVec<K, Lanes<N>>& x, const LaneVec<K, Lanes<N>>& y, Lanes<N> s) {
    LaneVec<K, Lanes<N>> r;
    for (int i = 0; i < K; ++i) r[i] = lerp(x[i], y[i], s);
    return r;
}
///@}

/// dot as glm's: (x + y) for 2, (x + y) + z for 3, (x + y) + (z + w) for 4 components.
///@{
template <int N>
inline Lanes<N> dot(const LaneVec<2, Lanes<N>>& a, const LaneVec<2, Lanes<N>>& b) {
    return a.x * b.x + a.y * b.y;
}
template <int N>
inline Lanes<N> dot(const LaneVec<3, Lanes<N>>& a, const LaneVec<3, Lanes<N>>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <int N>
inline Lanes<N> dot(const LaneVec<4, Lanes<N>>& a, const LaneVec<4, Lanes<N>>& b) {
    return (a.x * b.x + a.y * b.y) + (a.z * b.z + a.w * b.w);
}
///@}
/// cross as glm's.
template <int N>
inline LaneVec<3, Lanes<N>> cross(const LaneVec<3, Lanes<N>>& x, const LaneVec<3, Lanes<N>>& y) {
    return {x.y * y.z - y.y * x.z, x.z * y.x - y.z * x.x, x.x * y.y - y.x * x.y};
}
/// length as glm's: sqrt(dot(v, v)).
template <int K, int N>
inline Lanes<N> length(const LaneVec<K, Lanes<N>>& v) {
    return sqrt(dot(v, v));
}
/// normalize as glm's: v * (1 / sqrt(dot(v, v))).
template <int K, int N>
inline LaneVec<K, Lanes<N>> normalize(const LaneVec<K, Lanes<N>>& v) {
    return v * (Lanes<N>(1.0f) / sqrt(dot(v, v)));
}

/// A constant matrix times lane vectors, as glm's: (m0 v.x + m1 v.y) + m2 v.z for 3 x 3,
/// (m0 v.x + m1 v.y) + (m2 v.z + m3 v.w) for 4 x 4 (column vectors, mul(M, v)).
///@{
template <int N>
inline LaneVec<3, Lanes<N>> operator*(const glm::mat3& m, const LaneVec<3, Lanes<N>>& v) {
    LaneVec<3, Lanes<N>> r;
    for (int i = 0; i < 3; ++i) r[i] = m[0][i] * v.x + m[1][i] * v.y + m[2][i] * v.z;
    return r;
}
template <int N>
inline LaneVec<4, Lanes<N>> operator*(const glm::mat4& m, const LaneVec<4, Lanes<N>>& v) {
    LaneVec<4, Lanes<N>> r;
    for (int i = 0; i < 4; ++i) r[i] = (m[0][i] * v.x + m[1][i] * v.y) + (m[2][i] * v.z + m[3][i] * v.w);
    return r;
}
///@}

/// log2 lane by lane: exact at powers of two (log2(1) = 0), -inf at 0, NaN below 0 and for NaN,
/// +inf at +inf; elsewhere within about 2 ulp. x = 2^e m with m in [sqrt(1/2), sqrt(2)), and
/// ln m = 2 atanh(t), t = (m - 1) / (m + 1), by its series to t^9.
template <int N>
inline Lanes<N> log2(Lanes<N> x) {
    using I = detail::LaneInts<N>;
    const LaneMask<N> subnormal = x < std::numeric_limits<float>::min();
    const Lanes<N> scaled = select(subnormal, x * 8388608.0f, x);  // 2^23: into the normal range
    const I bits = detail::float_bits(scaled);
    I e = ((bits >> 23) & 0xff) - 127;
    Lanes<N> m = detail::bits_float<N>((bits & 0x7fffff) | 0x3f800000);  // [1, 2)
    const LaneMask<N> high = m > 1.41421356f;
    m = select(high, m * 0.5f, m);
    e = e - high.v - (subnormal.v & 23);  // a true mask lane is -1
    const Lanes<N> t = (m - 1.0f) / (m + 1.0f);
    const Lanes<N> t2 = t * t;
    const Lanes<N> ln_m =
        t * (2.0f + t2 * (0.666666667f + t2 * (0.4f + t2 * (0.285714286f + t2 * 0.222222222f))));
    Lanes<N> r = detail::to_float<N>(e) + ln_m * 1.44269504f;
    constexpr float inf = std::numeric_limits<float>::infinity();
    r = select(x == Lanes<N>(0.0f), Lanes<N>(-inf), r);
    r = select(x == Lanes<N>(inf), Lanes<N>(inf), r);
    r = select((x < 0.0f) | (x != x), Lanes<N>(std::numeric_limits<float>::quiet_NaN()), r);
    return r;
}

/// exp2 lane by lane: exact at integers, 0 below -150, +inf above 128, NaN for NaN; elsewhere
/// within about 2 ulp (gradual underflow included). 2^y = 2^n 2^f, n = y rounded, |f| <= 1/2,
/// 2^f by the Taylor series of e^(f ln 2) to f^7; 2^n applied in two halves so that neither
/// leaves the normal range.
template <int N>
inline Lanes<N> exp2(Lanes<N> y) {
    using I = detail::LaneInts<N>;
    const LaneMask<N> nan = y != y;
    Lanes<N> c = select(nan, Lanes<N>(0.0f), y);
    c = select(c < -151.0f, Lanes<N>(-151.0f), select(c > 129.0f, Lanes<N>(129.0f), c));
    const I n = __builtin_convertvector((c + select(c < 0.0f, Lanes<N>(-0.5f), Lanes<N>(0.5f))).v, I);  // rounded
    const Lanes<N> f = c - detail::to_float<N>(n);
    const Lanes<N> p =
        1.0f + f * (0.693147181f +
                    f * (0.240226507f +
                         f * (0.0555041087f +
                              f * (0.00961812911f + f * (0.00133335581f + f * (0.000154035304f + f * 1.52527338e-05f))))));
    const I half = n >> 1;
    Lanes<N> r = p * detail::power_of_two<N>(half) * detail::power_of_two<N>(n - half);
    r = select(nan, y, r);
    return r;
}

/// HLSL pow as GPUs compute it: exp2(y log2 x). A negative x gives NaN; pow(0, y > 0) = 0,
/// pow(x, 0) = 1 for x > 0, pow(0, 0) is NaN (0 x -inf), as D3D11's.
template <int N>
inline Lanes<N> pow(Lanes<N> x, Lanes<N> y) {
    return exp2(y * log2(x));
}
/// pow with one exponent for every lane.
template <int N>
inline Lanes<N> pow(Lanes<N> x, float y) {
    return pow(x, Lanes<N>(y));
}

}  // namespace tessera::pipeline
