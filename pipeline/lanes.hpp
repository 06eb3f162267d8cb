// SIMD lanes for shaders: a shader's stage is written once over a lane type F, and runs as
// F = float (one lane: what tests call, with glm's vectors) or F = Lanes<N> (N pixels at once:
// what the back end runs). Lanes<N> is a thin layer over GCC's vector extensions, whose code
// follows the ISA of the function it is inlined into: the back end instantiates one kernel per
// width under a target attribute (SSE2 for 4, AVX2 for 8, AVX-512 for 16) and picks one at load
// time. Every operation is IEEE-754 and lane-wise, in the same order as on one float (the build
// has -ffp-contract=off), so one lane and N lanes give the same bits.
//
// Branches become masks: comparisons give LaneMask<N> (bool for one lane), select(mask, a, b)
// picks per lane, any() and all() let code skip work no lane needs.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include "raster/comparison.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace tessera::pipeline {

template <int N>
struct LaneMask;

namespace detail {
// GCC's vector types of N floats and N int32s, one specialisation per width: inside a template
// GCC ignores a vector_size that depends on a template parameter.
template <int N>
struct lane_vectors;
template <>
struct lane_vectors<4> {
    typedef float floats __attribute__((vector_size(16)));
    typedef std::int32_t ints __attribute__((vector_size(16)));
};
template <>
struct lane_vectors<8> {
    typedef float floats __attribute__((vector_size(32)));
    typedef std::int32_t ints __attribute__((vector_size(32)));
};
template <>
struct lane_vectors<16> {
    typedef float floats __attribute__((vector_size(64)));
    typedef std::int32_t ints __attribute__((vector_size(64)));
};
}  // namespace detail

/// N floats, one per lane.
template <int N>
// alignas: a 32- or 64-byte vector type is only 16-byte aligned in code built without AVX, and
// the AVX2 and AVX-512 kernels' aligned loads would fault on such an object.
struct alignas(4 * N) Lanes {
    static_assert(N == 4 || N == 8 || N == 16, "lane widths are 4, 8 and 16");
    using Vector = typename detail::lane_vectors<N>::floats;  ///< GCC's vector type
    static constexpr int size = N;  ///< lanes

    Vector v;  ///< the lanes' values

    Lanes() = default;
    /// Every lane `s` (a broadcast, as a float constant in a shader).
    Lanes(float s) : v(Vector{} + s) {}  // NOLINT: implicit, as HLSL's scalar-to-vector promotion
    /// From the vector type.
    explicit Lanes(Vector x) : v(x) {}

    float operator[](int i) const {  ///< lane i
        float f;
        std::memcpy(&f, reinterpret_cast<const char*>(&v) + std::size_t(i) * sizeof(float), sizeof f);
        return f;
    }
    float& operator[](int i) { return reinterpret_cast<float*>(&v)[i]; }  ///< lane i

    Lanes& operator+=(Lanes o) { v += o.v; return *this; }  ///< lane-wise
    Lanes& operator-=(Lanes o) { v -= o.v; return *this; }  ///< lane-wise
    Lanes& operator*=(Lanes o) { v *= o.v; return *this; }  ///< lane-wise
    Lanes& operator/=(Lanes o) { v /= o.v; return *this; }  ///< lane-wise
};

/// N lanes of a condition: all bits set (true) or clear (false) per lane.
template <int N>
struct alignas(4 * N) LaneMask {  // aligned as Lanes
    using Vector = typename detail::lane_vectors<N>::ints;  ///< GCC's vector type
    Vector v;  ///< -1 or 0 per lane

    // Lanes are read through an array: GCC 12 with the sanitizers misreports a vector
    // subscript by a variable as maybe-uninitialized.
    bool operator[](int i) const { return lanes()[i] != 0; }  ///< lane i
    /// Bit i set where lane i is true.
    unsigned bits() const {
#if defined(__SSE2__)
        if constexpr (N == 16) {
            // The lanes narrowed to bytes (one vpmovdb with AVX-512), then one pmovmskb: four
            // movmskps take three extracts and three shifts besides.
            typedef char Bytes __attribute__((vector_size(16)));
            return unsigned(__builtin_ia32_pmovmskb128(__builtin_convertvector(v, Bytes)));
        }
        // movmskps per four lanes (the sign bits): a chain of extracts and tests otherwise.
        unsigned b = 0;
        for (int g = 0; g < N / 4; ++g) {
            typename detail::lane_vectors<4>::floats part;
            std::memcpy(&part, reinterpret_cast<const char*>(&v) + 16 * g, sizeof part);
            b |= unsigned(__builtin_ia32_movmskps(part)) << (4 * g);
        }
        return b;
#else
        const auto l = lanes();
        unsigned b = 0;
        for (int i = 0; i < N; ++i) b |= (l[i] != 0 ? 1u : 0u) << i;
        return b;
#endif
    }

    /// True in lane i where bit i of `bits` is set: bits()'s inverse.
    static LaneMask from_bits(unsigned bits) {
        // Lane i tests bit i of the broadcast bits: a broadcast, an and and a compare, where a
        // loop over the lanes built the vector one insert at a time.
        Vector bit;
        for (int i = 0; i < N; ++i) bit[i] = std::int32_t(1u << i);
        return {((Vector{} + std::int32_t(bits)) & bit) != 0};
    }

private:
    struct Array {
        std::int32_t lane[N];
        std::int32_t operator[](int i) const { return lane[i]; }
    };
    Array lanes() const {
        Array a;
        std::memcpy(a.lane, &v, sizeof a.lane);
        return a;
    }
};

/// Lane-wise arithmetic, with a float on either side broadcast.
///@{
template <int N> inline Lanes<N> operator+(Lanes<N> a, Lanes<N> b) { return Lanes<N>(a.v + b.v); }
template <int N> inline Lanes<N> operator-(Lanes<N> a, Lanes<N> b) { return Lanes<N>(a.v - b.v); }
template <int N> inline Lanes<N> operator*(Lanes<N> a, Lanes<N> b) { return Lanes<N>(a.v * b.v); }
template <int N> inline Lanes<N> operator/(Lanes<N> a, Lanes<N> b) { return Lanes<N>(a.v / b.v); }
template <int N> inline Lanes<N> operator-(Lanes<N> a) { return Lanes<N>(-a.v); }
template <int N> inline Lanes<N> operator+(Lanes<N> a, float b) { return Lanes<N>(a.v + b); }
template <int N> inline Lanes<N> operator-(Lanes<N> a, float b) { return Lanes<N>(a.v - b); }
template <int N> inline Lanes<N> operator*(Lanes<N> a, float b) { return Lanes<N>(a.v * b); }
template <int N> inline Lanes<N> operator/(Lanes<N> a, float b) { return Lanes<N>(a.v / b); }
template <int N> inline Lanes<N> operator+(float a, Lanes<N> b) { return Lanes<N>(a + b.v); }
template <int N> inline Lanes<N> operator-(float a, Lanes<N> b) { return Lanes<N>(a - b.v); }
template <int N> inline Lanes<N> operator*(float a, Lanes<N> b) { return Lanes<N>(a * b.v); }
template <int N> inline Lanes<N> operator/(float a, Lanes<N> b) { return Lanes<N>(a / b.v); }
///@}

/// Comparisons give masks (IEEE: every comparison with NaN is false, != is true); masks combine
/// with &, | and !.
///@{
template <int N> inline LaneMask<N> operator<(Lanes<N> a, Lanes<N> b) { return {a.v < b.v}; }
template <int N> inline LaneMask<N> operator<=(Lanes<N> a, Lanes<N> b) { return {a.v <= b.v}; }
template <int N> inline LaneMask<N> operator>(Lanes<N> a, Lanes<N> b) { return {a.v > b.v}; }
template <int N> inline LaneMask<N> operator>=(Lanes<N> a, Lanes<N> b) { return {a.v >= b.v}; }
template <int N> inline LaneMask<N> operator==(Lanes<N> a, Lanes<N> b) { return {a.v == b.v}; }
template <int N> inline LaneMask<N> operator!=(Lanes<N> a, Lanes<N> b) { return {a.v != b.v}; }
template <int N> inline LaneMask<N> operator<(Lanes<N> a, float b) { return a < Lanes<N>(b); }
template <int N> inline LaneMask<N> operator>(Lanes<N> a, float b) { return a > Lanes<N>(b); }
template <int N> inline LaneMask<N> operator<=(Lanes<N> a, float b) { return a <= Lanes<N>(b); }
template <int N> inline LaneMask<N> operator>=(Lanes<N> a, float b) { return a >= Lanes<N>(b); }
namespace detail {
/// v unchanged, in a form GCC cannot fold into the comparison that made it. For 16 lanes: GCC 12
/// folds two comparisons joined by & or | (x > 0 & x < 1, a > b | b != b) into one combined
/// comparison, which it cannot make in AVX-512's mask registers when the comparisons come from
/// functions compiled for the baseline (these operators), and it then computes all 16 lanes in
/// scalar code: about 340 instructions for one such select instead of about 10. An XOR with a
/// zero the compiler cannot see costs two instructions and keeps the vectors.
template <int N>
inline typename LaneMask<N>::Vector unfoldable(typename LaneMask<N>::Vector v) {
    if constexpr (N == 16) {
        std::int32_t zero = 0;
        asm("" : "+r"(zero));
        return v ^ zero;
    } else {
        return v;
    }
}
}  // namespace detail
template <int N> inline LaneMask<N> operator&(LaneMask<N> a, LaneMask<N> b) { return {detail::unfoldable<N>(a.v) & b.v}; }
template <int N> inline LaneMask<N> operator|(LaneMask<N> a, LaneMask<N> b) { return {detail::unfoldable<N>(a.v) | b.v}; }
template <int N> inline LaneMask<N> operator!(LaneMask<N> a) { return {~a.v}; }
///@}

inline namespace hlsl {
/// Whether any lane is true (one lane: the condition itself).
inline bool any(bool m) { return m; }
}  // namespace hlsl
inline namespace hlsl {
/// Whether every lane is true.
inline bool all(bool m) { return m; }
}  // namespace hlsl
/// Whether any lane is true.
template <int N> inline bool any(LaneMask<N> m) { return m.bits() != 0; }
/// Whether every lane is true.
template <int N> inline bool all(LaneMask<N> m) { return m.bits() == (1u << N) - 1u; }

inline namespace hlsl {
/// a where m, else b (one lane).
inline float select(bool m, float a, float b) { return m ? a : b; }
}  // namespace hlsl
/// a where m, else b, lane by lane.
template <int N>
inline Lanes<N> select(LaneMask<N> m, Lanes<N> a, Lanes<N> b) {
    return Lanes<N>(m.v ? a.v : b.v);
}

/// The lane type's count: 1 for float, N for Lanes<N>.
template <class F>
inline constexpr int lane_count = 1;
/// N lanes.
template <int N>
inline constexpr int lane_count<Lanes<N>> = N;

/// The lanes where `src func dst` holds: raster::compare lane by lane (a NaN passes NotEqual
/// and Always only). The comparison sampler's, and compare_bits'.
template <int N>
inline LaneMask<N> compare_mask(raster::Comparison func, Lanes<N> src, Lanes<N> dst) {
    switch (func) {
    case raster::Comparison::Never: break;
    case raster::Comparison::Less: return src < dst;
    case raster::Comparison::Equal: return src == dst;
    case raster::Comparison::LessEqual: return src <= dst;
    case raster::Comparison::Greater: return src > dst;
    case raster::Comparison::NotEqual: return src != dst;
    case raster::Comparison::GreaterEqual: return src >= dst;
    case raster::Comparison::Always: return {typename LaneMask<N>::Vector{} - 1};
    }
    return {typename LaneMask<N>::Vector{}};
}

/// compare_mask as bits: the depth test's.
template <int N>
inline unsigned compare_bits(raster::Comparison func, Lanes<N> src, Lanes<N> dst) {
    return compare_mask(func, src, dst).bits();
}

/// The mask type of a lane type: bool for float, LaneMask<N> for Lanes<N>.
template <class F>
struct mask_of {
    using type = bool;  ///< one lane's condition
};
/// LaneMask<N> for Lanes<N>.
template <int N>
struct mask_of<Lanes<N>> {
    using type = LaneMask<N>;  ///< the mask
};
template <class F>
using Mask = typename mask_of<F>::type;  ///< bool or LaneMask<N>

// ---------------------------------------------------------------------------------------------
// Vectors of lanes: x, y, z, w each a Lanes<N>. For one lane Vec2/3/4<float> are glm's.

/// K components of lanes (K = 2, 3, 4), member by member as glm's vectors.
template <int K, class F>
struct LaneVec;

/// 2 components of lanes.
template <class F>
struct LaneVec<2, F> {
    F x;  ///< component 0
    F y;  ///< component 1
    LaneVec() = default;
    LaneVec(F a, F b) : x(a), y(b) {}                     ///< component by component
    explicit LaneVec(F s) : x(s), y(s) {}                  ///< every component s
    LaneVec(const glm::vec2& c) : x(c.x), y(c.y) {}       ///< a constant in every lane
    F& operator[](int i) { return (&x)[i]; }              ///< component i
    const F& operator[](int i) const { return (&x)[i]; }  ///< component i
};
/// 3 components of lanes.
template <class F>
struct LaneVec<3, F> {
    F x;  ///< component 0
    F y;  ///< component 1
    F z;  ///< component 2
    LaneVec() = default;
    LaneVec(F a, F b, F c) : x(a), y(b), z(c) {}              ///< component by component
    explicit LaneVec(F s) : x(s), y(s), z(s) {}                ///< every component s
    LaneVec(const glm::vec3& c) : x(c.x), y(c.y), z(c.z) {}   ///< a constant in every lane
    F& operator[](int i) { return (&x)[i]; }                  ///< component i
    const F& operator[](int i) const { return (&x)[i]; }      ///< component i
};
/// 4 components of lanes.
template <class F>
struct LaneVec<4, F> {
    F x;  ///< component 0
    F y;  ///< component 1
    F z;  ///< component 2
    F w;  ///< component 3
    LaneVec() = default;
    LaneVec(F a, F b, F c, F d) : x(a), y(b), z(c), w(d) {}          ///< component by component
    explicit LaneVec(F s) : x(s), y(s), z(s), w(s) {}                 ///< every component s
    LaneVec(const glm::vec4& c) : x(c.x), y(c.y), z(c.z), w(c.w) {}  ///< a constant in every lane
    F& operator[](int i) { return (&x)[i]; }                         ///< component i
    const F& operator[](int i) const { return (&x)[i]; }             ///< component i
};

namespace detail {
template <int K, class F>
struct vec_of {
    using type = LaneVec<K, F>;
};
template <int K>
struct vec_of<K, float> {
    using type = glm::vec<K, float, glm::defaultp>;
};
}  // namespace detail

/// A K-vector of the lane type F: glm::vec2/3/4 for float, LaneVec for Lanes<N>.
template <int K, class F>
using Vec = typename detail::vec_of<K, F>::type;
template <class F>
using Vec2 = Vec<2, F>;  ///< glm::vec2 or LaneVec<2, F>
template <class F>
using Vec3 = Vec<3, F>;  ///< glm::vec3 or LaneVec<3, F>
template <class F>
using Vec4 = Vec<4, F>;  ///< glm::vec4 or LaneVec<4, F>

/// Component-wise arithmetic of lane vectors, as glm's.
#define TESSERA_LANEVEC_OP(op)                                                                          \
    template <int K, class F>                                                                           \
    inline LaneVec<K, F> operator op(const LaneVec<K, F>& a, const LaneVec<K, F>& b) {                  \
        LaneVec<K, F> r;                                                                                \
        for (int i = 0; i < K; ++i) r[i] = a[i] op b[i];                                                \
        return r;                                                                                       \
    }                                                                                                   \
    template <int K, class F, class S>                                                                  \
        requires(std::is_same_v<S, F> || std::is_same_v<S, float>)                                      \
    inline LaneVec<K, F> operator op(const LaneVec<K, F>& a, S s) {                                     \
        LaneVec<K, F> r;                                                                                \
        for (int i = 0; i < K; ++i) r[i] = a[i] op s;                                                   \
        return r;                                                                                       \
    }                                                                                                   \
    template <int K, class F, class S>                                                                  \
        requires(std::is_same_v<S, F> || std::is_same_v<S, float>)                                      \
    inline LaneVec<K, F> operator op(S s, const LaneVec<K, F>& a) {                                     \
        LaneVec<K, F> r;                                                                                \
        for (int i = 0; i < K; ++i) r[i] = s op a[i];                                                   \
        return r;                                                                                       \
    }                                                                                                   \
    template <int K, class F, class T>                                                                  \
    inline LaneVec<K, F>& operator op##=(LaneVec<K, F>& a, const T& b) {                                \
        a = a op b;                                                                                     \
        return a;                                                                                       \
    }
TESSERA_LANEVEC_OP(+)
TESSERA_LANEVEC_OP(-)
TESSERA_LANEVEC_OP(*)
TESSERA_LANEVEC_OP(/)
#undef TESSERA_LANEVEC_OP

/// Lane vectors with glm's constant vectors (a constant's component in every lane), and glm's
/// vectors with a lane value: component by component, as the one-lane glm expression.
#define TESSERA_LANEVEC_GLM_OP(op)                                                                      \
    template <int K, class F>                                                                           \
    inline LaneVec<K, F> operator op(const LaneVec<K, F>& a, const glm::vec<K, float, glm::defaultp>& b) { \
        LaneVec<K, F> r;                                                                                \
        for (int i = 0; i < K; ++i) r[i] = a[i] op b[i];                                                \
        return r;                                                                                       \
    }                                                                                                   \
    template <int K, class F>                                                                           \
    inline LaneVec<K, F> operator op(const glm::vec<K, float, glm::defaultp>& a, const LaneVec<K, F>& b) { \
        LaneVec<K, F> r;                                                                                \
        for (int i = 0; i < K; ++i) r[i] = a[i] op b[i];                                                \
        return r;                                                                                       \
    }                                                                                                   \
    template <int K, int N>                                                                             \
    inline LaneVec<K, Lanes<N>> operator op(const glm::vec<K, float, glm::defaultp>& a, Lanes<N> s) {   \
        LaneVec<K, Lanes<N>> r;                                                                         \
        for (int i = 0; i < K; ++i) r[i] = a[i] op s;                                                   \
        return r;                                                                                       \
    }                                                                                                   \
    template <int K, int N>                                                                             \
    inline LaneVec<K, Lanes<N>> operator op(Lanes<N> s, const glm::vec<K, float, glm::defaultp>& a) {   \
        LaneVec<K, Lanes<N>> r;                                                                         \
        for (int i = 0; i < K; ++i) r[i] = s op a[i];                                                   \
        return r;                                                                                       \
    }
TESSERA_LANEVEC_GLM_OP(+)
TESSERA_LANEVEC_GLM_OP(-)
TESSERA_LANEVEC_GLM_OP(*)
TESSERA_LANEVEC_GLM_OP(/)
#undef TESSERA_LANEVEC_GLM_OP

/// -v, component by component.
template <int K, class F>
inline LaneVec<K, F> operator-(const LaneVec<K, F>& v) {
    LaneVec<K, F> r;
    for (int i = 0; i < K; ++i) r[i] = -v[i];
    return r;
}

inline namespace hlsl {
/// The first three components (HLSL's v.xyz), one lane.
inline glm::vec3 xyz(const glm::vec4& v) { return glm::vec3(v); }
}  // namespace hlsl
/// The first three components (HLSL's v.xyz) of lane vectors.
template <class F>
inline LaneVec<3, F> xyz(const LaneVec<4, F>& v) {
    return {v.x, v.y, v.z};
}

/// a where m, else b, component by component.
template <int K, int N>
inline LaneVec<K, Lanes<N>> select(LaneMask<N> m, const LaneVec<K, Lanes<N>>& a, const LaneVec<K, Lanes<N>>& b) {
    LaneVec<K, Lanes<N>> r;
    for (int i = 0; i < K; ++i) r[i] = select(m, a[i], b[i]);
    return r;
}
inline namespace hlsl {
/// a where m, else b (one lane).
template <glm::length_t K>
inline glm::vec<K, float, glm::defaultp> select(bool m, const glm::vec<K, float, glm::defaultp>& a,
                                               const glm::vec<K, float, glm::defaultp>& b) {
    return m ? a : b;
}
}  // namespace hlsl

/// Lane i of a lane vector, as glm's vector.
template <int N>
inline glm::vec4 lane(const LaneVec<4, Lanes<N>>& v, int i) {
    return {v.x[i], v.y[i], v.z[i], v.w[i]};
}
/// Lane i of a lane vector, as glm's vector.
template <int N>
inline glm::vec2 lane(const LaneVec<2, Lanes<N>>& v, int i) {
    return {v.x[i], v.y[i]};
}
/// Sets lane i of a lane vector.
template <int N>
inline void set_lane(LaneVec<4, Lanes<N>>& v, int i, const glm::vec4& c) {
    v.x[i] = c.x;
    v.y[i] = c.y;
    v.z[i] = c.z;
    v.w[i] = c.w;
}

/// The lane widths the stages can run: 1 (the one-lane stage), 4, 8 and 16.
enum class LaneWidth : int { one = 1, four = 4, eight = 8, sixteen = 16 };

/// The widest lanes this CPU runs natively: 16 with AVX-512 (F, VL, BW, DQ), 8 with AVX2, else 4.
LaneWidth native_lane_width() noexcept;
/// Whether this CPU has the instruction set of the native kernel of that width.
bool lane_width_native(LaneWidth width) noexcept;

// The instruction sets of the 8- and 16-lane kernels, for gnu::target: GCC's vector code follows
// the ISA of the function it is inlined into, so each width's kernel is a function of its own
// (with gnu::flatten, which inlines the shader's stage into it), picked at load time.
#define TESSERA_LANES8_TARGET "avx2,fma,bmi,bmi2,popcnt,lzcnt,f16c"
#define TESSERA_LANES16_TARGET "avx512f,avx512vl,avx512bw,avx512dq,avx512cd," TESSERA_LANES8_TARGET

/// The lane type of a vector: float for glm's vectors, F for LaneVec<K, F>.
template <class V>
using LaneOf = std::remove_cvref_t<decltype(std::declval<const V&>().x)>;
/// A K-vector of some lane type: glm::vec<K, float> or LaneVec<K, Lanes<N>>. A stage taking
/// one (a domain location, say) is written once for every width.
template <class V, int K>
concept LaneVector = std::same_as<V, Vec<K, LaneOf<V>>>;

/// The lanes whose results the back end keeps in the pixel-stage call running on this thread
/// (bit i for lane i; all outside one). Sampling skips the others where it goes lane by lane:
/// a lane that is not covered is there only for its quad's derivatives of the inputs, and its
/// colour is never written. Set by the back end with ScopedLiveLanes.
inline thread_local unsigned live_lanes = ~0u;

/// Sets live_lanes for a scope.
class ScopedLiveLanes {
public:
    /// live_lanes = mask until the destructor restores the value before.
    explicit ScopedLiveLanes(unsigned mask) : previous_(live_lanes) { live_lanes = mask; }
    ~ScopedLiveLanes() { live_lanes = previous_; }  ///< restores live_lanes
    ScopedLiveLanes(const ScopedLiveLanes&) = delete;
    ScopedLiveLanes& operator=(const ScopedLiveLanes&) = delete;

private:
    unsigned previous_;
};

namespace detail {
/// Four rows of four floats as their four columns (a 4 x 4 transpose): four RGBA texels as
/// four lanes of x, y, z and w, and back.
inline void transpose4(const Lanes<4>::Vector (&t)[4], Lanes<4>::Vector (&c)[4]) noexcept {
    const auto xy01 = __builtin_shufflevector(t[0], t[1], 0, 4, 1, 5);
    const auto xy23 = __builtin_shufflevector(t[2], t[3], 0, 4, 1, 5);
    const auto zw01 = __builtin_shufflevector(t[0], t[1], 2, 6, 3, 7);
    const auto zw23 = __builtin_shufflevector(t[2], t[3], 2, 6, 3, 7);
    c[0] = __builtin_shufflevector(xy01, xy23, 0, 1, 4, 5);
    c[1] = __builtin_shufflevector(xy01, xy23, 2, 3, 6, 7);
    c[2] = __builtin_shufflevector(zw01, zw23, 0, 1, 4, 5);
    c[3] = __builtin_shufflevector(zw01, zw23, 2, 3, 6, 7);
}

/// N lanes from the quads' four-lane parts, joined in registers: an N-wide load of memory
/// written four lanes at a time would miss store-to-load forwarding, a stall per load.
template <int N>
Lanes<N> join_quads(const Lanes<4>* parts) {
    const auto pair = [](Lanes<4> a, Lanes<4> b) { return __builtin_shufflevector(a.v, b.v, 0, 1, 2, 3, 4, 5, 6, 7); };
    if constexpr (N == 4) {
        return parts[0];
    } else if constexpr (N == 8) {
        return Lanes<8>(pair(parts[0], parts[1]));
    } else {
        return Lanes<16>(__builtin_shufflevector(pair(parts[0], parts[1]), pair(parts[2], parts[3]), 0, 1, 2, 3, 4, 5,
                                                 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    }
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Stage structs over lanes. A stage struct template T<F> of floats and Vec<K, F> members (T<float>
// is the plain struct the one-lane stage takes) is, for F = Lanes<N>, the same members with each
// float replaced by N: float k of T<float> is Lanes k of T<Lanes<N>>.

/// T<F> for a struct T<float>; `none` for a struct that is not a template of the lane type.
template <class T, class F>
struct rebind_lanes {
    using type = void;  ///< not a template of the lane type
};
/// T<F> for T<float>.
template <template <class> class T, class F>
struct rebind_lanes<T<float>, F> {
    using type = T<F>;  ///< the struct over F
};
/// T<F> for T<Lanes<N>> (RebindLanes<T<Lanes<N>>, float> is the one-lane struct).
template <template <class> class T, int N, class F>
struct rebind_lanes<T<Lanes<N>>, F> {
    using type = T<F>;  ///< the struct over F
};
template <class T, class F>
using RebindLanes = typename rebind_lanes<T, F>::type;  ///< T<F>, or void

/// N for a stage struct T<Lanes<N>>, 0 for anything else (one lane included).
template <class T>
inline constexpr int lanes_of_struct = 0;
/// N for T<Lanes<N>>.
template <template <class> class T, int N>
inline constexpr int lanes_of_struct<T<Lanes<N>>> = N;

namespace detail {
/// Floats [4b, 4b + 4) of four one-lane structs (rows) <-> lanes [4g, 4g + 4) of floats 4b ..
/// 4b + 3 of the wide struct (columns): one 4 x 4 transpose, 16-byte loads and stores.
template <int N>
inline void rows_to_columns(const std::byte* const (&rows)[4], std::size_t b, int g, std::byte* wide) {
    Lanes<4>::Vector t[4], c[4];
    for (int r = 0; r < 4; ++r) std::memcpy(&t[r], rows[r] + 16 * b, 16);
    transpose4(t, c);
    for (std::size_t j = 0; j < 4; ++j) std::memcpy(wide + ((4 * b + j) * std::size_t(N) + 4 * std::size_t(g)) * 4, &c[j], 16);
}
}  // namespace detail

/// The wide struct of N lanes, lane i from pick(i) (a const One&) for i < count (count <= N);
/// lanes past count repeat pick(count - 1), so that they compute on real inputs (no NaN or
/// trap). Four lanes and four floats at a time (4 x 4 transposes), the rest float by float.
template <int N, class One, class Pick>
RebindLanes<One, Lanes<N>> gather_lanes(int count, const Pick& pick) {
    static_assert(sizeof(RebindLanes<One, Lanes<N>>) == sizeof(One) * std::size_t(N) && sizeof(One) % sizeof(float) == 0);
    constexpr std::size_t floats = sizeof(One) / sizeof(float), blocks = floats / 4;
    RebindLanes<One, Lanes<N>> wide;
    auto* const w = reinterpret_cast<std::byte*>(&wide);
    for (int g = 0; g < N / 4; ++g) {
        const std::byte* rows[4];
        for (int r = 0; r < 4; ++r) {
            const int lane = 4 * g + r;
            rows[r] = reinterpret_cast<const std::byte*>(&pick(lane < count ? lane : count - 1));
        }
        for (std::size_t b = 0; b < blocks; ++b) detail::rows_to_columns<N>(rows, b, g, w);
        for (std::size_t k = 4 * blocks; k < floats; ++k) {
            for (int r = 0; r < 4; ++r) std::memcpy(w + (k * std::size_t(N) + std::size_t(4 * g + r)) * 4, rows[r] + 4 * k, 4);
        }
    }
    return wide;
}

/// out[i * stride] = lane i of `wide`, as the one-lane struct (float k of it lane i of float k
/// of `wide`), for i < count. Four lanes and four floats at a time, the rest float by float.
template <int N, class One>
void scatter_lanes(const RebindLanes<One, Lanes<N>>& wide, int count, One* out, std::size_t stride = 1) {
    static_assert(sizeof(wide) == sizeof(One) * std::size_t(N) && sizeof(One) % sizeof(float) == 0);
    constexpr std::size_t floats = sizeof(One) / sizeof(float), blocks = floats / 4;
    const auto* const w = reinterpret_cast<const std::byte*>(&wide);
    for (int g = 0; 4 * g < count; ++g) {
        const int rows = count - 4 * g < 4 ? count - 4 * g : 4;
        std::byte* dst[4];
        for (int r = 0; r < rows; ++r) dst[r] = reinterpret_cast<std::byte*>(&out[std::size_t(4 * g + r) * stride]);
        for (std::size_t b = 0; b < blocks; ++b) {
            Lanes<4>::Vector t[4], c[4];
            for (std::size_t j = 0; j < 4; ++j) std::memcpy(&t[j], w + ((4 * b + j) * std::size_t(N) + 4 * std::size_t(g)) * 4, 16);
            detail::transpose4(t, c);
            for (int r = 0; r < rows; ++r) std::memcpy(dst[r] + 16 * b, &c[r], 16);
        }
        for (std::size_t k = 4 * blocks; k < floats; ++k) {
            for (int r = 0; r < rows; ++r) std::memcpy(dst[r] + 4 * k, w + (k * std::size_t(N) + std::size_t(4 * g + r)) * 4, 4);
        }
    }
}

}  // namespace tessera::pipeline
