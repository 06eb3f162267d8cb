#include "raster/tile_bins.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

namespace tessera::raster {

void TileBins::bin(std::span<const SetupBuffer* const> parts, int width, int height, int tile_size, ThreadPool* pool) {
    if (tile_size < 2 || tile_size % 2 != 0) {
        throw std::invalid_argument("tile size " + std::to_string(tile_size) + ": must be even and at least 2");
    }
    tile_size_ = tile_size;
    width_ = width;
    height_ = height;
    tiles_x_ = (width + tile_size - 1) / tile_size;
    tiles_y_ = (height + tile_size - 1) / tile_size;
    // Bins are never dropped, so that draws into targets of different sizes (a shadow map and
    // the screen) keep every bin's capacity and a steady-state frame allocates nothing.
    const std::size_t count = std::size_t(tiles_x_) * std::size_t(tiles_y_);
    if (bins_.size() < count) bins_.resize(count);
    // One band of rows per thread: each reads every primitive's bounds, and writes only its
    // own rows' bins.
    const int bands = pool ? std::min(pool->size(), tiles_y_) : 1;
    if (bands <= 1) {
        bin_rows(parts, 0, tiles_y_);
        return;
    }
    pool->parallel_for(std::size_t(bands), [&](std::size_t b, int) {
        bin_rows(parts, int(std::size_t(tiles_y_) * b / std::size_t(bands)),
                 int(std::size_t(tiles_y_) * (b + 1) / std::size_t(bands)));
    });
}

void TileBins::bin(const SetupBuffer& buffer, int width, int height, int tile_size) {
    const SetupBuffer* const parts[1] = {&buffer};
    bin(parts, width, height, tile_size);
}

void TileBins::bin_rows(std::span<const SetupBuffer* const> parts, int first_row, int end_row) {
    for (int t = first_row * tiles_x_; t < end_row * tiles_x_; ++t) bins_[std::size_t(t)].clear();
    // The tile of a pixel (bounds are clipped to the target: never negative), by a shift where the
    // tile size is a power of two, as by default: four divisions a primitive and band otherwise.
    const int shift = std::has_single_bit(unsigned(tile_size_)) ? std::countr_zero(unsigned(tile_size_)) : -1;
    const auto tile = [&](int pixel) { return shift >= 0 ? pixel >> shift : pixel / tile_size_; };
    for (const SetupBuffer* part : parts) {
        for (const PrimitiveSetup& p : part->primitives()) {
            const Rect& r = p.bounds;
            const int ty0 = std::max(tile(r.top), first_row);
            const int ty1 = std::min(tile(r.bottom - 1), end_row - 1);
            if (ty0 > ty1) continue;
            const int tx0 = tile(r.left), tx1 = tile(r.right - 1);
            const BinnedPrimitive entry{&p, part->planes(p)};
            for (int ty = ty0; ty <= ty1; ++ty) {
                for (int tx = tx0; tx <= tx1; ++tx) bins_[std::size_t(ty * tiles_x_ + tx)].push_back(entry);
            }
        }
    }
}

Rect TileBins::tile_rect(int t) const {
    const int tx = t % tiles_x_, ty = t / tiles_x_;
    return {tx * tile_size_, ty * tile_size_, std::min((tx + 1) * tile_size_, width_),
            std::min((ty + 1) * tile_size_, height_)};
}

}  // namespace tessera::raster
