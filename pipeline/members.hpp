// The names of a stage struct's members, for pixel history and other displays: one declaration
// beside the struct, TESSERA_MEMBERS(Struct, member, member, ...), inside the shader struct that
// holds it. The declaration is checked when compiled: the members named must cover the struct,
// in order, without a gap, so that a member added later and not named fails the build.
#pragma once

#include <array>
#include <cstddef>
#include <span>

namespace tessera::pipeline {

/// One member of a stage struct: its name and where its floats lie.
struct MemberInfo {
    const char* name;     ///< as written in the struct
    std::size_t offset;   ///< bytes from the start of the struct
    std::size_t floats;   ///< its size in floats (a glm::vec4: 4; an array of 9 vec2: 18)
};

/// Whether `T`'s members are named by a TESSERA_MEMBERS declaration.
template <class T>
concept HasMemberNames = requires(const T* p) { tessera_member_names(p); };

/// The members of T in order (empty when T has no TESSERA_MEMBERS declaration).
template <class T>
std::span<const MemberInfo> member_names() {
    if constexpr (HasMemberNames<T>) {
        static constexpr auto members = tessera_member_names(static_cast<const T*>(nullptr));
        return std::span<const MemberInfo>(members);
    } else {
        return {};
    }
}

namespace detail {
/// Floats in `bytes` (a function, so that a member array's sizeof is not read as a count).
constexpr std::size_t floats_in(std::size_t bytes) { return bytes / sizeof(float); }

/// Whether the members, in order, tile a struct of `size` bytes exactly.
template <std::size_t N>
constexpr bool members_cover(const std::array<MemberInfo, N>& members, std::size_t size) {
    std::size_t next = 0;
    for (const MemberInfo& m : members) {
        if (m.offset != next) return false;
        next += m.floats * sizeof(float);
    }
    return next == size;
}
}  // namespace detail

}  // namespace tessera::pipeline

// A for-each over the macro's arguments (up to 64), C++20's __VA_OPT__ recursion.
#define TESSERA_MEMBERS_PARENS ()
#define TESSERA_MEMBERS_EXPAND(...) TESSERA_MEMBERS_EXPAND3(TESSERA_MEMBERS_EXPAND3(TESSERA_MEMBERS_EXPAND3(__VA_ARGS__)))
#define TESSERA_MEMBERS_EXPAND3(...) TESSERA_MEMBERS_EXPAND2(TESSERA_MEMBERS_EXPAND2(TESSERA_MEMBERS_EXPAND2(__VA_ARGS__)))
#define TESSERA_MEMBERS_EXPAND2(...) TESSERA_MEMBERS_EXPAND1(TESSERA_MEMBERS_EXPAND1(TESSERA_MEMBERS_EXPAND1(__VA_ARGS__)))
#define TESSERA_MEMBERS_EXPAND1(...) __VA_ARGS__
#define TESSERA_MEMBERS_EACH(T, ...) __VA_OPT__(TESSERA_MEMBERS_EXPAND(TESSERA_MEMBERS_HELPER(T, __VA_ARGS__)))
#define TESSERA_MEMBERS_HELPER(T, m, ...)                                                     \
    ::tessera::pipeline::MemberInfo{#m, offsetof(T, m), ::tessera::pipeline::detail::floats_in(sizeof(T::m))}       \
    __VA_OPT__(, TESSERA_MEMBERS_AGAIN TESSERA_MEMBERS_PARENS(T, __VA_ARGS__))
#define TESSERA_MEMBERS_AGAIN() TESSERA_MEMBERS_HELPER

/// Names the members of the stage struct `T` (a struct of floats declared in the enclosing
/// shader struct), in order: `TESSERA_MEMBERS(PixelIn, position, tex, normal);` inside the
/// shader struct, after T. Found by argument-dependent lookup (pipeline::member_names<T>()).
#define TESSERA_MEMBERS(T, ...)                                                                       \
    friend constexpr auto tessera_member_names(const T*) {                                            \
        constexpr std::array members{TESSERA_MEMBERS_EACH(T, __VA_ARGS__)};                          \
        static_assert(::tessera::pipeline::detail::members_cover(members, sizeof(T)),                \
                      "TESSERA_MEMBERS(" #T ", ...) must name every member of " #T " in order");     \
        return members;                                                                              \
    }
