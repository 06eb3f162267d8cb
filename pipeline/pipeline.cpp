#include "pipeline/pipeline.hpp"

#include <algorithm>

namespace tessera::pipeline {

DrawStats& DrawStats::operator+=(const DrawStats& o) {
    vertices_shaded += o.vertices_shaded;
    primitives += o.primitives;
    patches_culled += o.patches_culled;
    domain_points += o.domain_points;
    geometry_out += o.geometry_out;
    non_finite += o.non_finite;
    clipped_away += o.clipped_away;
    culled += o.culled;
    rasterized += o.rasterized;
    pixels_shaded += o.pixels_shaded;
    return *this;
}

LaneWidth native_lane_width() noexcept {
    if (lane_width_native(LaneWidth::sixteen)) return LaneWidth::sixteen;
    if (lane_width_native(LaneWidth::eight)) return LaneWidth::eight;
    return LaneWidth::four;
}

bool lane_width_native(LaneWidth width) noexcept {
    switch (width) {
    case LaneWidth::sixteen:
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
    case LaneWidth::eight: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case LaneWidth::four:
    case LaneWidth::one: return true;
    }
    return false;
}

namespace {
LaneWidth lane_width(int lanes) {
    switch (lanes) {
    case 0: return native_lane_width();
    case 1: return LaneWidth::one;
    case 4: return LaneWidth::four;
    case 8: return LaneWidth::eight;
    case 16: return LaneWidth::sixteen;
    }
    throw std::invalid_argument("lanes " + std::to_string(lanes) + ": must be 0 (native), 1, 4, 8 or 16");
}
}  // namespace

Renderer::Renderer(RendererOptions options)
    : options_(options), lanes_(lane_width(options.lanes)), pool_(options.threads) {
    if (options.tile_size < 8 || options.tile_size > 4096 || options.tile_size % 8 != 0) {
        throw std::invalid_argument("tile size " + std::to_string(options.tile_size) +
                                    ": must be a multiple of 8 from 8 to 4096");
    }
    workers_.resize(std::size_t(pool_.size()));
}

void Renderer::clear(raster::Surface& target, const glm::vec4& value) {
    // A few bands per thread: the threads that finish first take the rest.
    const std::size_t bands = std::min<std::size_t>(std::size_t(target.height()), 4 * std::size_t(pool_.size()));
    pool_.parallel_for(bands, [&](std::size_t b, int) {
        target.clear_rows(value, int(std::size_t(target.height()) * b / bands),
                          int(std::size_t(target.height()) * (b + 1) / bands));
    });
}

void Renderer::prepare_chunks(std::size_t count, int attribute_count, const raster::Rect& clip,
                              const raster::RasterizerState& state) {
    if (chunks_.size() < count) chunks_.resize(count);
    // Full (a hull stage whose factors seldom repeat): room for the next draw's patterns.
    if (patterns_.size() == patterns_.capacity()) patterns_.clear();
    for (std::size_t c = 0; c < count; ++c) {
        FrontEndChunk& chunk = chunks_[c];
        chunk.primitives.reset(attribute_count, clip, state);
        chunk.counters = {};
        chunk.patches_culled = chunk.domain_points = chunk.geometry_out = 0;
    }
}

void Renderer::merge_chunks(std::size_t count, DrawStats& stats) {
    // Which worker runs which chunk varies, so each worker's scratch is grown to the largest any
    // worker needed: otherwise a worker could first meet a larger patch many frames in, and a
    // steady-state frame would still allocate now and then.
    std::size_t points = 0, indices = 0, domain_out = 0, emitted = 0;
    for (const Worker& w : workers_) {
        points = std::max(points, w.front_end.tessellated.points.capacity());
        indices = std::max(indices, w.front_end.tessellated.indices.capacity());
        domain_out = std::max(domain_out, w.front_end.domain_out.size());
        emitted = std::max(emitted, w.front_end.emitted.size());
    }
    for (Worker& w : workers_) {
        FrontEndScratch& f = w.front_end;
        f.tessellated.points.reserve(points);
        f.tessellated.indices.reserve(indices);
        if (f.domain_out.size() < domain_out) f.domain_out.resize(domain_out);
        if (f.emitted.size() < emitted) f.emitted.resize(emitted);
    }
    // The chunks' primitives, binned where they are.
    setup_parts_.clear();
    for (std::size_t c = 0; c < count; ++c) setup_parts_.push_back(&chunks_[c].primitives);
    for (std::size_t c = 0; c < count; ++c) {
        const FrontEndChunk& chunk = chunks_[c];
        stats.non_finite += chunk.counters.non_finite;
        stats.clipped_away += chunk.counters.clipped_away;
        stats.patches_culled += chunk.patches_culled;
        stats.domain_points += chunk.domain_points;
        stats.geometry_out += chunk.geometry_out;
    }
}

std::pair<int, int> validate_targets(const RenderTargets& targets) {
    int width = 0, height = 0;
    const auto check = [&](const raster::Surface& s, const std::string& slot) {
        if (s.empty()) throw std::invalid_argument(slot + " is an empty surface");
        if (width == 0) {
            width = s.width();
            height = s.height();
        } else if (s.width() != width || s.height() != height) {
            throw std::invalid_argument(slot + " is " + std::to_string(s.width()) + " x " + std::to_string(s.height()) +
                                        " but the other bound targets are " + std::to_string(width) + " x " +
                                        std::to_string(height));
        }
    };
    for (std::size_t i = 0; i < targets.color.size(); ++i) {
        if (!targets.color[i]) continue;
        const std::string slot = "render target " + std::to_string(i);
        if (raster::is_depth_format(targets.color[i]->format())) {
            throw std::invalid_argument(slot + " has the depth format " +
                                        std::string(raster::format_name(targets.color[i]->format())));
        }
        check(*targets.color[i], slot);
    }
    if (targets.depth) {
        if (targets.depth->format() != raster::Format::D32_FLOAT) {
            throw std::invalid_argument("depth buffer has format " +
                                        std::string(raster::format_name(targets.depth->format())) +
                                        ", not D32_FLOAT");
        }
        check(*targets.depth, "depth buffer");
    }
    if (width == 0) throw std::invalid_argument("no render target or depth buffer is bound");
    for (std::size_t i = 0; i < targets.clear_color.size(); ++i) {
        if (targets.clear_color[i] && !targets.color[i]) {
            throw std::invalid_argument("a clear value for render target " + std::to_string(i) + ", which is not bound");
        }
    }
    if (targets.clear_depth && !targets.depth) {
        throw std::invalid_argument("a depth clear value, but no depth buffer is bound");
    }
    return {width, height};
}

void clear_tile(const RenderTargets& targets, const raster::Rect& rect) {
    for (std::size_t i = 0; i < targets.color.size(); ++i) {
        if (targets.clear_color[i]) targets.color[i]->clear_rect(*targets.clear_color[i], rect);
    }
    if (targets.clear_depth) targets.depth->clear_rect(glm::vec4(*targets.clear_depth), rect);
}

}  // namespace tessera::pipeline
