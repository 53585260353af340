// Test volume: a block of random 8-bit values (a fixed linear congruential sequence) in a zero
// background, normalization range [0, 255]. Transparent runs around it, every value inside.
#pragma once
#include <cstdint>

#include "fsw/volume.hpp"

namespace fsw::test {

// Voxels lo[a] <= p[a] < hi[a] hold the random values; `seed` picks the sequence.
inline Volume noisyBlock(const Dims& dims, const Dims& lo, const Dims& hi, uint32_t seed) {
    Volume vol(dims, ScalarType::UInt8);
    for (int64_t z = lo[2]; z < hi[2]; ++z)
        for (int64_t y = lo[1]; y < hi[1]; ++y)
            for (int64_t x = lo[0]; x < hi[0]; ++x) {
                seed = seed * 1664525u + 1013904223u;
                vol.setValueAt(vol.index(x, y, z), double(seed >> 24));
            }
    vol.setRange(0, 255);
    return vol;
}

}  // namespace fsw::test
