// Counts heap allocations, so that benchmarks can show that a steady state allocates nothing.
#pragma once

#include <cstdint>

namespace tessera::bench {

/// operator new calls so far in this process (replaced in allocation_counter.cpp).
std::uint64_t allocation_count();

}  // namespace tessera::bench
