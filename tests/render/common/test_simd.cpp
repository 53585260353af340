// The AVX2 loops of the classic and pre-integrated renderers against their portable loops:
// the same arithmetic, so the same images bit for bit and the same sample counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <vector>

#include "fsw/generators.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/common/planar_rows.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "support/avx2_switch.hpp"
#include "support/coded_taps.hpp"
#include "support/noisy_block.hpp"

using namespace fsw;
using test::Avx2Switch;
using test::cpuHasAvx2;

namespace {

// Zero background around a noisy block (transparent runs, opaque pixels, rows ending
// mid-vector) and a smooth field, with ramps that leave some values transparent.
struct Scene {
    const char* name;
    Volume volume;
    TransferFunction tf;
};

std::vector<Scene> scenes() {
    const Volume noisy = test::noisyBlock({37, 30, 23}, {7, 4, 5}, {29, 25, 18}, 11);
    std::vector<Scene> s;
    s.push_back({"noisy block, ramp from 0", noisy,
                 TransferFunction({{0.0, 1, 1, 1, 0.0}, {1.0, 1, 1, 1, 1.0}})});
    s.push_back({"noisy block, coloured band", noisy,
                 TransferFunction({{0.0, 0, 0, 0, 0.0},
                                   {0.3, 0.9, 0.2, 0.1, 0.0},
                                   {0.5, 0.2, 0.8, 0.3, 0.6},
                                   {0.8, 0.1, 0.3, 0.9, 0.0},
                                   {1.0, 0, 0, 0, 0.0}})});
    s.push_back({"Marschner-Lobb, grey ramp", MarschnerLobbField::standard(33).sample(),
                 TransferFunction::preset("grey-ramp")});
    // Visible at both ends, transparent between: the pre-integrated loop has no skippable
    // blocks to run over (slabRuns) and tests each group of eight against the table instead.
    s.push_back({"noisy block, transparent middle", noisy,
                 TransferFunction({{0.0, 0.8, 0.8, 0.8, 0.05},
                                   {0.35, 0.8, 0.8, 0.8, 0.0},
                                   {0.65, 0.8, 0.8, 0.8, 0.0},
                                   {1.0, 0.3, 0.6, 0.9, 0.5}})});
    return s;
}

// `sameSamples`: whether the sample counts must agree too (the pre-integrated AVX2 loop skips
// transparent slabs eight pixels at a time, the portable loop pixel by pixel).
// `shaded`: frames with shading too (whole and fractional shininess: the integer power and
// std::pow).
template <typename Renderer>
void expectSameImages(const char* renderer, bool sameSamples, bool shaded) {
    if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
    Avx2Switch keep;
    for (const Scene& sc : scenes()) {
        Renderer r(sc.volume);
        for (const auto& ae :
             {std::pair{0.0, 0.0}, {37.0, 21.0}, {100.0, -15.0}, {20.0, 75.0}, {215.0, -40.0}}) {
            View view;
            view.azimuth = ae.first;
            view.elevation = ae.second;
            view.width = view.height = 96;
            for (const double ert : {0.0, 0.9, 1.0})
                for (const int run : {0, 1, 2, 3}) {
                    const int threads = 1 + run % 2;
                    if (run >= 2 && !shaded) continue;
                    RenderOptions o;
                    o.shading.enabled = run >= 2;
                    o.shading.shininess = threads == 1 ? 24 : 12.5;
                    o.ertThreshold = ert;
                    o.threads = threads;
                    o.skipEmpty = !(threads == 2 && ert == 1.0);  // once without skipping
                    // The pre-integrated table's bilinear lookup in half of the frames.
                    o.preintegrated.lookup =
                        threads == 2 ? TableLookup::Bilinear : TableLookup::Nearest;
                    RenderStats portable, vector;
                    setAvx2Enabled(false);
                    const Image ref = r.render(sc.tf, view, o, &portable);
                    const Image refInter = r.intermediate();
                    setAvx2Enabled(true);
                    const Image img = r.render(sc.tf, view, o, &vector);
                    const std::string what = std::string(renderer) + ", " + sc.name + ", az " +
                                             std::to_string(ae.first) + " el " +
                                             std::to_string(ae.second) + ", ert " +
                                             std::to_string(ert) + ", " + std::to_string(threads) +
                                             " threads" + (o.skipEmpty ? "" : ", no skipping") +
                                             (threads == 2 ? ", bilinear lookup" : "") +
                                             (o.shading.enabled ? ", shaded" : "");
                    EXPECT_TRUE(img.pixels() == ref.pixels()) << what;
                    EXPECT_TRUE(r.intermediate().pixels() == refInter.pixels()) << what;
                    if (sameSamples)
                        EXPECT_EQ(vector.samples, portable.samples) << what;
                    else
                        EXPECT_GE(vector.samples, portable.samples) << what;
                    EXPECT_GT(vector.samples, 0) << what;
                }
        }
    }
}

}  // namespace

TEST(Simd, ClassicAvx2LoopGivesThePortableImage) {
    expectSameImages<ClassicRenderer>("classic", true, true);
}

// The same with coded taps (forced on for these small 8-bit volumes and off for the float one).
TEST(Simd, ClassicAvx2LoopGivesThePortableImageFromCodedTaps) {
    test::CodedTaps on(true);
    expectSameImages<ClassicRenderer>("classic, coded taps", true, true);
}

// Rows of more than 64 blocks of eight pixels (the AVX2 loops' bit words): a volume 700 voxels
// wide, with gaps and a zero tail, seen along its short axes and obliquely.
template <typename Renderer>
void expectSameImagesOnWideRows(bool sameSamples) {
    if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
    Avx2Switch keep;
    Volume vol = test::noisyBlock({700, 18, 12}, {3, 2, 1}, {690, 16, 11}, 5);
    for (int64_t x = 100; x < 180; ++x)  // a transparent gap of 80 voxels
        for (int64_t y = 0; y < 18; ++y)
            for (int64_t z = 0; z < 12; ++z) vol.setValueAt(vol.index(x, y, z), 0.0);
    Renderer r(vol);
    const TransferFunction tf({{0.0, 1, 1, 1, 0.0}, {1.0, 0.8, 0.9, 1, 0.7}});
    int wide = 0;
    for (const auto& ae : {std::pair{0.0, 0.0}, {8.0, 5.0}, {-12.0, 60.0}, {180.0, -20.0}})
        for (const double ert : {0.5, 1.0})
            for (const bool shaded : {false, true}) {
                View view;
                view.azimuth = ae.first;
                view.elevation = ae.second;
                view.width = 160;
                view.height = 48;
                RenderOptions o;
                o.ertThreshold = ert;
                o.shading.enabled = shaded;
                o.threads = 2;
                o.skipEmpty = !(shaded && ert == 1.0);
                RenderStats portable, vector;
                setAvx2Enabled(false);
                const Image ref = r.render(tf, view, o, &portable);
                setAvx2Enabled(true);
                const Image img = r.render(tf, view, o, &vector);
                wide += vector.interWidth > 64 * 8;
                const std::string what = "az " + std::to_string(ae.first) + " el " +
                                         std::to_string(ae.second) + ", ert " +
                                         std::to_string(ert) + (shaded ? ", shaded" : "");
                EXPECT_TRUE(img.pixels() == ref.pixels()) << what;
                if (sameSamples) {
                    EXPECT_EQ(vector.samples, portable.samples) << what;
                }
                EXPECT_GT(vector.samples, 0) << what;
            }
    EXPECT_GE(wide, 8);  // most frames' intermediate rows span several bit words
}

TEST(Simd, ClassicAvx2LoopGivesThePortableImageOnWideRows) {
    expectSameImagesOnWideRows<ClassicRenderer>(true);
}

TEST(Simd, PreintegratedAvx2LoopGivesThePortableImageOnWideRows) {
    expectSameImagesOnWideRows<PreintegratedRenderer>(false);
}

TEST(Simd, PreintegratedAvx2LoopGivesThePortableImage) {
    expectSameImages<PreintegratedRenderer>("pre-integrated", false, true);
}

// The same with coded taps (forced on for these small 8-bit volumes).
TEST(Simd, PreintegratedAvx2LoopGivesThePortableImageFromCodedTaps) {
    test::CodedTaps on(true);
    expectSameImages<PreintegratedRenderer>("pre-integrated, coded taps", false, true);
}

// The classic AVX2 loop's planar rows back to interleaved RGBA, whole blocks and a partial one.
TEST(Simd, PlanarRowsConvertToInterleavedPixels) {
    if (!cpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    constexpr int kWidth = 21;
    alignas(32) float row[planar::blocks(kWidth) * planar::kFloats];
    for (int i = 0; i < int(std::size(row)); ++i) row[i] = float(i);
    std::vector<float> rgba(std::size_t(kWidth) * 4, -1.0f);
    planar::toRgbaAvx2(row, kWidth, rgba.data());
    for (int x = 0; x < kWidth; ++x)
        for (int ch = 0; ch < 4; ++ch) {
            // Channel ch of pixel x: block x / 8, channel plane ch, lane order 0 2 4 6 1 3 5 7.
            const int p = x % 8, lane = p % 2 ? 4 + p / 2 : p / 2;
            EXPECT_EQ(rgba[std::size_t(x) * 4 + ch], float((x / 8) * 32 + ch * 8 + lane))
                << "pixel " << x << " channel " << ch;
        }
}

// The conversion reports the first and last pixel with a nonzero channel: in whole blocks and in
// the partial one, NaN counted as nonzero, -0 as zero.
TEST(Simd, PlanarRowsReportTheirNonzeroSpan) {
    if (!cpuHasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    constexpr int kWidth = 21;
    alignas(32) float row[planar::blocks(kWidth) * planar::kFloats];
    std::vector<float> rgba(std::size_t(kWidth) * 4);
    auto span = [&](std::initializer_list<std::array<int, 2>> set, float value) {
        std::fill(std::begin(row), std::end(row), 0.0f);
        for (const auto& pc : set) row[planar::offset(pc[0], pc[1])] = value;
        return planar::toRgbaAvx2(row, kWidth, rgba.data());
    };
    const auto none = span({}, 1.0f);
    EXPECT_GT(none[0], none[1]);
    EXPECT_GT(span({{3, 1}}, -0.0f)[0], span({{3, 1}}, -0.0f)[1]);
    EXPECT_EQ(span({{5, 2}, {19, 0}}, 1.0f), (std::array<int, 2>{5, 19}));
    EXPECT_EQ(span({{9, 3}}, 0.5f), (std::array<int, 2>{9, 9}));
    EXPECT_EQ(span({{0, 0}, {7, 3}}, 2.0f), (std::array<int, 2>{0, 7}));
    EXPECT_EQ(span({{20, 1}}, 1.0f), (std::array<int, 2>{20, 20}));
    EXPECT_EQ(span({{12, 2}}, std::nanf("")), (std::array<int, 2>{12, 12}));
    EXPECT_EQ(span({{6, 0}, {14, 1}}, -1e-30f), (std::array<int, 2>{6, 14}));
}
