// The figures every renderer reports of a frame (RenderStats), filled in one place.
#pragma once
#include <cstdint>

#include "fsw/factorization.hpp"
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

// A CPU frame of a slice renderer (classic, pre-integrated): one slice per voxel slice of the
// principal axis on the intermediate image of the factorization.
inline void reportSliceFrame(RenderStats* stats, const ShearWarp& sw, int slices,
                             double preprocessMs, double compositeMs, double warpMs, double totalMs,
                             int64_t samples) {
    FrameFigures fig;
    fig.preprocessMs = preprocessMs;
    fig.compositeMs = compositeMs;
    fig.warpMs = warpMs;
    fig.totalMs = totalMs;
    fig.samples = samples;
    fig.slices = slices;
    fig.interWidth = sw.interWidth;
    fig.interHeight = sw.interHeight;
    fig.sampleDistance = sw.sampleDistanceVoxels();
    reportFrame(stats, fig);
}

// The device frame's figures (which the OpenCL twin filled) completed with the host's
// preprocessing and the whole frame's time.
inline void completeDeviceFrame(RenderStats* stats, double preprocessMs, double totalMs) {
    if (!stats) return;
    stats->preprocessMs += preprocessMs;
    stats->totalMs = totalMs;
}

}  // namespace fsw
