#include "raster/output_merger.hpp"

#include <algorithm>

#include <glm/common.hpp>

namespace tessera::raster {

namespace {

glm::vec4 factor_of(Blend b, const glm::vec4& src, const glm::vec4& dest, const glm::vec4& constant) {
    switch (b) {
    case Blend::Zero: return glm::vec4(0.0f);
    case Blend::One: return glm::vec4(1.0f);
    case Blend::SrcColor: return src;
    case Blend::InvSrcColor: return glm::vec4(1.0f) - src;
    case Blend::SrcAlpha: return glm::vec4(src.w);
    case Blend::InvSrcAlpha: return glm::vec4(1.0f - src.w);
    case Blend::DestAlpha: return glm::vec4(dest.w);
    case Blend::InvDestAlpha: return glm::vec4(1.0f - dest.w);
    case Blend::DestColor: return dest;
    case Blend::InvDestColor: return glm::vec4(1.0f) - dest;
    case Blend::SrcAlphaSat: {
        const float f = std::min(src.w, 1.0f - dest.w);
        return {f, f, f, 1.0f};
    }
    case Blend::BlendFactor: return constant;
    case Blend::InvBlendFactor: return glm::vec4(1.0f) - constant;
    }
    return glm::vec4(0.0f);
}

float apply(BlendOp op, float s, float d) {
    switch (op) {
    case BlendOp::Add: return s + d;
    case BlendOp::Subtract: return s - d;
    case BlendOp::RevSubtract: return d - s;
    case BlendOp::Min: return std::min(s, d);
    case BlendOp::Max: return std::max(s, d);
    }
    return s;
}

bool is_unorm(Format f) { return f == Format::R8_UNORM || f == Format::R8G8B8A8_UNORM; }

}  // namespace

BlendState BlendState::alpha() {
    BlendState s;
    s.targets[0] = {true, Blend::SrcAlpha, Blend::InvSrcAlpha, BlendOp::Add, Blend::One, Blend::InvSrcAlpha,
                    BlendOp::Add, WriteAll};
    return s;
}

BlendState BlendState::additive() {
    BlendState s;
    s.targets[0] = {true, Blend::One, Blend::One, BlendOp::Add, Blend::One, Blend::One, BlendOp::Add, WriteAll};
    return s;
}

glm::vec4 blend(const TargetBlend& st, glm::vec4 src, glm::vec4 dest, const glm::vec4& constant, Format format) {
    if (is_unorm(format)) {
        src = glm::clamp(src, 0.0f, 1.0f);
        dest = glm::clamp(dest, 0.0f, 1.0f);
    }
    // BlendState::alpha() (the GUI's every pixel) without the general factors and operations:
    // the same products and sums in the same order as below, so the same bits.
    if (st.src == Blend::SrcAlpha && st.dest == Blend::InvSrcAlpha && st.op == BlendOp::Add &&
        st.src_alpha == Blend::One && st.dest_alpha == Blend::InvSrcAlpha && st.op_alpha == BlendOp::Add) {
        const float a = src.w, inv = 1.0f - src.w;
        return {src.x * a + dest.x * inv, src.y * a + dest.y * inv, src.z * a + dest.z * inv, src.w * 1.0f + dest.w * inv};
    }
    // Min and Max ignore the factors (D3D11_BLEND_OP_MIN / MAX).
    const glm::vec4 fs = factor_of(st.src, src, dest, constant);
    const glm::vec4 fd = factor_of(st.dest, src, dest, constant);
    const float fsa = factor_of(st.src_alpha, src, dest, constant).w;
    const float fda = factor_of(st.dest_alpha, src, dest, constant).w;
    glm::vec4 out;
    for (int c = 0; c < 3; ++c) {
        const bool minmax = st.op == BlendOp::Min || st.op == BlendOp::Max;
        out[c] = minmax ? apply(st.op, src[c], dest[c]) : apply(st.op, src[c] * fs[c], dest[c] * fd[c]);
    }
    const bool minmax_a = st.op_alpha == BlendOp::Min || st.op_alpha == BlendOp::Max;
    out.w = minmax_a ? apply(st.op_alpha, src.w, dest.w) : apply(st.op_alpha, src.w * fsa, dest.w * fda);
    return out;
}

}  // namespace tessera::raster
