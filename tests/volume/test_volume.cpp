// Volume container: typed access, range, normalization, size checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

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

TEST(Volume, NewScalarTypesKeepTheirValuesAndNames) {
    struct Case {
        ScalarType type;
        const char* name;
        std::size_t size;
        double lo, hi;  // the type's range: values beyond it are clamped
    };
    const Case cases[] = {{ScalarType::Int8, "int8", 1, -128, 127},
                          {ScalarType::Int32, "int32", 4, -2147483648.0, 2147483647.0},
                          {ScalarType::UInt32, "uint32", 4, 0, 4294967295.0},
                          {ScalarType::Float64, "float64", 8, -1e300, 1e300}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        EXPECT_EQ(scalarSize(c.type), c.size);
        EXPECT_STREQ(scalarName(c.type), c.name);
        EXPECT_EQ(parseScalarType(c.name), c.type);
        Volume v({3, 1, 1}, c.type);
        EXPECT_EQ(v.byteSize(), 3 * c.size);
        v.setValueAt(0, c.lo);
        v.setValueAt(1, c.hi);
        v.setValueAt(2, 7.4);
        EXPECT_EQ(v.valueAt(0), c.lo);
        EXPECT_EQ(v.valueAt(1), c.hi);
        EXPECT_EQ(v.valueAt(2), c.type == ScalarType::Float64 ? 7.4 : 7.0);
        v.updateRange();
        EXPECT_EQ(v.rangeMin(), c.lo);
        EXPECT_EQ(v.rangeMax(), c.hi);
        EXPECT_FLOAT_EQ(v.normalized(1, 0, 0), 1.0f);
        if (c.type != ScalarType::Float64) {  // clamped, not wrapped
            v.setValueAt(0, c.lo - 1000);
            v.setValueAt(1, c.hi + 1000);
            EXPECT_EQ(v.valueAt(0), c.lo);
            EXPECT_EQ(v.valueAt(1), c.hi);
        }
        EXPECT_EQ(isFloatType(c.type), c.type == ScalarType::Float64);
    }
    for (const char* alias : {"char", "signed char", "schar", "int8_t", "i8"})
        EXPECT_EQ(parseScalarType(alias), ScalarType::Int8) << alias;
    for (const char* alias : {"int", "INT32", "int32_t", "i32"})
        EXPECT_EQ(parseScalarType(alias), ScalarType::Int32) << alias;
    for (const char* alias : {"uint", "unsigned int", "uint32_t", "u32"})
        EXPECT_EQ(parseScalarType(alias), ScalarType::UInt32) << alias;
    for (const char* alias : {"double", "f64", "Float64"})
        EXPECT_EQ(parseScalarType(alias), ScalarType::Float64) << alias;
    try {
        parseScalarType("int64", "--type");
        ADD_FAILURE() << "int64 accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--type"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("float64"), std::string::npos) << e.what();
    }
    // The original four keep their values (ABI of 1.0).
    EXPECT_EQ(int(ScalarType::UInt8), 0);
    EXPECT_EQ(int(ScalarType::Float32), 3);
}

TEST(Volume, FillNanTakesTheFiniteMinimumAndKeepsInfRefused) {
    Volume v({3, 2, 1}, ScalarType::Float64);
    const double values[] = {5, std::nan(""), -2.5, 8, std::nan(""), 1};
    for (int i = 0; i < 6; ++i) v.setValueAt(i, values[i]);
    EXPECT_EQ(v.fillNan(), 2);
    EXPECT_EQ(v.valueAt(1), -2.5);
    EXPECT_EQ(v.valueAt(4), -2.5);
    EXPECT_EQ(v.rangeMin(), -2.5);
    EXPECT_EQ(v.rangeMax(), 8);
    EXPECT_EQ(v.fillNan(), 0);
    v.setValueAt(0, std::numeric_limits<double>::infinity());
    EXPECT_THROW(v.fillNan(), InputError);
    Volume u({2, 2, 2}, ScalarType::UInt16);
    EXPECT_EQ(u.fillNan(), 0);
}

TEST(Volume, HistogramCountsNormalizedValuesPerBin) {
    fsw::Volume v({4, 2, 1}, fsw::ScalarType::UInt8);
    const double values[8] = {0, 10, 20, 30, 40, 39, 100, 100};  // range [0, 100]
    for (int64_t i = 0; i < 8; ++i) v.setValueAt(i, values[i]);
    v.updateRange();
    // Bins of 25: [0, 25) holds 0, 10, 20; [25, 50) 30, 40, 39; [75, 100] both 100s.
    EXPECT_EQ(v.histogram(4), (std::vector<uint64_t>{3, 3, 0, 2}));
    EXPECT_EQ(v.histogram(1), (std::vector<uint64_t>{8}));
    // Every second voxel (at most 4 read): 0, 20, 40, 100.
    EXPECT_EQ(v.histogram(4, 4), (std::vector<uint64_t>{2, 1, 0, 1}));
    fsw::Volume flat({3, 1, 1}, fsw::ScalarType::Float32);
    flat.updateRange();
    EXPECT_EQ(flat.histogram(2), (std::vector<uint64_t>{3, 0}));
    EXPECT_THROW(v.histogram(0), fsw::InputError);
    EXPECT_THROW(v.histogram(4, -1), fsw::InputError);
}
