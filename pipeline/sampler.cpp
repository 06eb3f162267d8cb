#include "pipeline/sampler.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tessera::pipeline {

namespace {

std::string float_text(float value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

bool valid_filter(Filter filter) {
    const unsigned bits = unsigned(filter);
    // Only bits 0 (mip), 2 (mag), 4 (min) and 7 (comparison) may be set.
    return (bits & ~0x95u) == 0;
}

bool valid_address(TextureAddressMode mode) {
    const unsigned v = unsigned(mode);
    return v >= unsigned(TextureAddressMode::Wrap) && v <= unsigned(TextureAddressMode::MirrorOnce);
}

bool valid_comparison(ComparisonFunc func) {
    const unsigned v = unsigned(func);
    return v >= unsigned(ComparisonFunc::Never) && v <= unsigned(ComparisonFunc::Always);
}

}  // namespace

void validate(const SamplerState& sampler) {
    if (!valid_filter(sampler.filter)) {
        throw std::invalid_argument("SamplerState.filter value " + std::to_string(unsigned(sampler.filter)) +
                                    " is not a supported D3D11 filter");
    }
    if (!valid_address(sampler.address_u)) {
        throw std::invalid_argument("SamplerState.address_u value " + std::to_string(unsigned(sampler.address_u)) +
                                    " is not an address mode (1 .. 5)");
    }
    if (!valid_address(sampler.address_v)) {
        throw std::invalid_argument("SamplerState.address_v value " + std::to_string(unsigned(sampler.address_v)) +
                                    " is not an address mode (1 .. 5)");
    }
    if (!valid_comparison(sampler.comparison_func)) {
        throw std::invalid_argument("SamplerState.comparison_func value " +
                                    std::to_string(unsigned(sampler.comparison_func)) +
                                    " is not a comparison function (0 .. 7)");
    }
    if (!(sampler.mip_lod_bias >= -16.0f && sampler.mip_lod_bias <= 15.99f)) {
        throw std::invalid_argument("SamplerState.mip_lod_bias " + float_text(sampler.mip_lod_bias) +
                                    " is outside [-16, 15.99]");
    }
    if (std::isnan(sampler.min_lod)) throw std::invalid_argument("SamplerState.min_lod is NaN");
    if (std::isnan(sampler.max_lod)) throw std::invalid_argument("SamplerState.max_lod is NaN");
}

void validate_comparison(const SamplerState& sampler) {
    validate(sampler);
    if (!sampler.is_comparison()) {
        throw std::invalid_argument("SamplerState.filter value " + std::to_string(unsigned(sampler.filter)) +
                                    " is not a comparison filter, as SampleCmp needs");
    }
}

}  // namespace tessera::pipeline
