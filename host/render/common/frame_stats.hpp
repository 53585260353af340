// The figures every renderer reports of a frame (RenderStats), filled in one place.
#pragma once
#include <cstdint>

#include "fsw/render.hpp"

namespace fsw {

struct FrameFigures {
    double preprocessMs = 0, compositeMs = 0, warpMs = 0, totalMs = 0;
    int64_t samples = 0;
    int slices = 0;
    int interWidth = 0, interHeight = 0;
    double sampleDistance = 0;  // voxels along the ray
    double zoom[2] = {1, 1};    // intermediate pixels per voxel
};

// Writes the figures into *stats (all of it: nothing of an earlier frame stays); no-op for null.
inline void reportFrame(RenderStats* stats, const FrameFigures& f) {
    if (!stats) return;
    *stats = RenderStats();
    stats->preprocessMs = f.preprocessMs;
    stats->compositeMs = f.compositeMs;
    stats->warpMs = f.warpMs;
    stats->totalMs = f.totalMs;
    stats->samples = f.samples;
    stats->slices = f.slices;
    stats->interWidth = f.interWidth;
    stats->interHeight = f.interHeight;
    stats->sampleDistance = f.sampleDistance;
    stats->zoom[0] = f.zoom[0];
    stats->zoom[1] = f.zoom[1];
}

}  // namespace fsw
