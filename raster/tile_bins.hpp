// Binning: screen tiles and, per tile, the set-up primitives that may touch it, in submission
// order. Reused across draws (the bins never shrink), so a steady-state frame allocates nothing.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "raster/setup_buffer.hpp"
#include "raster/state.hpp"
#include "raster/thread_pool.hpp"

namespace tessera::raster {

/// A primitive in a tile's bin: its setup and its interpolation planes, inside the SetupBuffer
/// that set it up (which must outlive the bins' use).
struct BinnedPrimitive {
    const PrimitiveSetup* setup = nullptr;  ///< the primitive
    const float* planes = nullptr;          ///< SetupBuffer::planes(*setup)
};

/// Screen tiles and, per tile, the primitives that may touch it in submission order.
class TileBins {
public:
    /// Tiles of 128 x 128 pixels: enough tiles to balance the threads (60 at 1280 x 720, 256 in
    /// the 2048 x 2048 shadow map), few enough that a primitive seldom straddles several
    /// (measured against 32, 64 and 256 on the canonical frame: docs/benchmarks.md).
    static constexpr int default_tile_size = 128;

    /// Sorts the primitives of `parts` into the tiles of a width x height target by their
    /// bounds: those of parts[0] in its order, then those of parts[1], and so on (the front
    /// end's chunks, in submission order, with nothing copied). With a pool, bands of tile rows
    /// are binned in parallel; the bins are the same for any thread count. Throws
    /// std::invalid_argument for a tile size that is odd or below 2 (quads must not straddle
    /// tiles).
    void bin(std::span<const SetupBuffer* const> parts, int width, int height, int tile_size = default_tile_size,
             ThreadPool* pool = nullptr);
    /// The primitives of one buffer.
    void bin(const SetupBuffer& buffer, int width, int height, int tile_size = default_tile_size);
    int tile_count() const { return tiles_x_ * tiles_y_; }  ///< tiles in rows, left to right
    /// The pixels of a tile, clipped to the target.
    Rect tile_rect(int tile) const;
    /// Tile t's primitives, in submission order.
    std::span<const BinnedPrimitive> tile(int t) const { return bins_[std::size_t(t)]; }

private:
    /// The bins of tile rows [first_row, end_row).
    void bin_rows(std::span<const SetupBuffer* const> parts, int first_row, int end_row);

    int tiles_x_ = 0, tiles_y_ = 0, tile_size_ = default_tile_size, width_ = 0, height_ = 0;
    std::vector<std::vector<BinnedPrimitive>> bins_;
};

}  // namespace tessera::raster
