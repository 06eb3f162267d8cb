// The fixed-function D3D11 tessellator (see tessellator.hpp).
//
// This is a port of the hardware part (CHWTessellator) of Microsoft's D3D11 reference
// tessellator, "Microsoft PIPE Fixed Function Tessellator Reference", as published in the
// DirectX-Specs repository and shipped in Mesa as src/gallium/auxiliary/tessellator/. It has
// been restructured (no member-state parity switching, no fixed-size global buffers, no
// macros, no type punning through pointers), but every arithmetic step - the 16.16 fixed
// point, the unsigned wrap-around, the rounding, the tables - is kept as the reference has it,
// so that the points and primitives, and their order, are bit-identical. Its licence:
//
//     Copyright (c) Microsoft Corporation
//
//     Permission is hereby granted, free of charge, to any person obtaining a copy of this
//     software and associated documentation files (the "Software"), to deal in the Software
//     without restriction, including without limitation the rights to use, copy, modify,
//     merge, publish, distribute, sublicense, and/or sell copies of the Software, and to
//     permit persons to whom the Software is furnished to do so, subject to the following
//     conditions:
//
//     The above copyright notice and this permission notice shall be included in all copies
//     or substantial portions of the Software.
//
//     THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,
//     INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A
//     PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT
//     HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF
//     CONTRACT, TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE
//     OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.
#include "pipeline/tessellator.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tessera::pipeline {
namespace {

// ------------------------------------------------------------------------------------------
// D3D-compliant float helpers (the reference's tess_isNaN, tess_flush, tess_fmin, tess_fmax)
// ------------------------------------------------------------------------------------------
constexpr std::uint32_t kSignBit = 0x80000000u;
constexpr std::uint32_t kExponentMask = 0x7f800000u;
constexpr std::uint32_t kMantissaMask = 0x007fffffu;
constexpr std::uint32_t kMinNormalizedFloat = 0x00800000u;

std::uint32_t float_bits(float f) { return std::bit_cast<std::uint32_t>(f); }

bool is_nan(float a) {
    const std::uint32_t i = float_bits(a);
    return (i & kExponentMask) == kExponentMask && (i & kMantissaMask) != 0;
}

// Denormals flush to a zero of the same sign.
float flush_denormal(float a) {
    const std::uint32_t i = float_bits(a);
    if ((i & ~kSignBit) < kMinNormalizedFloat) return std::bit_cast<float>(i & kSignBit);
    return a;
}

// IEEE 754R min: a NaN second operand yields the first; -0 < +0.
float d3d_min(float a, float b) {
    const float fa = flush_denormal(a);
    const float fb = flush_denormal(b);
    if (is_nan(fb)) return a;
    if (fa == 0 && fb == 0) return (float_bits(fa) & kSignBit) ? a : b;
    return fa < fb ? a : b;
}

// IEEE 754R max: a NaN second operand yields the first; +0 > -0.
float d3d_max(float a, float b) {
    const float fa = flush_denormal(a);
    const float fb = flush_denormal(b);
    if (is_nan(fb)) return a;
    if (fa == 0 && fb == 0) return (float_bits(fb) & kSignBit) ? a : b;
    return fa >= fb ? a : b;
}

// Clamps to [lower, upper]; NaN becomes lower, +inf upper.
float clamp_factor(float factor, float lower, float upper) {
    return d3d_min(upper, d3d_max(lower, factor));
}

// ------------------------------------------------------------------------------------------
// 16.16 unsigned fixed point
// ------------------------------------------------------------------------------------------
using Fxp = std::uint32_t;

constexpr int kFractionBits = 16;
constexpr Fxp kFractionMask = 0x0000ffffu;
constexpr Fxp kIntegerMask = 0x7fff0000u;
constexpr Fxp kOne = 1u << kFractionBits;
constexpr Fxp kOneThird = 0x00005555u;
constexpr Fxp kTwoThirds = 0x0000aaaau;
constexpr Fxp kOneHalf = 0x00008000u;

constexpr int kMaxTessFactor = 64;
constexpr float kMinOddFactor = 1.0f;
constexpr float kMaxOddFactor = 63.0f;
constexpr float kMinEvenFactor = 2.0f;
constexpr float kMaxEvenFactor = 64.0f;
constexpr float kMinIsolineDensity = 1.0f;
constexpr float kMaxIsolineDensity = 64.0f;
constexpr float kEpsilon = 0.0000152587890625f;  // 2^-16, the smallest positive fraction
constexpr float kMinOddFactorPlusHalfEpsilon = kMinOddFactor + kEpsilon / 2;

// 1 / n in 16.16 for n = 0..64 (entry 0 unused).
constexpr std::array<Fxp, kMaxTessFactor + 1> kFixedReciprocal = {
    0xffffffff,
    0x10000, 0x8000, 0x5555, 0x4000, 0x3333, 0x2aab, 0x2492, 0x2000,
    0x1c72,  0x199a, 0x1746, 0x1555, 0x13b1, 0x1249, 0x1111, 0x1000,
    0xf0f,   0xe39,  0xd79,  0xccd,  0xc31,  0xba3,  0xb21,  0xaab,
    0xa3d,   0x9d9,  0x97b,  0x925,  0x8d4,  0x889,  0x842,  0x800,
    0x7c2,   0x788,  0x750,  0x71c,  0x6eb,  0x6bd,  0x690,  0x666,
    0x63e,   0x618,  0x5f4,  0x5d1,  0x5b0,  0x591,  0x572,  0x555,
    0x539,   0x51f,  0x505,  0x4ec,  0x4d5,  0x4be,  0x4a8,  0x492,
    0x47e,   0x46a,  0x457,  0x444,  0x432,  0x421,  0x410,  0x400,
};

// float -> unsigned 15.16 with round-to-nearest-even, using integer operations only (the
// reference's floatToIDotF<15, 16, false>). NaN and negatives give 0, too large saturates.
Fxp float_to_fixed(float input) {
    constexpr int kIntegerBits = 15;
    constexpr int kMantissaBits = 23;
    constexpr int kExponentBias = 127;
    constexpr std::int32_t kHiddenBit = std::int32_t{1} << kMantissaBits;
    constexpr std::int32_t kMaxPositiveFloatBits = (kExponentBias + kIntegerBits) << kMantissaBits;

    const std::uint32_t raw = float_bits(input);
    const bool negative = (raw & kSignBit) != 0;
    const std::int32_t unbiased_exponent =
        static_cast<std::int32_t>((raw & kExponentMask) >> kMantissaBits) - kExponentBias;
    const std::int32_t as_int = static_cast<std::int32_t>(raw);

    if (unbiased_exponent == kExponentBias + 1 && (raw & kMantissaMask) != 0) return 0;  // NaN
    if (!negative && as_int >= kMaxPositiveFloatBits) return 0xffffffffu;  // saturate
    if (negative) return 0;                          // the unsigned format's minimum
    if (unbiased_exponent < -kFractionBits - 1) return 0;  // too small

    std::int32_t output = (as_int & static_cast<std::int32_t>(kMantissaMask)) | kHiddenBit;
    const std::int32_t extra_bits = kMantissaBits - kFractionBits - unbiased_exponent;
    if (extra_bits >= 0) {
        const std::int32_t lsb = std::int32_t{1} << extra_bits;  // last bit kept
        const std::int32_t extra_mask = lsb - 1;
        const std::int32_t half = lsb >> 1;
        if ((output & lsb) || (output & extra_mask) > half) output += half;  // nearest even
        output >>= extra_bits;
    } else {
        output <<= -extra_bits;
    }
    return static_cast<Fxp>(output);
}

float fixed_to_float(Fxp input) {
    return static_cast<float>(input >> kFractionBits) +
           static_cast<float>(input & kFractionMask) / static_cast<float>(1 << kFractionBits);
}

Fxp fixed_ceil(Fxp input) {
    if (input & kFractionMask) return (input & kIntegerMask) + kOne;
    return input;
}

Fxp fixed_floor(Fxp input) { return input & kIntegerMask; }

bool is_even(float input) { return (static_cast<int>(input) & 1) == 0; }

// The value without its most significant set bit (looking at the top byte that holds it).
int remove_msb(int val) {
    std::uint32_t check;
    if (val <= 0x0000ffff) {
        check = (val <= 0x000000ff) ? 0x00000080u : 0x00008000u;
    } else {
        check = (val <= 0x00ffffff) ? 0x00800000u : 0x80000000u;
    }
    const auto v = static_cast<std::uint32_t>(val);
    for (int i = 0; i < 8; ++i, check >>= 1) {
        if (v & check) return static_cast<int>(v & ~check);
    }
    return 0;
}

// ------------------------------------------------------------------------------------------
// One-dimensional point placement
// ------------------------------------------------------------------------------------------
enum class Parity { Even, Odd };

// Per-factor constants for placing points along one edge or axis.
struct FactorContext {
    Fxp inv_num_segments_on_floor = 0;
    Fxp inv_num_segments_on_ceil = 0;
    Fxp half_factor_fraction = 0;
    int num_half_factor_points = 0;
    int split_point_on_floor_half_factor = 0;
};

int num_points_for_factor(Fxp factor, Parity parity) {
    if (parity == Parity::Odd) {
        return static_cast<int>((fixed_ceil(kOneHalf + (factor + 1) / 2) * 2) >> kFractionBits);
    }
    return static_cast<int>((fixed_ceil((factor + 1) / 2) * 2) >> kFractionBits) + 1;
}

FactorContext compute_factor_context(Fxp factor, Parity parity) {
    const bool odd = parity == Parity::Odd;
    FactorContext ctx;
    Fxp half = (factor + 1) / 2;  // +1 rounds
    // half == 1/2 when the factor is 1 but the parity is even: pretend it is even.
    if (odd || half == kOneHalf) half += kOneHalf;
    const Fxp floor_half = fixed_floor(half);
    const Fxp ceil_half = fixed_ceil(half);
    ctx.half_factor_fraction = half - floor_half;
    ctx.num_half_factor_points = static_cast<int>(ceil_half >> kFractionBits);
    if (ceil_half == floor_half) {
        ctx.split_point_on_floor_half_factor = ctx.num_half_factor_points + 1;  // never reached
    } else if (odd) {
        if (floor_half == kOne) {
            ctx.split_point_on_floor_half_factor = 0;
        } else {
            ctx.split_point_on_floor_half_factor =
                (remove_msb(static_cast<int>((floor_half >> kFractionBits) - 1)) << 1) + 1;
        }
    } else {
        ctx.split_point_on_floor_half_factor =
            (remove_msb(static_cast<int>(floor_half >> kFractionBits)) << 1) + 1;
    }
    int num_floor_segments = static_cast<int>((floor_half * 2) >> kFractionBits);
    int num_ceil_segments = static_cast<int>((ceil_half * 2) >> kFractionBits);
    if (odd) {
        num_floor_segments -= 1;
        num_ceil_segments -= 1;
    }
    ctx.inv_num_segments_on_floor = kFixedReciprocal.at(static_cast<std::size_t>(num_floor_segments));
    ctx.inv_num_segments_on_ceil = kFixedReciprocal.at(static_cast<std::size_t>(num_ceil_segments));
    return ctx;
}

// Location in [0, 1] of point `point` along an edge. Only half an edge is computed; the other
// half mirrors it, which is what makes shared edges of neighbouring patches agree.
Fxp place_point_1d(const FactorContext& ctx, Parity parity, int point) {
    bool flip = false;
    if (point >= ctx.num_half_factor_points) {
        point = (ctx.num_half_factor_points << 1) - point;
        if (parity == Parity::Odd) point -= 1;
        flip = true;
    }
    if (point == ctx.num_half_factor_points) return kOneHalf;  // 16-bit math can't give 0.5
    const auto index_on_ceil = static_cast<std::uint32_t>(point);
    std::uint32_t index_on_floor = index_on_ceil;
    if (point > ctx.split_point_on_floor_half_factor) index_on_floor -= 1;
    // Both are <= 1/2, so the lerp below stays within 32 bits before the shift.
    const Fxp location_on_floor = index_on_floor * ctx.inv_num_segments_on_floor;
    const Fxp location_on_ceil = index_on_ceil * ctx.inv_num_segments_on_ceil;
    Fxp location = location_on_floor * (kOne - ctx.half_factor_fraction) +
                   location_on_ceil * ctx.half_factor_fraction;
    location = (location + kOneHalf) >> kFractionBits;  // round back to 16.16
    if (flip) location = kOne - location;
    return location;
}

// ------------------------------------------------------------------------------------------
// Factor processing
// ------------------------------------------------------------------------------------------
bool hw_integer(Partitioning p) { return p == Partitioning::Integer || p == Partitioning::Pow2; }

Parity original_parity(Partitioning p) {
    return p == Partitioning::FractionalOdd ? Parity::Odd : Parity::Even;  // integer: unused
}

struct Bounds {
    float lower;
    float upper;
};

Bounds factor_bounds(Partitioning p) {
    switch (p) {
        case Partitioning::FractionalEven: return {kMinEvenFactor, kMaxEvenFactor};
        case Partitioning::FractionalOdd: return {kMinOddFactor, kMaxOddFactor};
        case Partitioning::Integer:
        case Partitioning::Pow2: break;
    }
    return {kMinOddFactor, kMaxEvenFactor};
}

Parity integer_parity(float factor) { return is_even(factor) ? Parity::Even : Parity::Odd; }
// An inside factor of 1 is treated as even (a degenerate ring).
Parity integer_inside_parity(float factor) {
    return (is_even(factor) || factor == 1.0f) ? Parity::Even : Parity::Odd;
}

struct ProcessedQuad {
    std::array<Fxp, 4> outside{};
    std::array<Fxp, 2> inside{};
    std::array<Parity, 4> outside_parity{};
    std::array<Parity, 2> inside_parity{};
    std::array<FactorContext, 4> outside_ctx{};
    std::array<FactorContext, 2> inside_ctx{};
    bool culled = false;
    bool just_minimum = false;
    std::array<int, 4> num_points_outside{};
    std::array<int, 2> num_points_inside{};
    int inside_edge_point_base = 0;
    int num_points = 0;
};

struct ProcessedTri {
    std::array<Fxp, 3> outside{};
    Fxp inside = 0;
    std::array<Parity, 3> outside_parity{};
    Parity inside_parity = Parity::Even;
    std::array<FactorContext, 3> outside_ctx{};
    FactorContext inside_ctx{};
    bool culled = false;
    bool just_minimum = false;
    std::array<int, 3> num_points_outside{};
    int num_points_inside = 0;
    int inside_edge_point_base = 0;
    int num_points = 0;
};

struct ProcessedIsoline {
    Parity density_parity = Parity::Even;
    Parity detail_parity = Parity::Even;
    FactorContext density_ctx{};
    FactorContext detail_ctx{};
    bool culled = false;
    int num_points_per_line = 0;
    int num_lines = 0;
};

constexpr int U = 0;
constexpr int V = 1;

// A patch's factors as the tessellator uses them: clamped to the partitioning's range and, for
// integer partitioning, rounded up. They and the partitioning decide the whole pattern (the
// tessellation cache's key).
template <std::size_t Outside, std::size_t Inside>
struct RoundedFactors {
    bool culled = false;
    std::array<float, Outside> outside{};
    std::array<float, Inside> inside{};
};
using RoundedQuad = RoundedFactors<4, 2>;
using RoundedTri = RoundedFactors<3, 1>;

RoundedQuad round_quad(Partitioning partitioning, std::array<float, 4> outside, std::array<float, 2> inside) {
    RoundedQuad r;
    for (float f : outside) {
        if (!(f > 0)) {  // NaN culls too
            r.culled = true;
            return r;
        }
    }
    const bool integer = hw_integer(partitioning);
    Bounds bounds = factor_bounds(partitioning);
    for (float& f : outside) {
        f = clamp_factor(f, bounds.lower, bounds.upper);
        if (integer) f = std::ceil(f);
    }
    if (partitioning == Partitioning::FractionalOdd) {
        // If any factor will be > 1 after conversion to fixed point, force the inside factors
        // above 1 so that there is a "picture frame" ring.
        const auto above = [](float f) { return f > kMinOddFactorPlusHalfEpsilon; };
        if (std::any_of(outside.begin(), outside.end(), above) || above(inside[U]) ||
            above(inside[V])) {
            bounds.lower = kMinOddFactor + kEpsilon;
        }
    }
    for (float& f : inside) {
        f = clamp_factor(f, bounds.lower, bounds.upper);  // NaN -> lower
        if (integer) f = std::ceil(f);
    }
    r.outside = outside;
    r.inside = inside;
    return r;
}

ProcessedQuad process_quad(Partitioning partitioning, const RoundedQuad& rounded) {
    ProcessedQuad pf;
    pf.culled = rounded.culled;
    if (pf.culled) return pf;
    const bool integer = hw_integer(partitioning);
    const std::array<float, 4>& outside = rounded.outside;
    const std::array<float, 2>& inside = rounded.inside;
    if (integer) {
        for (int e = 0; e < 4; ++e) pf.outside_parity[e] = integer_parity(outside[e]);
        for (int a = 0; a < 2; ++a) pf.inside_parity[a] = integer_inside_parity(inside[a]);
    } else {
        pf.outside_parity.fill(original_parity(partitioning));
        pf.inside_parity.fill(original_parity(partitioning));
    }
    for (int e = 0; e < 4; ++e) pf.outside[e] = float_to_fixed(outside[e]);
    for (int a = 0; a < 2; ++a) pf.inside[a] = float_to_fixed(inside[a]);

    if (integer || partitioning == Partitioning::FractionalOdd) {
        const auto one = [](Fxp f) { return f == kOne; };
        if (std::all_of(pf.outside.begin(), pf.outside.end(), one) &&
            std::all_of(pf.inside.begin(), pf.inside.end(), one)) {
            pf.just_minimum = true;
            pf.num_points = 4;
            return pf;
        }
    }

    for (int e = 0; e < 4; ++e) {
        pf.outside_ctx[e] = compute_factor_context(pf.outside[e], pf.outside_parity[e]);
    }
    for (int a = 0; a < 2; ++a) {
        pf.inside_ctx[a] = compute_factor_context(pf.inside[a], pf.inside_parity[a]);
    }
    for (int e = 0; e < 4; ++e) {
        pf.num_points_outside[e] = num_points_for_factor(pf.outside[e], pf.outside_parity[e]);
        pf.num_points += pf.num_points_outside[e];
    }
    pf.num_points -= 4;
    for (int a = 0; a < 2; ++a) {
        const int n = num_points_for_factor(pf.inside[a], pf.inside_parity[a]);
        const int min_points = pf.inside_parity[a] == Parity::Odd ? 4 : 3;
        // max() allows degenerate transition regions when an inside factor is 1.
        pf.num_points_inside[a] = std::max(min_points, n);
    }
    pf.inside_edge_point_base = pf.num_points;
    pf.num_points += (pf.num_points_inside[U] - 2) * (pf.num_points_inside[V] - 2);
    return pf;
}

RoundedTri round_tri(Partitioning partitioning, std::array<float, 3> outside, float inside) {
    RoundedTri r;
    for (float f : outside) {
        if (!(f > 0)) {
            r.culled = true;
            return r;
        }
    }
    const bool integer = hw_integer(partitioning);
    Bounds bounds = factor_bounds(partitioning);
    for (float& f : outside) {
        f = clamp_factor(f, bounds.lower, bounds.upper);
        if (integer) f = std::ceil(f);
    }
    if (partitioning == Partitioning::FractionalOdd) {
        // Unlike the quad, the single inside factor is not part of this test.
        const auto above = [](float f) { return f > kMinOddFactorPlusHalfEpsilon; };
        if (std::any_of(outside.begin(), outside.end(), above)) {
            bounds.lower = kMinOddFactor + kEpsilon;
        }
    }
    inside = clamp_factor(inside, bounds.lower, bounds.upper);
    if (integer) inside = std::ceil(inside);
    r.outside = outside;
    r.inside[0] = inside;
    return r;
}

ProcessedTri process_tri(Partitioning partitioning, const RoundedTri& rounded) {
    ProcessedTri pf;
    pf.culled = rounded.culled;
    if (pf.culled) return pf;
    const bool integer = hw_integer(partitioning);
    const std::array<float, 3>& outside = rounded.outside;
    const float inside = rounded.inside[0];
    if (integer) {
        for (int e = 0; e < 3; ++e) pf.outside_parity[e] = integer_parity(outside[e]);
        pf.inside_parity = integer_inside_parity(inside);
    } else {
        pf.outside_parity.fill(original_parity(partitioning));
        pf.inside_parity = original_parity(partitioning);
    }
    for (int e = 0; e < 3; ++e) pf.outside[e] = float_to_fixed(outside[e]);
    pf.inside = float_to_fixed(inside);

    if (integer || partitioning == Partitioning::FractionalOdd) {
        if (pf.inside == kOne && pf.outside[0] == kOne && pf.outside[1] == kOne &&
            pf.outside[2] == kOne) {
            pf.just_minimum = true;
            pf.num_points = 3;
            return pf;
        }
    }

    for (int e = 0; e < 3; ++e) {
        pf.outside_ctx[e] = compute_factor_context(pf.outside[e], pf.outside_parity[e]);
    }
    pf.inside_ctx = compute_factor_context(pf.inside, pf.inside_parity);
    for (int e = 0; e < 3; ++e) {
        pf.num_points_outside[e] = num_points_for_factor(pf.outside[e], pf.outside_parity[e]);
        pf.num_points += pf.num_points_outside[e];
    }
    pf.num_points -= 3;
    const bool inside_odd = pf.inside_parity == Parity::Odd;
    pf.num_points_inside =
        std::max(inside_odd ? 4 : 3, num_points_for_factor(pf.inside, pf.inside_parity));
    pf.inside_edge_point_base = pf.num_points;
    const int rings = (pf.num_points_inside >> 1) - 1;
    pf.num_points += inside_odd ? 3 * (rings * (rings + 1) - rings) : 3 * (rings * (rings + 1)) + 1;
    return pf;
}

ProcessedIsoline process_isoline(Partitioning partitioning, float density, float detail) {
    ProcessedIsoline pf;
    if (!(density > 0) || !(detail > 0)) {
        pf.culled = true;
        return pf;
    }
    const Bounds bounds = factor_bounds(partitioning);
    density = clamp_factor(density, kMinIsolineDensity, kMaxIsolineDensity);
    detail = clamp_factor(detail, bounds.lower, bounds.upper);
    if (hw_integer(partitioning)) {
        detail = std::ceil(detail);
        pf.detail_parity = integer_parity(detail);
    } else {
        pf.detail_parity = original_parity(partitioning);
    }
    const Fxp fixed_detail = float_to_fixed(detail);
    pf.detail_ctx = compute_factor_context(fixed_detail, pf.detail_parity);
    pf.num_points_per_line = num_points_for_factor(fixed_detail, pf.detail_parity);

    // The density is always integer-partitioned.
    density = std::ceil(density);
    pf.density_parity = integer_parity(density);
    const Fxp fixed_density = float_to_fixed(density);
    pf.density_ctx = compute_factor_context(fixed_density, pf.density_parity);
    pf.num_lines = num_points_for_factor(fixed_density, pf.density_parity) - 1;  // no line at v = 1
    return pf;
}

// ------------------------------------------------------------------------------------------
// Point and connectivity generation for one patch
// ------------------------------------------------------------------------------------------
enum class Diagonals { InsideToOutside, InsideToOutsideExceptMiddle, Mirrored };

// Stitching works on two rows of increasing indices; these remap indices when a row wraps
// around the end of a ring or runs backwards (the reference's two index patch contexts).
struct IndexPatch {
    int inside_delta = 0;
    int inside_bad = 0;
    int inside_replacement = 0;
    int outside_patch_base = 0;
    int outside_delta = 0;
    int outside_bad = 0;
    int outside_replacement = 0;
};

struct IndexInversion {
    int base_to_invert = 0;
    int inversion_end = 0;
    int corner_bad = -1;
    int corner_replacement = -1;
};

class PatchBuilder {
public:
    PatchBuilder(Domain domain, OutputTopology topology, TessellatorOutput& out)
        : tri_(domain == Domain::Tri),
          clockwise_(topology == OutputTopology::TriangleCW),
          topology_(topology),
          points_(out.points),
          indices_(out.indices) {}

    void quad(const ProcessedQuad& pf);
    void tri(const ProcessedTri& pf);
    void isoline(const ProcessedIsoline& pf);

private:
    void define_point(Fxp u, Fxp v) {
        const float fu = fixed_to_float(u);
        const float fv = fixed_to_float(v);
        points_.emplace_back(fu, fv, tri_ ? 1.0f - fu - fv : 0.0f);
    }
    void define_index(int index) {
        index = patch_index(index);
        indices_.push_back(static_cast<std::uint32_t>(index));
    }
    // Takes a triangle that is clockwise in the reference's sense; stores it CW or CCW.
    void define_clockwise_triangle(int i0, int i1, int i2) {
        define_index(i0);
        if (clockwise_) {
            define_index(i1);
            define_index(i2);
        } else {
            define_index(i2);
            define_index(i1);
        }
    }
    void dump_all_points() {
        for (std::size_t p = 0; p < points_.size(); ++p) define_index(static_cast<int>(p));
    }
    int patch_index(int index) const;
    void stitch_regular(bool trapezoid, Diagonals diagonals, int num_inside_edge_points,
                        int inside_point, int outside_point);
    void stitch_transition(int inside_point, int inside_num_half_points, Parity inside_parity,
                           int outside_point, int outside_num_half_points, Parity outside_parity);
    void expect_indices(std::size_t expected) const {
        if (indices_.size() != expected) {
            throw std::logic_error("tessellator: internal error, stitching wrote " +
                                   std::to_string(indices_.size()) + " indices, expected " +
                                   std::to_string(expected));
        }
    }
    void expect_points(int expected) const {
        if (points_.size() != static_cast<std::size_t>(expected)) {
            throw std::logic_error("tessellator: internal error, generated " +
                                   std::to_string(points_.size()) + " points, expected " +
                                   std::to_string(expected));
        }
    }

    void quad_points(const ProcessedQuad& pf);
    void quad_connectivity(const ProcessedQuad& pf);
    void tri_points(const ProcessedTri& pf);
    void tri_connectivity(const ProcessedTri& pf);

    bool tri_;
    bool clockwise_;
    OutputTopology topology_;
    std::vector<glm::vec3>& points_;
    std::vector<std::uint32_t>& indices_;
    bool use_patch_ = false;
    bool use_inversion_ = false;
    IndexPatch patch_;
    IndexInversion inversion_;
};

int PatchBuilder::patch_index(int index) const {
    if (use_patch_) {
        if (index >= patch_.outside_patch_base) {  // remapped outside indices follow inside ones
            return index == patch_.outside_bad ? patch_.outside_replacement
                                               : index + patch_.outside_delta;
        }
        return index == patch_.inside_bad ? patch_.inside_replacement : index + patch_.inside_delta;
    }
    if (use_inversion_) {
        if (index >= inversion_.base_to_invert) {
            return index == inversion_.corner_bad ? inversion_.corner_replacement
                                                  : inversion_.inversion_end - index;
        }
        if (index == inversion_.corner_bad) return inversion_.corner_replacement;
    }
    return index;
}

void PatchBuilder::stitch_regular(bool trapezoid, Diagonals diagonals, int num_inside_edge_points,
                                  int inside_point, int outside_point) {
    if (trapezoid) {
        define_clockwise_triangle(outside_point, outside_point + 1, inside_point);
        ++outside_point;
    }
    int p = 0;
    switch (diagonals) {
        case Diagonals::InsideToOutside:
            // Diagonals pointing from the inside edge forward towards the outside edge.
            for (p = 0; p < num_inside_edge_points - 1; ++p) {
                define_clockwise_triangle(inside_point, outside_point, outside_point + 1);
                define_clockwise_triangle(inside_point, outside_point + 1, inside_point + 1);
                ++inside_point;
                ++outside_point;
            }
            break;
        case Diagonals::InsideToOutsideExceptMiddle:  // assumes odd tessellation
            for (p = 0; p < num_inside_edge_points / 2 - 1; ++p) {  // first half
                define_clockwise_triangle(outside_point, outside_point + 1, inside_point);
                define_clockwise_triangle(inside_point, outside_point + 1, inside_point + 1);
                ++inside_point;
                ++outside_point;
            }
            // middle
            define_clockwise_triangle(outside_point, inside_point + 1, inside_point);
            define_clockwise_triangle(outside_point, outside_point + 1, inside_point + 1);
            ++inside_point;
            ++outside_point;
            p += 2;
            for (; p < num_inside_edge_points; ++p) {  // second half
                define_clockwise_triangle(outside_point, outside_point + 1, inside_point);
                define_clockwise_triangle(inside_point, outside_point + 1, inside_point + 1);
                ++inside_point;
                ++outside_point;
            }
            break;
        case Diagonals::Mirrored:
            // First half: diagonals from the outside of the outside edge to the inside of the
            // inside edge; second half the other way.
            for (p = 0; p < num_inside_edge_points / 2; ++p) {
                define_clockwise_triangle(outside_point, inside_point + 1, inside_point);
                define_clockwise_triangle(outside_point, outside_point + 1, inside_point + 1);
                ++inside_point;
                ++outside_point;
            }
            for (; p < num_inside_edge_points - 1; ++p) {
                define_clockwise_triangle(inside_point, outside_point, outside_point + 1);
                define_clockwise_triangle(inside_point, outside_point + 1, inside_point + 1);
                ++inside_point;
                ++outside_point;
            }
            break;
    }
    if (trapezoid) define_clockwise_triangle(outside_point, outside_point + 1, inside_point);
}

// Stitches two rows of points with arbitrary factors, in the ruler-function split order.
void PatchBuilder::stitch_transition(int inside_point, int inside_num_half_points,
                                     Parity inside_parity, int outside_point,
                                     int outside_num_half_points, Parity outside_parity) {
    // Where vertex i ends up on the half edge at the maximum tessellation, given the
    // ruler-function split order (odd factors up to 65, even up to 64).
    static constexpr std::array<int, 33> kFinalPointPosition = {
        0, 32, 16, 8, 17, 4, 18, 9, 19, 2, 20, 10, 21, 5, 22, 11, 23,
        1, 24, 12, 25, 6, 26, 13, 27, 3, 28, 14, 29, 7, 30, 15, 31};
    // First and last entries of the table above that are below a given half factor (the
    // entries for 0 and 1 skip the loop).
    static constexpr std::array<int, 33> kLoopStart = {
        1, 1, 17, 9, 9, 5, 5, 5, 5, 3, 3, 3, 3, 3, 3, 3, 3,
        2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2};
    static constexpr std::array<int, 33> kLoopEnd = {
        0, 0, 17, 17, 25, 25, 25, 25, 29, 29, 29, 29, 29, 29, 29, 29, 31,
        31, 31, 31, 31, 31, 31, 31, 31, 31, 31, 31, 31, 31, 31, 31, 32};

    if (inside_parity == Parity::Odd) inside_num_half_points -= 1;
    if (outside_parity == Parity::Odd) outside_num_half_points -= 1;
    const auto in_half = static_cast<std::size_t>(inside_num_half_points);
    const auto out_half = static_cast<std::size_t>(outside_num_half_points);
    const int i_start = std::min(kLoopStart.at(in_half), kLoopStart.at(out_half));
    const int i_end = std::max(kLoopEnd.at(in_half), kLoopEnd.at(out_half));

    const auto advance_outside = [&] {
        define_clockwise_triangle(outside_point, outside_point + 1, inside_point);
        ++outside_point;
    };
    const auto advance_inside = [&] {
        define_clockwise_triangle(inside_point, outside_point, inside_point + 1);
        ++inside_point;
    };

    // First half.
    if (kFinalPointPosition[0] < outside_num_half_points) advance_outside();
    for (int i = i_start; i <= i_end; ++i) {
        const int position = kFinalPointPosition[static_cast<std::size_t>(i)];
        if (position < inside_num_half_points) advance_inside();
        if (position < outside_num_half_points) advance_outside();
    }

    // The middle.
    if (inside_parity != outside_parity || inside_parity == Parity::Odd) {
        if (inside_parity == outside_parity) {  // quad in the middle
            define_clockwise_triangle(inside_point, outside_point, inside_point + 1);
            define_clockwise_triangle(inside_point + 1, outside_point, outside_point + 1);
            ++inside_point;
            ++outside_point;
        } else if (inside_parity == Parity::Even) {  // triangle pointing inside
            define_clockwise_triangle(inside_point, outside_point, outside_point + 1);
            ++outside_point;
        } else {  // triangle pointing outside
            define_clockwise_triangle(inside_point, outside_point, inside_point + 1);
            ++inside_point;
        }
    }

    // Second half.
    for (int i = i_end; i >= i_start; --i) {
        const int position = kFinalPointPosition[static_cast<std::size_t>(i)];
        if (position < outside_num_half_points) advance_outside();
        if (position < inside_num_half_points) advance_inside();
    }
    if (kFinalPointPosition[0] < outside_num_half_points) advance_outside();
}

// ---- quad ----------------------------------------------------------------------------------
void PatchBuilder::quad(const ProcessedQuad& pf) {
    if (pf.just_minimum) {
        define_point(0, 0);
        define_point(kOne, 0);
        define_point(kOne, kOne);
        define_point(0, kOne);
        if (topology_ == OutputTopology::Point) {
            dump_all_points();
        } else {
            define_clockwise_triangle(0, 1, 3);
            define_clockwise_triangle(1, 2, 3);
        }
        return;
    }
    quad_points(pf);
    expect_points(pf.num_points);
    if (topology_ == OutputTopology::Point) {
        dump_all_points();
        return;
    }
    quad_connectivity(pf);
}

void PatchBuilder::quad_points(const ProcessedQuad& pf) {
    // Outer ring, clockwise from (u, v) = (0, 1); each edge leaves out its end point, which
    // starts the next edge.
    for (int edge = 0; edge < 4; ++edge) {
        const bool along_u = (edge & 1) != 0;
        const int end_point = pf.num_points_outside[edge] - 1;
        for (int p = 0; p < end_point; ++p) {
            const int q = (edge == 1 || edge == 2) ? p : end_point - p;  // reversed on 0 and 3
            const Fxp param = place_point_1d(pf.outside_ctx[edge], pf.outside_parity[edge], q);
            if (along_u) {
                define_point(param, edge == 3 ? kOne : 0);
            } else {
                define_point(edge == 2 ? kOne : 0, param);
            }
        }
    }

    // Inner rings, clockwise from (0, 1), spiralling towards the centre.
    const int num_rings = std::min(pf.num_points_inside[U], pf.num_points_inside[V]) >> 1;
    for (int ring = 1; ring < num_rings; ++ring) {
        const int start_point = ring;
        const std::array<int, 2> end_point = {pf.num_points_inside[U] - 1 - start_point,
                                              pf.num_points_inside[V] - 1 - start_point};
        for (int edge = 0; edge < 4; ++edge) {
            const int perp_axis = edge & 1;
            const int axis = (edge + 1) & 1;
            const int perp_point = edge < 2 ? start_point : end_point[perp_axis];
            const Fxp perp = place_point_1d(pf.inside_ctx[perp_axis], pf.inside_parity[perp_axis],
                                            perp_point);
            for (int p = start_point; p < end_point[axis]; ++p) {
                const int q = (edge == 1 || edge == 2) ? p : end_point[axis] - (p - start_point);
                const Fxp param = place_point_1d(pf.inside_ctx[axis], pf.inside_parity[axis], q);
                if (axis) {
                    define_point(perp, param);
                } else {
                    define_point(param, perp);
                }
            }
        }
    }

    // With an even inside factor the innermost "ring" is degenerate: a row of points.
    if (pf.num_points_inside[U] > pf.num_points_inside[V] && pf.inside_parity[V] == Parity::Even) {
        const int start_point = num_rings;
        const int end_point = pf.num_points_inside[U] - 1 - start_point;
        for (int p = start_point; p <= end_point; ++p) {
            define_point(place_point_1d(pf.inside_ctx[U], pf.inside_parity[U], p), kOneHalf);
        }
    } else if (pf.num_points_inside[V] >= pf.num_points_inside[U] &&
               pf.inside_parity[U] == Parity::Even) {
        const int start_point = num_rings;
        const int end_point = pf.num_points_inside[V] - 1 - start_point;
        for (int p = end_point; p >= start_point; --p) {
            define_point(kOneHalf, place_point_1d(pf.inside_ctx[V], pf.inside_parity[V], p));
        }
    }
}

void PatchBuilder::quad_connectivity(const ProcessedQuad& pf) {
    const int n_u = pf.num_points_inside[U];
    const int n_v = pf.num_points_inside[V];
    // +1 so that even tessellation includes the centre point.
    const std::array<int, 2> rows_to_center = {(n_u + 1) >> 1, (n_v + 1) >> 1};
    const int num_rings = std::min(rows_to_center[U], rows_to_center[V]);
    // Even partitioning makes a degenerate row of points, an exception to the point order.
    const std::array<int, 2> degenerate_ring = {
        pf.inside_parity[V] == Parity::Even ? rows_to_center[V] - 1 : -1,
        pf.inside_parity[U] == Parity::Even ? rows_to_center[U] - 1 : -1};

    std::array<const FactorContext*, 4> outside_ctx = {&pf.outside_ctx[0], &pf.outside_ctx[1],
                                                       &pf.outside_ctx[2], &pf.outside_ctx[3]};
    std::array<Parity, 4> outside_parity = pf.outside_parity;
    std::array<int, 4> num_points_outside = pf.num_points_outside;

    int inside_base = pf.inside_edge_point_base;
    int outside_base = 0;
    for (int ring = 1; ring < num_rings; ++ring) {
        const std::array<int, 2> num_points_inside = {n_u - 2 * ring, n_v - 2 * ring};
        const int edge0_inside_base = inside_base;
        const int edge0_outside_base = outside_base;
        for (int edge = 0; edge < 4; ++edge) {
            const int axis = (edge + 1) & 1;
            const int num_triangles = num_points_inside[axis] + num_points_outside[edge] - 2;
            int inside_offset = inside_base;
            int outside_offset = outside_base;
            if (edge == 3) {
                // Make Stitch see two increasing rows although the rings have wrapped around:
                // the last point of each ring is really its first.
                if (ring == degenerate_ring[axis]) {
                    inversion_.base_to_invert = inside_base + 1;
                    inversion_.corner_bad = outside_base + num_points_outside[edge] - 1;
                    inversion_.corner_replacement = edge0_outside_base;
                    inversion_.inversion_end = (inversion_.base_to_invert << 1) - 1;
                    inside_offset = inversion_.base_to_invert;
                    use_inversion_ = true;
                } else {
                    patch_.inside_delta = inside_base;
                    patch_.inside_bad = num_points_inside[axis] - 1;
                    patch_.inside_replacement = edge0_inside_base;
                    patch_.outside_patch_base = patch_.inside_bad + 1;
                    patch_.outside_delta = outside_base - patch_.outside_patch_base;
                    patch_.outside_bad = patch_.outside_patch_base + num_points_outside[edge] - 1;
                    patch_.outside_replacement = edge0_outside_base;
                    inside_offset = 0;
                    outside_offset = patch_.outside_patch_base;
                    use_patch_ = true;
                }
            } else if (edge == 2 && ring == degenerate_ring[axis]) {
                inversion_.base_to_invert = inside_base;
                inversion_.corner_bad = -1;
                inversion_.corner_replacement = -1;
                inversion_.inversion_end = inversion_.base_to_invert << 1;
                inside_offset = inversion_.base_to_invert;
                use_inversion_ = true;
            }
            const std::size_t expected = indices_.size() + static_cast<std::size_t>(num_triangles) * 3;
            if (ring == 1) {
                stitch_transition(inside_offset, pf.inside_ctx[axis].num_half_factor_points,
                                  pf.inside_parity[axis], outside_offset,
                                  outside_ctx[edge]->num_half_factor_points, outside_parity[edge]);
            } else {
                stitch_regular(true, Diagonals::Mirrored, num_points_inside[axis], inside_offset,
                               outside_offset);
            }
            use_patch_ = false;
            use_inversion_ = false;
            expect_indices(expected);
            outside_base += num_points_outside[edge] - 1;
            if (edge == 2 && ring == degenerate_ring[axis]) {
                inside_base -= num_points_inside[axis] - 1;
            } else {
                inside_base += num_points_inside[axis] - 1;
            }
            num_points_outside[edge] = num_points_inside[axis];
        }
        if (ring == 1) {
            for (int edge = 0; edge < 4; ++edge) {
                outside_ctx[edge] = &pf.inside_ctx[edge & 1];
                outside_parity[edge] = pf.inside_parity[edge & 1];
            }
        }
    }

    // The centre: a row of quads when odd. Its diagonals may be asymmetric about the centre.
    if (n_u > n_v && pf.inside_parity[V] == Parity::Odd) {
        const int strip_quads = (((n_u >> 1) - (n_v >> 1)) << 1) +
                                (pf.inside_parity[U] == Parity::Even ? 2 : 1);
        inversion_.base_to_invert = outside_base + strip_quads + 2;
        inversion_.corner_bad = inversion_.base_to_invert;
        inversion_.corner_replacement = outside_base;
        inversion_.inversion_end = inversion_.base_to_invert + inversion_.base_to_invert + strip_quads;
        use_inversion_ = true;
        const std::size_t expected = indices_.size() + static_cast<std::size_t>(strip_quads) * 6;
        stitch_regular(false, Diagonals::InsideToOutside, strip_quads + 1,
                       inversion_.base_to_invert, outside_base + 1);
        use_inversion_ = false;
        expect_indices(expected);
    } else if (n_v >= n_u && pf.inside_parity[U] == Parity::Odd) {
        const int strip_quads = (((n_v >> 1) - (n_u >> 1)) << 1) +
                                (pf.inside_parity[V] == Parity::Even ? 2 : 1);
        inversion_.base_to_invert = outside_base + strip_quads + 1;
        inversion_.corner_bad = -1;
        inversion_.inversion_end = inversion_.base_to_invert + inversion_.base_to_invert + strip_quads;
        use_inversion_ = true;
        const Diagonals diagonals = pf.inside_parity[V] == Parity::Even
                                        ? Diagonals::InsideToOutside
                                        : Diagonals::InsideToOutsideExceptMiddle;
        const std::size_t expected = indices_.size() + static_cast<std::size_t>(strip_quads) * 6;
        stitch_regular(false, diagonals, strip_quads + 1, inversion_.base_to_invert, outside_base);
        use_inversion_ = false;
        expect_indices(expected);
    }
}

// ---- tri -----------------------------------------------------------------------------------
void PatchBuilder::tri(const ProcessedTri& pf) {
    if (pf.just_minimum) {
        define_point(0, kOne);  // v = 1, the start of the u = 0 edge
        define_point(0, 0);     // w = 1, the start of the v = 0 edge
        define_point(kOne, 0);  // u = 1, the start of the w = 0 edge
        if (topology_ == OutputTopology::Point) {
            dump_all_points();
        } else {
            define_clockwise_triangle(0, 1, 2);
        }
        return;
    }
    tri_points(pf);
    expect_points(pf.num_points);
    if (topology_ == OutputTopology::Point) {
        dump_all_points();
        return;
    }
    tri_connectivity(pf);
}

void PatchBuilder::tri_points(const ProcessedTri& pf) {
    // Outer ring, clockwise from v = 1 along the u = 0 edge (VW), then WU, then UV.
    for (int edge = 0; edge < 3; ++edge) {
        const bool increasing = (edge & 1) != 0;  // edge 1 has u increasing; 0 and 2 reverse
        const int end_point = pf.num_points_outside[edge] - 1;
        for (int p = 0; p < end_point; ++p) {
            const int q = increasing ? p : end_point - p;
            const Fxp param = place_point_1d(pf.outside_ctx[edge], pf.outside_parity[edge], q);
            if (edge == 0) {
                define_point(0, param);
            } else {
                define_point(param, edge == 2 ? kOne - param : 0);
            }
        }
    }

    // Inner rings, clockwise, spiralling in.
    const int num_rings = pf.num_points_inside >> 1;
    for (int ring = 1; ring < num_rings; ++ring) {
        const int start_point = ring;
        const int end_point = pf.num_points_inside - 1 - start_point;
        for (int edge = 0; edge < 3; ++edge) {
            const bool increasing = (edge & 1) != 0;
            Fxp perp = place_point_1d(pf.inside_ctx, pf.inside_parity, start_point);
            perp *= kTwoThirds;  // to the right size in barycentric space (cannot overflow)
            perp = (perp + kOneHalf) >> kFractionBits;
            // The edge-parallel parameters move at half the rate as they are pushed inwards.
            constexpr std::uint32_t kDeriv = 2;
            const Fxp shift = (perp + 1) / kDeriv;
            for (int p = start_point; p < end_point; ++p) {
                const int q = increasing ? p : end_point - (p - start_point);
                const Fxp param = place_point_1d(pf.inside_ctx, pf.inside_parity, q);
                switch (edge) {
                    case 0: define_point(perp, param - shift); break;  // u constant
                    case 1: define_point(param - shift, perp); break;  // v constant
                    default: define_point(param - shift, kOne - (param - shift) - perp); break;
                }
            }
        }
    }
    if (pf.inside_parity != Parity::Odd) define_point(kOneThird, kOneThird);  // the centre
}

void PatchBuilder::tri_connectivity(const ProcessedTri& pf) {
    const int num_rings = (pf.num_points_inside + 1) >> 1;  // +1: even includes the centre
    std::array<const FactorContext*, 3> outside_ctx = {&pf.outside_ctx[0], &pf.outside_ctx[1],
                                                       &pf.outside_ctx[2]};
    std::array<Parity, 3> outside_parity = pf.outside_parity;
    std::array<int, 3> num_points_outside = pf.num_points_outside;

    int inside_base = pf.inside_edge_point_base;
    int outside_base = 0;
    for (int ring = 1; ring < num_rings; ++ring) {
        const int num_points_inside = pf.num_points_inside - 2 * ring;
        const int edge0_inside_base = inside_base;
        const int edge0_outside_base = outside_base;
        for (int edge = 0; edge < 3; ++edge) {
            const int num_triangles = num_points_inside + num_points_outside[edge] - 2;
            int inside_offset = inside_base;
            int outside_offset = outside_base;
            if (edge == 2) {
                patch_.inside_delta = inside_base;
                patch_.inside_bad = num_points_inside - 1;
                patch_.inside_replacement = edge0_inside_base;
                patch_.outside_patch_base = patch_.inside_bad + 1;
                patch_.outside_delta = outside_base - patch_.outside_patch_base;
                patch_.outside_bad = patch_.outside_patch_base + num_points_outside[edge] - 1;
                patch_.outside_replacement = edge0_outside_base;
                use_patch_ = true;
                inside_offset = 0;
                outside_offset = patch_.outside_patch_base;
            }
            const std::size_t expected = indices_.size() + static_cast<std::size_t>(num_triangles) * 3;
            if (ring == 1) {
                stitch_transition(inside_offset, pf.inside_ctx.num_half_factor_points,
                                  pf.inside_parity, outside_offset,
                                  outside_ctx[edge]->num_half_factor_points, outside_parity[edge]);
            } else {
                stitch_regular(true, Diagonals::Mirrored, num_points_inside, inside_offset,
                               outside_offset);
            }
            use_patch_ = false;
            expect_indices(expected);
            outside_base += num_points_outside[edge] - 1;
            inside_base += num_points_inside - 1;
            num_points_outside[edge] = num_points_inside;
        }
        if (ring == 1) {
            for (int edge = 0; edge < 3; ++edge) {
                outside_ctx[edge] = &pf.inside_ctx;
                outside_parity[edge] = pf.inside_parity;
            }
        }
    }
    if (pf.inside_parity == Parity::Odd) {  // the centre: a single triangle
        define_clockwise_triangle(outside_base, outside_base + 1, outside_base + 2);
    }
}

// ---- isoline -------------------------------------------------------------------------------
void PatchBuilder::isoline(const ProcessedIsoline& pf) {
    for (int line = 0; line < pf.num_lines; ++line) {
        const Fxp v = place_point_1d(pf.density_ctx, pf.density_parity, line);
        for (int point = 0; point < pf.num_points_per_line; ++point) {
            define_point(place_point_1d(pf.detail_ctx, pf.detail_parity, point), v);
        }
    }
    if (topology_ == OutputTopology::Point) {
        dump_all_points();
        return;
    }
    int offset = 0;
    for (int line = 0; line < pf.num_lines; ++line) {
        for (int point = 0; point < pf.num_points_per_line; ++point) {
            if (point > 0) {
                define_index(offset - 1);
                define_index(offset);
            }
            ++offset;
        }
    }
}

std::string factor_list(std::span<const float> factors) {
    std::string text;
    for (std::size_t i = 0; i < factors.size(); ++i) {
        if (i) text += ", ";
        text += std::to_string(factors[i]);
    }
    return "[" + text + "]";
}

void validate(Domain domain, Partitioning partitioning, OutputTopology topology,
              std::span<const float> outer, std::span<const float> inner) {
    // Per patch: the names become strings only for a message.
    const std::string_view domain_name = to_string(domain);  // throws for an invalid enum value
    (void)to_string(partitioning);
    const std::string_view topology_name = to_string(topology);
    if (outer.size() != outer_factor_count(domain)) {
        throw std::invalid_argument("tessellate: the " + std::string(domain_name) + " domain takes " +
                                    std::to_string(outer_factor_count(domain)) +
                                    " outer factors, got " + std::to_string(outer.size()) + " " +
                                    factor_list(outer));
    }
    if (inner.size() != inner_factor_count(domain)) {
        throw std::invalid_argument("tessellate: the " + std::string(domain_name) + " domain takes " +
                                    std::to_string(inner_factor_count(domain)) +
                                    " inner factors, got " + std::to_string(inner.size()) + " " +
                                    factor_list(inner));
    }
    if (!topology_valid_for_domain(domain, topology)) {
        throw std::invalid_argument(
            "tessellate: output topology '" + std::string(topology_name) + "' is not valid for the " +
            std::string(domain_name) + " domain (D3D11 allows " +
            (domain == Domain::Isoline ? "point or line" : "point, triangle_cw or triangle_ccw") +
            ")");
    }
}

}  // namespace

void tessellate(Domain domain, Partitioning partitioning, OutputTopology topology,
                std::span<const float> outer, std::span<const float> inner,
                TessellatorOutput& out) {
    validate(domain, partitioning, topology, outer, inner);
    out.points.clear();
    out.indices.clear();
    out.culled = false;
    PatchBuilder builder(domain, topology, out);
    switch (domain) {
        case Domain::Quad: {
            const ProcessedQuad pf = process_quad(
                partitioning, round_quad(partitioning, {outer[0], outer[1], outer[2], outer[3]}, {inner[0], inner[1]}));
            out.culled = pf.culled;
            if (!pf.culled) builder.quad(pf);
            break;
        }
        case Domain::Tri: {
            const ProcessedTri pf =
                process_tri(partitioning, round_tri(partitioning, {outer[0], outer[1], outer[2]}, inner[0]));
            out.culled = pf.culled;
            if (!pf.culled) builder.tri(pf);
            break;
        }
        case Domain::Isoline: {
            const ProcessedIsoline pf = process_isoline(partitioning, outer[0], outer[1]);
            out.culled = pf.culled;
            if (!pf.culled) builder.isoline(pf);
            break;
        }
    }
}

TessellatorOutput tessellate(Domain domain, Partitioning partitioning, OutputTopology topology,
                             std::span<const float> outer, std::span<const float> inner) {
    TessellatorOutput out;
    tessellate(domain, partitioning, topology, outer, inner, out);
    return out;
}

namespace {

std::uint32_t bits_of(float f) { return std::bit_cast<std::uint32_t>(f); }

// The pattern's key: the factors as round_quad and round_tri leave them (an isoline's as given:
// exact, if less often shared).
TessellationCache::Key pattern_key(Domain domain, Partitioning partitioning, OutputTopology topology,
                                   std::span<const float> outer, std::span<const float> inner) {
    TessellationCache::Key key;
    key.domain = std::uint8_t(domain);
    key.partitioning = std::uint8_t(partitioning);
    key.topology = std::uint8_t(topology);
    const auto take = [&key](const auto& rounded) {
        key.culled = rounded.culled;
        if (rounded.culled) return;
        std::size_t k = 0;
        for (float f : rounded.outside) key.factors[k++] = bits_of(f);
        for (float f : rounded.inside) key.factors[k++] = bits_of(f);
    };
    switch (domain) {
        case Domain::Quad:
            take(round_quad(partitioning, {outer[0], outer[1], outer[2], outer[3]}, {inner[0], inner[1]}));
            break;
        case Domain::Tri: take(round_tri(partitioning, {outer[0], outer[1], outer[2]}, inner[0])); break;
        case Domain::Isoline:
            key.factors[0] = bits_of(outer[0]);
            key.factors[1] = bits_of(outer[1]);
            break;
    }
    return key;
}

std::size_t hash_of(const TessellationCache::Key& key) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull ^ (std::uint64_t(key.domain) | std::uint64_t(key.partitioning) << 8 |
                                               std::uint64_t(key.topology) << 16 | std::uint64_t(key.culled) << 24);
    for (std::uint32_t f : key.factors) h = (h ^ f) * 0x100000001b3ull;
    return std::size_t(h ^ (h >> 29));
}

}  // namespace

TessellationCache::TessellationCache(std::size_t capacity)
    : capacity_(capacity), entries_(std::make_unique<Entry[]>(capacity)),
      slot_mask_(std::bit_ceil(2 * capacity + 1) - 1), slots_(std::make_unique<std::atomic<std::int32_t>[]>(slot_mask_ + 1)) {
    if (capacity > (std::size_t(1) << 30)) throw std::invalid_argument("TessellationCache: capacity too large");
    for (std::size_t i = 0; i <= slot_mask_; ++i) slots_[i].store(-1, std::memory_order_relaxed);
}

const TessellatorOutput* TessellationCache::find(const Key& key, std::size_t hash) const {
    // Fewer than half the slots are ever filled, so a probe always meets an empty one.
    for (std::size_t i = hash & slot_mask_;; i = (i + 1) & slot_mask_) {
        const std::int32_t index = slots_[i].load(std::memory_order_acquire);
        if (index < 0) return nullptr;
        const Entry& entry = entries_[std::size_t(index)];
        if (entry.key == key) return &entry.output;
    }
}

const TessellatorOutput& TessellationCache::tessellate(Domain domain, Partitioning partitioning,
                                                       OutputTopology topology, std::span<const float> outer,
                                                       std::span<const float> inner, TessellatorOutput& scratch) {
    validate(domain, partitioning, topology, outer, inner);
    const Key key = pattern_key(domain, partitioning, topology, outer, inner);
    const std::size_t hash = hash_of(key);
    if (const TessellatorOutput* stored = find(key, hash)) return *stored;
    pipeline::tessellate(domain, partitioning, topology, outer, inner, scratch);
    std::lock_guard lock(mutex_);
    if (const TessellatorOutput* stored = find(key, hash)) return *stored;  // another thread's, meanwhile
    if (used_ == capacity_) return scratch;
    Entry& entry = entries_[used_];
    entry.key = key;
    entry.output.points.assign(scratch.points.begin(), scratch.points.end());
    entry.output.indices.assign(scratch.indices.begin(), scratch.indices.end());
    entry.output.culled = scratch.culled;
    std::size_t i = hash & slot_mask_;
    while (slots_[i].load(std::memory_order_relaxed) >= 0) i = (i + 1) & slot_mask_;
    slots_[i].store(std::int32_t(used_), std::memory_order_release);  // published whole
    ++used_;
    return entry.output;
}

std::size_t TessellationCache::size() const {
    std::lock_guard lock(mutex_);
    return used_;
}

void TessellationCache::clear() {
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i <= slot_mask_; ++i) slots_[i].store(-1, std::memory_order_relaxed);
    used_ = 0;
}

std::string_view to_string(Domain domain) {
    switch (domain) {
        case Domain::Quad: return "quad";
        case Domain::Tri: return "tri";
        case Domain::Isoline: return "isoline";
    }
    throw std::invalid_argument("tessellator: invalid Domain value " +
                                std::to_string(static_cast<int>(domain)));
}

std::string_view to_string(Partitioning partitioning) {
    switch (partitioning) {
        case Partitioning::Integer: return "integer";
        case Partitioning::Pow2: return "pow2";
        case Partitioning::FractionalOdd: return "fractional_odd";
        case Partitioning::FractionalEven: return "fractional_even";
    }
    throw std::invalid_argument("tessellator: invalid Partitioning value " +
                                std::to_string(static_cast<int>(partitioning)));
}

std::string_view to_string(OutputTopology topology) {
    switch (topology) {
        case OutputTopology::Point: return "point";
        case OutputTopology::Line: return "line";
        case OutputTopology::TriangleCW: return "triangle_cw";
        case OutputTopology::TriangleCCW: return "triangle_ccw";
    }
    throw std::invalid_argument("tessellator: invalid OutputTopology value " +
                                std::to_string(static_cast<int>(topology)));
}

std::optional<Domain> parse_domain(std::string_view text) {
    for (Domain d : {Domain::Quad, Domain::Tri, Domain::Isoline}) {
        if (text == to_string(d)) return d;
    }
    return std::nullopt;
}

std::optional<Partitioning> parse_partitioning(std::string_view text) {
    for (Partitioning p : {Partitioning::Integer, Partitioning::Pow2, Partitioning::FractionalOdd,
                           Partitioning::FractionalEven}) {
        if (text == to_string(p)) return p;
    }
    return std::nullopt;
}

std::optional<OutputTopology> parse_output_topology(std::string_view text) {
    for (OutputTopology t : {OutputTopology::Point, OutputTopology::Line,
                             OutputTopology::TriangleCW, OutputTopology::TriangleCCW}) {
        if (text == to_string(t)) return t;
    }
    return std::nullopt;
}

}  // namespace tessera::pipeline
