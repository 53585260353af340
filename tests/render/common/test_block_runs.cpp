// The runs of visible min-max blocks of a slice stack, on a volume whose nonzero voxels are
// known: per slice, which row pairs have runs and the range of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "render/common/slice_stack.hpp"

using namespace fsw;

TEST(BlockRuns, RowsWithRunsBoundTheRowPairsThatHaveRuns) {
    const Dims dims{20, 17, 6};
    // Slice k has nonzero voxels at i = 5 and i = 13 in rows j in [2 + k, 9 + k / 2]; slice 4
    // has none.
    auto rowsOf = [](int k) { return std::array<int, 2>{2 + k, 9 + k / 2}; };
    std::vector<float> v(std::size_t(dims[0] * dims[1] * dims[2]), 0.0f);
    for (int k = 0; k < 6; ++k) {
        if (k == 4) continue;
        for (int j = rowsOf(k)[0]; j <= rowsOf(k)[1]; ++j)
            for (int i : {5, 13}) v[std::size_t((k * dims[1] + j) * dims[0] + i)] = 0.5f;
    }
    const SliceStack s = SliceStack::build(StackSource::ofNormalized(v, dims), {0, 1, 2}, false, 2);
    const VisibleBlockRuns runs = VisibleBlockRuns::build(
        s, [](float, float hi) { return hi <= 0; }, 2);
    ASSERT_EQ(runs.rowsWithRuns.size(), 6u);
    for (int k = 0; k < 6; ++k) {
        const std::array<int, 2> has = runs.rowsWithRuns[std::size_t(k)];
        // Row pair j0 reads rows j0 and j0 + 1: it sees the rows [first - 1, last].
        if (k == 4) {
            EXPECT_GT(has[0], has[1]) << "slice " << k;
        } else {
            EXPECT_EQ(has[0], rowsOf(k)[0] - 1) << "slice " << k;
            EXPECT_EQ(has[1], rowsOf(k)[1]) << "slice " << k;
        }
        for (int j0 = 0; j0 < s.J; ++j0) {
            const bool inside = j0 >= has[0] && j0 <= has[1];
            const int n = runs.count(std::size_t(k) * std::size_t(s.J) + std::size_t(j0));
            EXPECT_EQ(n > 0, inside) << "slice " << k << " row pair " << j0;
            // Both voxels' blocks (i = 5 in block 0; i = 13 in block 1, which spans 8 .. 16).
            if (inside) {
                EXPECT_EQ(n, 1) << "slice " << k << " row pair " << j0;
            }
        }
    }
}
