// Volume container: typed access, range, normalization, size checks.
#include <gtest/gtest.h>

#include "fsw/error.hpp"
#include "fsw/volume.hpp"

using namespace fsw;

TEST(Volume, TypedAccessAndNormalization) {
    Volume v({3, 2, 2}, ScalarType::Int16, {1, 2, 3});
    v.setValueAt(v.index(2, 1, 1), -100);
    v.setValueAt(v.index(0, 0, 0), 300);
    v.updateRange();
    EXPECT_EQ(v.rangeMin(), -100);
    EXPECT_EQ(v.rangeMax(), 300);
    EXPECT_FLOAT_EQ(v.normalized(0, 0, 0), 1.0f);
    EXPECT_FLOAT_EQ(v.normalized(2, 1, 1), 0.0f);
    EXPECT_FLOAT_EQ(v.normalized(1, 0, 0), 0.25f);
    EXPECT_EQ(v.spacing()[2], 3);
}

TEST(Volume, RefusesAbsurdSizesBeforeAllocating) {
    EXPECT_THROW(Volume({0, 4, 4}, ScalarType::UInt8), InputError);
    EXPECT_THROW(Volume({-1, 4, 4}, ScalarType::UInt8), InputError);
    // Product overflows 64 bits.
    EXPECT_THROW(Volume({int64_t(1) << 40, int64_t(1) << 40, int64_t(1) << 40}, ScalarType::UInt8),
                 InputError);
    // Within 64 bits, beyond the voxel limit.
    EXPECT_THROW(Volume({100000, 100000, 1000}, ScalarType::Float32), InputError);
    // 2^36 voxels: beyond the voxel limit whatever the machine's memory; the message names
    // the source.
    try {
        checkVolumeSize({4096, 4096, 4096}, 1, "big.nrrd");
        ADD_FAILURE() << "2^36 voxels accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("big.nrrd"), std::string::npos) << e.what();
    }
}

TEST(Volume, NanIsRefusedWithVoxelPosition) {
    Volume v({2, 2, 2}, ScalarType::Float32);
    v.setValueAt(v.index(1, 0, 1), std::numeric_limits<double>::quiet_NaN());
    try {
        v.updateRange();
        FAIL() << "NaN accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("(1, 0, 1)"), std::string::npos) << e.what();
    }
}
