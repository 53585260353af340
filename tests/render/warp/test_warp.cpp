// The warp (intermediate image -> final image) against a plain per-pixel reference loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "fsw/factorization.hpp"
#include "fsw/view.hpp"
#include "render/warp/warp.hpp"
#include "support/avx2_switch.hpp"
#include "testing/renderer_traits.hpp"
#include "util/image_spans.hpp"

using namespace fsw;

namespace {

// The warp as a straightforward loop over every output pixel: (u, v) by the inverse affine
// map, the full filter over bounds-checked taps (zero outside the image), then the clamps.
// Same arithmetic, in the same order, as the optimized warp, which may skip pixels whose taps
// are all zero (their sum is +0 here too).
Image referenceWarp(const Image& inter, const ShearWarp& sw, int width, int height,
                    WarpFilter filter, std::array<double, 2> uvScale) {
    Image out(width, height);
    const std::array<double, 6> A = sw.inverseWarpAffine();
    const double a00 = A[0] * uvScale[0], a01 = A[1] * uvScale[0];
    const double a10 = A[2] * uvScale[1], a11 = A[3] * uvScale[1];
    const double b0 = A[4] * uvScale[0], b1 = A[5] * uvScale[1];
    const int W = inter.width(), H = inter.height();
    auto texel = [&](int x, int y) -> const float* {
        static const float zero[4] = {0, 0, 0, 0};
        if (x < 0 || y < 0 || x >= W || y >= H) return zero;
        return inter.at(x, y);
    };
    auto catmullRom = [](float t, float w[4]) {
        const float t2 = t * t, t3 = t2 * t;
        w[0] = 0.5f * (-t3 + 2 * t2 - t);
        w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
        w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
        w[3] = 0.5f * (t3 - t2);
    };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double u = a00 * x + a01 * double(y) + b0;
            const double v = a10 * x + a11 * double(y) + b1;
            if (u < -2 || v < -2 || u > W + 1 || v > H + 1) continue;
            const int iu = int(std::floor(u)), iv = int(std::floor(v));
            const float fu = float(u - iu), fv = float(v - iv);
            float acc[4] = {0, 0, 0, 0};
            if (filter == WarpFilter::Bilinear) {
                const float wu[2] = {1 - fu, fu}, wv[2] = {1 - fv, fv};
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const float* t = texel(iu + dx, iv + dy);
                        const float w = wu[dx] * wv[dy];
                        for (int c = 0; c < 4; ++c) acc[c] += w * t[c];
                    }
            } else {
                float wu[4], wv[4];
                catmullRom(fu, wu);
                catmullRom(fv, wv);
                for (int dy = 0; dy < 4; ++dy)
                    for (int dx = 0; dx < 4; ++dx) {
                        const float* t = texel(iu + dx - 1, iv + dy - 1);
                        const float w = wu[dx] * wv[dy];
                        for (int c = 0; c < 4; ++c) acc[c] += w * t[c];
                    }
            }
            float* p = out.at(x, y);
            p[3] = std::clamp(acc[3], 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) p[c] = std::clamp(acc[c], 0.0f, p[3]);
        }
    return out;
}

// Random premultiplied RGBA: a zero border `border` pixels wide (none when 0), zero rows,
// zero runs and isolated texels inside, some opaque texels.
Image randomIntermediate(int w, int h, int border, std::mt19937& rng) {
    Image img(w, h);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    const int zeroRow = h / 3;
    for (int y = border; y < h - border; ++y) {
        if (y == zeroRow) continue;
        const int lo = border + int(U(rng) * float(w / 4));
        const int hi = w - border - 1 - int(U(rng) * float(w / 4));
        for (int x = lo; x <= hi; ++x) {
            if (U(rng) < 0.15f) continue;  // holes
            float* p = img.at(x, y);
            const float a = U(rng) < 0.1f ? 1.0f : U(rng);
            p[3] = a;
            for (int c = 0; c < 3; ++c) p[c] = a * U(rng);
        }
    }
    return img;
}

bool sameBits(const Image& a, const Image& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(float)) ==
               0;
}

struct WarpCase {
    View view;
    Dims dims;
    Vec3d spacing;
    std::array<double, 2> uvScale;
};

std::vector<WarpCase> warpCases() {
    std::vector<WarpCase> cases;
    const struct {
        double az, el, roll, zoom;
    } views[] = {{0, 0, 0, 1},     {30, 10, 0, 1},      {-65, 20, 15, 1.3}, {120, -35, 40, 0.7},
                 {95, 50, -20, 2}, {10, 80, 5, 1},      {200, -70, 90, 1},  {45, 35.26, 0, 3},
                 {90, 0, 0, 1},    {180, 45, 135, 1.1}, {270, -5, -45, 0.5}};
    int n = 0;
    for (const auto& v : views) {
        WarpCase c;
        c.view.azimuth = v.az;
        c.view.elevation = v.el;
        c.view.roll = v.roll;
        c.view.zoom = v.zoom;
        c.view.width = 97 + 13 * (n % 3);
        c.view.height = 83 + 11 * (n % 2);
        c.dims = n % 2 ? Dims{40, 33, 27} : Dims{31, 45, 38};
        c.spacing = n % 3 == 1 ? Vec3d{1, 0.7, 1.6} : Vec3d{1, 1, 1};
        c.uvScale = n % 4 == 3 ? std::array<double, 2>{2, 1.5} : std::array<double, 2>{1, 1};
        cases.push_back(c);
        ++n;
    }
    return cases;
}

}  // namespace

TEST(Warp, MatchesReferenceLoopBitForBit) {
    std::mt19937 rng(12345);
    for (const WarpCase& c : warpCases()) {
        const ShearWarp sw = factorize(viewMatrix(c.view, c.dims, c.spacing), c.dims, c.spacing);
        const int W = int(std::ceil(sw.interWidth * c.uvScale[0]));
        const int H = int(std::ceil(sw.interHeight * c.uvScale[1]));
        for (int border : {3, 1, 0}) {
            const Image inter = randomIntermediate(W, H, border, rng);
            for (WarpFilter f : {WarpFilter::Bilinear, WarpFilter::CatmullRom}) {
                const Image ref =
                    referenceWarp(inter, sw, c.view.width, c.view.height, f, c.uvScale);
                for (int run = 0; run < 4; ++run) {
                    // One and two threads, each with the AVX2 loop (where the CPU has it) and
                    // without.
                    const int threads = 1 + run % 2;
                    const bool simd = run < 2;
                    test::Avx2Switch keep;
                    setAvx2Enabled(simd);
                    const Image out =
                        warpImage(inter, sw, c.view.width, c.view.height, f, threads, c.uvScale);
                    const std::string what =
                        "azimuth " + std::to_string(c.view.azimuth) + " elevation " +
                        std::to_string(c.view.elevation) + " border " + std::to_string(border) +
                        (f == WarpFilter::Bilinear ? " bilinear" : " catmull-rom") + " threads " +
                        std::to_string(threads) + (simd ? " avx2" : " portable");
                    ASSERT_EQ(out.width(), c.view.width) << what;
                    ASSERT_EQ(out.height(), c.view.height) << what;
                    EXPECT_EQ(test::maxAbsDiff(out, ref), 0.0) << what;
                    EXPECT_TRUE(sameBits(out, ref)) << what;
                }
            }
        }
    }
}

TEST(Warp, ReusedBufferGivesTheFreshResult) {
    std::mt19937 rng(777);
    for (const WarpCase& c : warpCases()) {
        const ShearWarp sw = factorize(viewMatrix(c.view, c.dims, c.spacing), c.dims, c.spacing);
        const int W = int(std::ceil(sw.interWidth * c.uvScale[0]));
        const int H = int(std::ceil(sw.interHeight * c.uvScale[1]));
        const Image inter = randomIntermediate(W, H, 2, rng);
        for (WarpFilter f : {WarpFilter::Bilinear, WarpFilter::CatmullRom}) {
            // The portable loops' image; the reused buffers below take the AVX2 loops.
            Image fresh;
            {
                test::Avx2Switch keep;
                setAvx2Enabled(false);
                fresh = warpImage(inter, sw, c.view.width, c.view.height, f, 2, c.uvScale);
            }
            // A buffer of the right size holding garbage: every pixel must be rewritten.
            Image reused(c.view.width, c.view.height);
            std::fill(reused.pixels().begin(), reused.pixels().end(), 7.5f);
            const float* data = reused.pixels().data();
            warpImageInto(reused, inter, sw, c.view.width, c.view.height, f, 2, c.uvScale);
            EXPECT_EQ(reused.pixels().data(), data);  // the buffer was kept
            EXPECT_TRUE(sameBits(reused, fresh));
            // Again into the now filled buffer, on one thread.
            warpImageInto(reused, inter, sw, c.view.width, c.view.height, f, 1, c.uvScale);
            EXPECT_TRUE(sameBits(reused, fresh));
            // A buffer of another size is replaced.
            Image other(5, 7);
            std::fill(other.pixels().begin(), other.pixels().end(), -1.0f);
            warpImageInto(other, inter, sw, c.view.width, c.view.height, f, 1, c.uvScale);
            EXPECT_TRUE(sameBits(other, fresh));
        }
    }
}

TEST(Warp, ZeroIntermediateGivesZeroImage) {
    const Dims dims{20, 24, 18};
    const Vec3d sp{1, 1, 1};
    View view;
    view.azimuth = 33;
    view.elevation = -12;
    view.width = 64;
    view.height = 48;
    const ShearWarp sw = factorize(viewMatrix(view, dims, sp), dims, sp);
    const Image inter(sw.interWidth, sw.interHeight);
    for (WarpFilter f : {WarpFilter::Bilinear, WarpFilter::CatmullRom}) {
        Image out(64, 48);
        std::fill(out.pixels().begin(), out.pixels().end(), 3.0f);
        warpImageInto(out, inter, sw, 64, 48, f, 2);
        EXPECT_TRUE(sameBits(out, Image(64, 48)));
    }
}

// Frames warped one after another into one image: each frame zeroes only the pixels the
// image's record of nonzero spans (kept by the last warp) names, and must still give the fresh
// image. The footprint shrinks from frame to frame, so a record too narrow leaves old pixels.
// Any write through at() or pixels(), or forgetSpans(), drops the record; the next warp then
// clears everything.
TEST(Warp, RecordedSpansClearTheLastFrame) {
    std::mt19937 rng(4242);
    const Dims dims{36, 30, 28};
    const Vec3d sp{1, 1, 1};
    const struct {
        double az, el, zoom;
    } frames[] = {{10, 5, 2.5}, {40, 20, 1.2}, {75, -30, 0.6}, {130, 60, 0.4}, {200, 0, 1.8}};
    for (WarpFilter f : {WarpFilter::Bilinear, WarpFilter::CatmullRom})
        for (int threads : {1, 2}) {
            Image out;
            const Image& seen = out;  // read without forgetting the record
            int n = 0;
            for (const auto& fr : frames) {
                View view;
                view.azimuth = fr.az;
                view.elevation = fr.el;
                view.zoom = fr.zoom;
                view.width = 90;
                view.height = 70;
                const ShearWarp sw = factorize(viewMatrix(view, dims, sp), dims, sp);
                const Image inter = randomIntermediate(sw.interWidth, sw.interHeight, 1, rng);
                const std::string what =
                    std::string(f == WarpFilter::Bilinear ? "bilinear" : "catmull-rom") +
                    " threads " + std::to_string(threads) + " frame " + std::to_string(n);
                if (n == 2) {  // a pointer kept from before, written, then the record dropped
                    const_cast<float*>(seen.at(0, 0))[1] = 0.75f;
                    out.forgetSpans();
                }
                if (n == 3) out.at(1, 1)[2] = 0.25f;  // outside any footprint; forgets
                if (n == 4) out.pixels()[0] = 0.5f;
                EXPECT_EQ(ImageSpanAccess::knownSpans(seen) != nullptr, n == 1) << what;
                warpImageInto(out, inter, sw, 90, 70, f, threads);
                EXPECT_TRUE(sameBits(seen, warpImage(inter, sw, 90, 70, f, 1))) << what;
                // The record after the frame: every pixel outside it is zero.
                const auto* spans = ImageSpanAccess::knownSpans(seen);
                ASSERT_NE(spans, nullptr) << what;
                int drawnRows = 0;
                for (int y = 0; y < 70; ++y) {
                    const std::array<int, 2> s = (*spans)[std::size_t(y)];
                    drawnRows += s[0] <= s[1];
                    for (int x = 0; x < 90; ++x)
                        if (x < s[0] || x > s[1]) {
                            for (int c = 0; c < 4; ++c)
                                ASSERT_EQ(seen.at(x, y)[c], 0.0f)
                                    << what << " pixel " << x << ", " << y;
                        }
                }
                EXPECT_GT(drawnRows, 0) << what;
                ++n;
            }
        }
}

// The intermediate image's own record of its nonzero spans (kept by the AVX2 compositors)
// replaces the warp's scan: a tight record and a loose one give the scanned image.
TEST(Warp, IntermediateRecordGivesTheScannedImage) {
    std::mt19937 rng(99);
    for (const WarpCase& c : warpCases()) {
        const ShearWarp sw = factorize(viewMatrix(c.view, c.dims, c.spacing), c.dims, c.spacing);
        const Image plain = randomIntermediate(sw.interWidth, sw.interHeight, 2, rng);
        ASSERT_EQ(ImageSpanAccess::knownSpans(plain), nullptr);
        for (bool tight : {true, false}) {
            Image inter = plain;
            std::vector<std::array<int, 2>>& spans = ImageSpanAccess::spans(inter);
            const Image& seen = inter;
            for (int y = 0; y < inter.height(); ++y) {
                int lo = inter.width(), hi = -1;
                for (int x = 0; x < inter.width(); ++x)
                    for (int ch = 0; ch < 4; ++ch)
                        if (seen.at(x, y)[ch] != 0) {
                            lo = std::min(lo, x);
                            hi = x;
                        }
                spans[std::size_t(y)] =
                    tight ? std::array<int, 2>{lo, hi}
                          : std::array<int, 2>{std::max(0, lo - 5),
                                               std::min(inter.width() - 1, hi + 3)};
            }
            ImageSpanAccess::declareKnown(inter);
            ASSERT_NE(ImageSpanAccess::knownSpans(seen), nullptr);
            for (WarpFilter f : {WarpFilter::Bilinear, WarpFilter::CatmullRom})
                EXPECT_TRUE(sameBits(warpImage(seen, sw, c.view.width, c.view.height, f, 2),
                                     warpImage(plain, sw, c.view.width, c.view.height, f, 2)))
                    << "azimuth " << c.view.azimuth << (tight ? " tight" : " loose");
        }
    }
}
