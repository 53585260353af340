// CPU against OpenCL for the slice renderers (classic, pre-integrated): one renderer (shared
// stacks and tables) renders a view on both backends; the intermediate and final images must
// agree per channel within kBackendTolerance, and the frame geometry exactly.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "fsw/backend.hpp"
#include "fsw/image.hpp"
#include "fsw/render.hpp"
#include "fsw/transfer_function.hpp"
#include "fsw/view.hpp"

namespace fsw::test {

// Per channel, the largest |a - b| (premultiplied RGBA in [0, 1]).
constexpr double kBackendTolerance = 1e-4;

// The largest |a - b| per channel (1e30 for images of different sizes).
inline std::array<double, 4> maxAbsDiff4(const Image& a, const Image& b) {
    std::array<double, 4> d{0, 0, 0, 0};
    if (a.width() != b.width() || a.height() != b.height()) return {1e30, 1e30, 1e30, 1e30};
    for (std::size_t i = 0; i < a.pixels().size(); ++i)
        d[i % 4] = std::max(d[i % 4], double(std::abs(a.pixels()[i] - b.pixels()[i])));
    return d;
}

inline double imageSum(const Image& img) {
    double s = 0;
    for (float v : img.pixels()) s += v;
    return s;
}

// Skips a test where this process sees no OpenCL device.
class OpenCLBackendTest : public ::testing::Test {
  protected:
    void SetUp() override {
        if (listOpenCLDevices().empty())
            GTEST_SKIP() << "no OpenCL platform/device in this process (the ICD loader found none)";
    }
};

// Renders `view` on both backends and checks the images; returns the larger max difference.
// `axis`: where given, the frame's principal axis.
template <typename Renderer>
double compareBackends(Renderer& r, const TransferFunction& tf, const View& view, RenderOptions o,
                       const std::string& what, int* axis = nullptr) {
    o.backend = Backend::Cpu;
    RenderStats cs;
    const Image cpu = r.render(tf, view, o, &cs);
    const Image cpuInter = r.intermediate();
    o.backend = Backend::OpenCL;
    RenderStats gs;
    const Image gpu = r.render(tf, view, o, &gs);
    if (axis) *axis = r.lastFactorization().principalAxis;
    const auto di = maxAbsDiff4(cpuInter, r.intermediate()), df = maxAbsDiff4(cpu, gpu);
    const double mi = *std::max_element(di.begin(), di.end());
    const double mf = *std::max_element(df.begin(), df.end());
    EXPECT_LE(mi, kBackendTolerance) << what << " (intermediate) r g b a diff " << di[0] << " "
                                     << di[1] << " " << di[2] << " " << di[3];
    EXPECT_LE(mf, kBackendTolerance) << what << " (final) r g b a diff " << df[0] << " " << df[1]
                                     << " " << df[2] << " " << df[3];
    EXPECT_GT(imageSum(cpu), 1.0) << what << ": empty image proves nothing";
    EXPECT_EQ(gs.interWidth, cs.interWidth);
    EXPECT_EQ(gs.interHeight, cs.interHeight);
    EXPECT_EQ(gs.slices, cs.slices);
    // Without empty-space skipping the CPU classifies exactly the samples the device does.
    if (!o.skipEmpty) {
        EXPECT_EQ(gs.samples, cs.samples) << what;
    }
    return std::max(mi, mf);
}

}  // namespace fsw::test
