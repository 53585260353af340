// Sort-last compositing of the ranks' layers by direct send (radix-k in one round of k = P):
// each rank owns a band of intermediate-image rows, receives that band of every rank's layer
// (one MPI_Alltoallv), composites them front to back and sends its band to rank 0 (one
// MPI_Gatherv), which then holds the whole composited intermediate image. Only the rectangle
// outside which a layer (or a composited band) is zero travels, with its corners sent first:
// a slab seen edge-on covers a band of the image, and the rest of its layer stays home.
#pragma once
#include <cstdint>
#include <vector>

#include "collective.hpp"
#include "fsw/image.hpp"

namespace fsw::mpi {

struct CompositeFigures {
    double exchangeMs = 0, compositeMs = 0, gatherMs = 0;
    uint64_t bytesSent = 0;  // by this rank, both steps
};

// `order`: the ranks front to back (compositingOrder of their bricks). Returns the composited
// intermediate image on rank 0 (an empty image elsewhere).
Image compositeDirectSend(const Ranks& r, const Image& layer, const std::vector<int>& order,
                          CompositeFigures* figures = nullptr);

}  // namespace fsw::mpi
