// The classic and pre-integrated renderers' own copy of an 8-bit volume and their slice stacks:
// codes alone where the taps are coded (no float copy), the stacks of other principal axes
// dropped under RenderOptions::memoryBudget with the same images, and a frame whose own stack
// cannot fit refused before allocating.
#include <gtest/gtest.h>

#include <string>

#include "fsw/error.hpp"
#include "render/classic/classic_renderer.hpp"
#include "render/preintegrated/preintegrated_renderer.hpp"
#include "support/coded_taps.hpp"
#include "support/noisy_block.hpp"
#include "support/test_views.hpp"

using namespace fsw;

namespace {

const TransferFunction& rampTf() {
    static const TransferFunction tf({{0.0, 0.2, 0.6, 1.0, 0.0}, {1.0, 1.0, 0.8, 0.3, 0.6}});
    return tf;
}

// Views whose principal axes are z (azimuth 0) and x (azimuth 90).
const View kAlongZ = test::viewOf({0, 10}, 64, 64);
const View kAlongX = test::viewOf({90, 10}, 64, 64);

template <typename Renderer>
void expectCodesAloneAndBudgetedAxes() {
    test::CodedTaps on(true);
    const Volume vol = test::noisyBlock({96, 80, 72}, {8, 6, 5}, {88, 74, 66}, 3);
    ASSERT_EQ(vol.type(), ScalarType::UInt8);
    const double voxels = double(vol.voxelCount());
    Renderer free(vol);
    const Image z = free.render(rampTf(), kAlongZ, {});
    const uint64_t oneAxis = free.memoryBytes();
    // The stack's codes (1 byte a voxel) where float taps hold 4; the volume's own copy is its
    // codes either way, the blocks and tables are the same.
    {
        test::CodedTaps off(false);
        Renderer floats(vol);
        EXPECT_TRUE(floats.render(rampTf(), kAlongZ, {}).pixels().size() == z.pixels().size());
        EXPECT_GT((double(floats.memoryBytes()) - double(oneAxis)) / voxels, 2.9);
    }
    const Image x = free.render(rampTf(), kAlongX, {});
    EXPECT_GT(free.memoryBytes(), oneAxis + uint64_t(voxels));  // both stacks kept

    // A budget with room for the volume's codes and one axis's stack (codes and blocks, about
    // 3.1 bytes a voxel in all) but not two: the other's stack goes, the images stay.
    RenderOptions tight;
    tight.memoryBudget = uint64_t(3.6 * voxels);
    Renderer budgeted(vol);
    EXPECT_TRUE(budgeted.render(rampTf(), kAlongZ, tight).pixels() == z.pixels());
    EXPECT_TRUE(budgeted.render(rampTf(), kAlongX, tight).pixels() == x.pixels());
    EXPECT_LT(double(budgeted.memoryBytes()), double(oneAxis) + 0.25 * voxels);
    EXPECT_TRUE(budgeted.render(rampTf(), kAlongZ, tight).pixels() == z.pixels());

    // A budget below the volume's copy and one stack: refused, naming the budget.
    RenderOptions tiny;
    tiny.memoryBudget = uint64_t(1.5 * voxels);
    Renderer refused(vol);
    try {
        refused.render(rampTf(), kAlongZ, tiny);
        ADD_FAILURE() << "a frame over the budget was rendered";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos) << e.what();
    }
    // Without the budget the same renderer still renders.
    EXPECT_TRUE(refused.render(rampTf(), kAlongZ, {}).pixels() == z.pixels());
}

}  // namespace

TEST(StackBudget, ClassicKeepsCodesAloneAndDropsOtherAxesUnderTheBudget) {
    expectCodesAloneAndBudgetedAxes<ClassicRenderer>();
}

TEST(StackBudget, PreintegratedKeepsCodesAloneAndDropsOtherAxesUnderTheBudget) {
    expectCodesAloneAndBudgetedAxes<PreintegratedRenderer>();
}
