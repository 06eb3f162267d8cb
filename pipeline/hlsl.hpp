// HLSL-named helpers over GLM, so that a shader ported from HLSL reads like its source.
//
// They live in tessera::pipeline (through the inline namespace `hlsl`, so that
// `using namespace tessera::pipeline::hlsl;` brings in just these). The float, vec2, vec3 and
// vec4 overloads are plain functions, not templates, so an unqualified call with GLM vectors picks
// them over GLM's own templates of the same name (min, max, clamp, pow, step, smoothstep, reflect)
// without ambiguity; where GLM's function is already HLSL's (dot, cross, length, distance,
// normalize) it is brought in with a using-declaration.
//
// ddx and ddy are not here: the pixel stage computes them over its 2 x 2 quad and hands them to
// the shader. Discard is not here either: a pixel functor returns std::optional<glm::vec4> and
// std::nullopt discards, so HLSL's `clip(a - 0.5)` reads
//     if (clip_discards(a - 0.5f)) return std::nullopt;
//
// Matrices: HLSL's mul(M, v) treats v as a column vector (M v); mul(v, M) treats it as a row
// vector (v M, i.e. transpose(M) v). GLM is column-major with column vectors: glm's `M * v` is
// mul(M, v) and glm's `v * M` is mul(v, M), with M the same mathematical matrix (glm's m[c][r] is
// row r, column c). Our matrices come from glm::lookAtLH / perspectiveLH / translate, which are
// built for column vectors, so shaders write `projection * view * world * p` (or
// mul(projection, mul(view, mul(world, p)))). The seed's HLSL writes mul(p, world) because its
// C++ side uploads DirectXMath (row-vector) matrices transposed; mul(p, world) with a GLM-built
// `world` would apply its transpose, which is wrong (it drops the translation).
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/lane_math.hpp"

namespace tessera::pipeline {
/// HLSL-named helpers over GLM (see the top of pipeline/hlsl.hpp): inline, so they are also
/// tessera::pipeline's; `using namespace tessera::pipeline::hlsl;` brings in just these. The
/// vec2, vec3 and vec4 forms of the float functions are componentwise.
inline namespace hlsl {

using glm::cross;
using glm::distance;
using glm::dot;
using glm::length;
using glm::normalize;

/// HLSL abs, componentwise.
///@{
inline float abs(float x) { return std::fabs(x); }
inline glm::vec2 abs(const glm::vec2& v) { return {std::fabs(v.x), std::fabs(v.y)}; }
inline glm::vec3 abs(const glm::vec3& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }
inline glm::vec4 abs(const glm::vec4& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z), std::fabs(v.w)}; }
///@}

// Stamps the vec2/vec3/vec4 forms of a scalar function componentwise.
#define TESSERA_HLSL_VEC1(name)                                                                              \
    inline glm::vec2 name(const glm::vec2& a) { return {name(a.x), name(a.y)}; }                         \
    inline glm::vec3 name(const glm::vec3& a) { return {name(a.x), name(a.y), name(a.z)}; }              \
    inline glm::vec4 name(const glm::vec4& a) { return {name(a.x), name(a.y), name(a.z), name(a.w)}; }
#define TESSERA_HLSL_VEC2(name)                                                                              \
    inline glm::vec2 name(const glm::vec2& a, const glm::vec2& b) { return {name(a.x, b.x), name(a.y, b.y)}; } \
    inline glm::vec3 name(const glm::vec3& a, const glm::vec3& b) {                                           \
        return {name(a.x, b.x), name(a.y, b.y), name(a.z, b.z)};                                              \
    }                                                                                                         \
    inline glm::vec4 name(const glm::vec4& a, const glm::vec4& b) {                                           \
        return {name(a.x, b.x), name(a.y, b.y), name(a.z, b.z), name(a.w, b.w)};                              \
    }
#define TESSERA_HLSL_VEC3(name)                                                                              \
    inline glm::vec2 name(const glm::vec2& a, const glm::vec2& b, const glm::vec2& c) {                       \
        return {name(a.x, b.x, c.x), name(a.y, b.y, c.y)};                                                    \
    }                                                                                                         \
    inline glm::vec3 name(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {                       \
        return {name(a.x, b.x, c.x), name(a.y, b.y, c.y), name(a.z, b.z, c.z)};                               \
    }                                                                                                         \
    inline glm::vec4 name(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c) {                       \
        return {name(a.x, b.x, c.x), name(a.y, b.y, c.y), name(a.z, b.z, c.z), name(a.w, b.w, c.w)};          \
    }

/// HLSL saturate: clamp to [0, 1]; NaN gives 0 (D3D's float rules).
inline float saturate(float x) { return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f; }
TESSERA_HLSL_VEC1(saturate)

/// HLSL min and max with D3D's float rules (spec 3.1): a NaN operand gives the other operand.
///@{
inline float min(float a, float b) { return (a < b || b != b) ? a : b; }
inline float max(float a, float b) { return (a > b || b != b) ? a : b; }
///@}
TESSERA_HLSL_VEC2(min)
TESSERA_HLSL_VEC2(max)

/// HLSL clamp(x, lo, hi) = min(max(x, lo), hi).
inline float clamp(float x, float lo, float hi) { return min(max(x, lo), hi); }
TESSERA_HLSL_VEC3(clamp)

/// HLSL lerp(x, y, s) = x + s * (y - x) (fxc's add + mad). lerp(x, y, 0) is exactly x.
inline float lerp(float x, float y, float s) { return x + s * (y - x); }
TESSERA_HLSL_VEC3(lerp)
/// HLSL lerp with a scalar s for every component.
///@{
inline glm::vec2 lerp(const glm::vec2& x, const glm::vec2& y, float s) { return lerp(x, y, glm::vec2(s)); }
inline glm::vec3 lerp(const glm::vec3& x, const glm::vec3& y, float s) { return lerp(x, y, glm::vec3(s)); }
inline glm::vec4 lerp(const glm::vec4& x, const glm::vec4& y, float s) { return lerp(x, y, glm::vec4(s)); }
///@}

/// HLSL step(y, x): 1 where x >= y, else 0.
inline float step(float y, float x) { return x >= y ? 1.0f : 0.0f; }
TESSERA_HLSL_VEC2(step)

/// HLSL smoothstep(lo, hi, x): t = saturate((x - lo) / (hi - lo)); t * t * (3 - 2 t).
inline float smoothstep(float lo, float hi, float x) {
    const float t = saturate((x - lo) / (hi - lo));
    return t * t * (3.0f - 2.0f * t);
}
TESSERA_HLSL_VEC3(smoothstep)

/// HLSL log2, exp2 and pow (= exp2(y log2 x), as GPUs and D3D11 define it: a negative base gives
/// NaN, pow(0, y > 0) = 0), one lane of pipeline/lane_math.hpp's, so that lanes and one lane
/// give the same bits.
///@{
inline float log2(float x) { return pipeline::log2(pipeline::Lanes<4>(x))[0]; }
inline float exp2(float x) { return pipeline::exp2(pipeline::Lanes<4>(x))[0]; }
inline float pow(float x, float y) { return pipeline::pow(pipeline::Lanes<4>(x), pipeline::Lanes<4>(y))[0]; }
///@}
TESSERA_HLSL_VEC1(log2)
TESSERA_HLSL_VEC1(exp2)
TESSERA_HLSL_VEC2(pow)

/// HLSL sqrt (std::sqrt: a negative x gives NaN).
inline float sqrt(float x) { return std::sqrt(x); }
TESSERA_HLSL_VEC1(sqrt)

/// HLSL rsqrt: 1 / sqrt(x).
inline float rsqrt(float x) { return 1.0f / std::sqrt(x); }
TESSERA_HLSL_VEC1(rsqrt)

/// HLSL frac: x - floor(x), in [0, 1) (e.g. frac(-0.25) = 0.75).
inline float frac(float x) { return x - std::floor(x); }
TESSERA_HLSL_VEC1(frac)

/// HLSL fmod: the f with x = i * y + f for an integer i, f of the sign of x and |f| < |y|
/// (fmod(-5.5, 2) = -1.5). Unlike GLM's mod, whose result has the sign of y.
inline float fmod(float x, float y) { return std::fmod(x, y); }
TESSERA_HLSL_VEC2(fmod)

/// HLSL reflect(i, n) = i - 2 * dot(n, i) * n, n normalized.
///@{
inline glm::vec2 reflect(const glm::vec2& i, const glm::vec2& n) { return i - 2.0f * glm::dot(n, i) * n; }
inline glm::vec3 reflect(const glm::vec3& i, const glm::vec3& n) { return i - 2.0f * glm::dot(n, i) * n; }
inline glm::vec4 reflect(const glm::vec4& i, const glm::vec4& n) { return i - 2.0f * glm::dot(n, i) * n; }
///@}

/// HLSL mul(M, v): v as a column vector, M v (glm's M * v).
template <glm::length_t C, glm::length_t R, glm::qualifier Q>
inline glm::vec<R, float, Q> mul(const glm::mat<C, R, float, Q>& m, const glm::vec<C, float, Q>& v) {
    return m * v;
}
/// HLSL mul(v, M): v as a row vector, v M = transpose(M) v (glm's v * M).
template <glm::length_t C, glm::length_t R, glm::qualifier Q>
inline glm::vec<C, float, Q> mul(const glm::vec<R, float, Q>& v, const glm::mat<C, R, float, Q>& m) {
    return v * m;
}
/// HLSL mul(A, B): the matrix product A B (glm's A * B).
template <glm::length_t C, glm::length_t R, glm::length_t K, glm::qualifier Q>
inline glm::mat<C, R, float, Q> mul(const glm::mat<K, R, float, Q>& a, const glm::mat<C, K, float, Q>& b) {
    return a * b;
}

/// For HLSL clip(x): true where the pixel is discarded: where x < 0 (NaN is not < 0 and keeps
/// the pixel). Use as `if (clip_discards(a - 0.5f)) return std::nullopt;`.
inline bool clip_discards(float x) { return x < 0.0f; }
/// For HLSL clip(v): true if any component is < 0.
///@{
inline bool clip_discards(const glm::vec2& v) { return v.x < 0.0f || v.y < 0.0f; }
inline bool clip_discards(const glm::vec3& v) { return v.x < 0.0f || v.y < 0.0f || v.z < 0.0f; }
inline bool clip_discards(const glm::vec4& v) { return v.x < 0.0f || v.y < 0.0f || v.z < 0.0f || v.w < 0.0f; }
///@}

#undef TESSERA_HLSL_VEC1
#undef TESSERA_HLSL_VEC2
#undef TESSERA_HLSL_VEC3

}  // namespace hlsl
}  // namespace tessera::pipeline
