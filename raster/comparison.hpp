// D3D11_COMPARISON_FUNC: shared by the depth test and comparison samplers.
#pragma once

#include <cstdint>

namespace tessera::raster {

/// The comparison functions of compare(), in D3D11's order.
enum class Comparison : std::uint8_t { Never, Less, Equal, LessEqual, Greater, NotEqual, GreaterEqual, Always };

/// D3D11 compares the source (new) value against the destination (stored) value: `src OP dst`.
inline bool compare(Comparison func, float src, float dst) {
    switch (func) {
    case Comparison::Never: return false;
    case Comparison::Less: return src < dst;
    case Comparison::Equal: return src == dst;
    case Comparison::LessEqual: return src <= dst;
    case Comparison::Greater: return src > dst;
    case Comparison::NotEqual: return src != dst;
    case Comparison::GreaterEqual: return src >= dst;
    case Comparison::Always: return true;
    }
    return false;
}

}  // namespace tessera::raster
