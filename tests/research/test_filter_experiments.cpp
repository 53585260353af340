// The thesis's slice-resampling findings (Figs. 6.6 and 6.9) as numbers, on the experiments
// that fsw-bench zoom-error / shift-error print (host/filters/experiments.hpp): zero padding
// has the lowest RMS at every zoom 2..10, the phase shift at every sub-sample shift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "research/experiments.hpp"
#include "fsw/generators.hpp"

using namespace fsw;
using namespace fsw::experiments;

namespace {

double bestFilter(const ErrorTable& t, std::size_t row) {
    const auto& r = t.rms[row];
    return *std::min_element(r.begin(), r.begin() + std::ptrdiff_t(t.fdIndex()));
}

void print(const ErrorTable& t) {
    for (std::size_t r = 0; r < t.rms.size(); ++r)
        std::printf("[ %s ] %s %-5g fd %.3e, best filter %.3e (ratio %.1f)\n", t.experiment.c_str(),
                    t.parameter.c_str(), t.parameters[r], t.rms[r][t.fdIndex()], bestFilter(t, r),
                    bestFilter(t, r) / t.rms[r][t.fdIndex()]);
}

}  // namespace

TEST(FilterExperiments, Slice) {
    const auto s = mlExtendedSliceZ0();
    ASSERT_EQ(s.size(), std::size_t(kSliceSize * kSliceSize));
    const MarschnerLobbField ml = MarschnerLobbField::extended();
    EXPECT_NEAR(ml.physicalPoint({0, 0, double(kSliceZ)})[2], 0.0, 1e-15);  // z = 0
    const Volume v = ml.sample();
    for (int j = 0; j < kSliceSize; j += 5)
        for (int i = 0; i < kSliceSize; i += 3)
            EXPECT_NEAR(s[i + kSliceSize * j], v.value(i, j, kSliceZ), 1e-7);
}

// Fig. 6.6 with the thesis's set-up (zero boundary, a frame of 15 samples of the zoomed
// slice): zero padding is the lowest at every factor, by 2.4x (z = 10) to 4.7x (z = 2).
// It stays the lowest with clamped borders and a frame of 3 original samples (3 z fine).
TEST(FilterExperiments, ZeroPaddingZoomIsBest) {
    for (bool thesis : {true, false}) {
        ZoomErrorOptions o;
        if (!thesis) {
            o.boundary = Boundary::Clamp;
            o.frameUnit = FrameUnit::Original;
            o.frame = 3;
        }
        const ErrorTable t = zoomError(o);
        ASSERT_EQ(t.rms.size(), 9u);
        ASSERT_EQ(t.methods.back(), "fd");
        print(t);
        for (std::size_t r = 0; r < t.rms.size(); ++r) {
            EXPECT_EQ(t.lengths[r], 41 * int64_t(t.parameters[r]));
            const double fd = t.rms[r][t.fdIndex()];
            for (std::size_t m = 0; m < t.fdIndex(); ++m)
                EXPECT_LT(fd, t.rms[r][m]) << "zoom " << t.parameters[r] << " vs " << t.methods[m]
                                           << (thesis ? " (thesis set-up)" : " (clamp)");
            EXPECT_LT(fd, 0.5 * bestFilter(t, r)) << "zoom " << t.parameters[r];
            EXPECT_GT(fd, 1e-3);  // not zero: ML is not band-limited on 41 samples (aliasing)
        }
    }
}

// Fig. 6.9 (zero boundary, a 7-sample frame): the phase shift is the lowest at every shift
// strictly between 0 and 1 (by 4.5x or more); at 0 and 1 the DO filters are exact and the
// phase shift ties them to rounding; the DN (approximating) filters never are exact.
TEST(FilterExperiments, PhaseShiftIsBest) {
    const ErrorTable t = shiftError();
    ASSERT_EQ(t.rms.size(), 21u);
    print(t);
    for (std::size_t r = 0; r < t.rms.size(); ++r) {
        const double s = t.parameters[r], fd = t.rms[r][t.fdIndex()];
        for (std::size_t m = 0; m < t.fdIndex(); ++m) {
            const bool exactDo = filterInfo(kAllFilters[m]).interpolating && (r == 0 || r == 20);
            if (exactDo) {
                EXPECT_EQ(t.rms[r][m], 0.0) << t.methods[m] << " at shift " << s;
                EXPECT_LT(fd, 1e-14) << "shift " << s;
            } else {
                EXPECT_LT(fd, t.rms[r][m]) << "shift " << s << " vs " << t.methods[m];
            }
        }
        if (r != 0 && r != 20) {
            EXPECT_LT(fd, bestFilter(t, r) / 4) << "shift " << s;
        }
        EXPECT_GT(t.rms[r][2], 1e-2);  // DN C2 2EF (B-spline) blurs at every shift
    }
    // With clamped borders and a 3-sample frame the phase shift is still the lowest.
    ShiftErrorOptions o;
    o.boundary = Boundary::Clamp;
    o.frame = 3;
    o.steps = 5;
    const ErrorTable c = shiftError(o);
    for (std::size_t r = 1; r + 1 < c.rms.size(); ++r)
        EXPECT_LT(c.rms[r][c.fdIndex()], bestFilter(c, r)) << "clamp, shift " << c.parameters[r];
}

TEST(FilterExperiments, BadOptions) {
    ZoomErrorOptions z;
    z.frame = 41;  // 2 * 41 >= 82 at zoom 2
    EXPECT_THROW(zoomError(z), std::invalid_argument);
    ShiftErrorOptions s;
    s.steps = 1;
    EXPECT_THROW(shiftError(s), std::invalid_argument);
}
