// The shear-warp factorization: warp(shear(p)) == M'(p) for random views covering every
// principal axis and shear-sign case, compositing order, intermediate image bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "fsw/error.hpp"
#include "fsw/factorization.hpp"
#include "fsw/view.hpp"

using namespace fsw;

namespace {

struct RandomView {
    View view;
    Dims dims;
    Vec3d spacing;
};

RandomView randomView(std::mt19937& rng, bool useMatrix) {
    std::uniform_real_distribution<double> ang(-180, 180), z(0.3, 3), sp(0.5, 2.5);
    std::uniform_int_distribution<int> n(2, 70);
    RandomView r;
    r.view.azimuth = ang(rng);
    r.view.elevation = ang(rng) / 2;
    r.view.roll = ang(rng);
    r.view.zoom = z(rng);
    r.view.width = 300;
    r.view.height = 200;
    if (useMatrix) {
        // An arbitrary (non-orthogonal) affine map.
        std::uniform_real_distribution<double> e(-1, 1);
        Mat4 m = Mat4::identity();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 4; ++j) m.m[i][j] = e(rng);
        r.view.matrix = m;
    }
    r.dims = {n(rng), n(rng), n(rng)};
    r.spacing = {sp(rng), sp(rng), sp(rng)};
    return r;
}

}  // namespace

TEST(Factorization, WarpOfShearEqualsProjectionForRandomViews) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> u01(0, 1);
    std::set<std::pair<int, int>> cases;  // (principal axis, shear sign case)
    std::set<std::pair<int, bool>> orders;
    for (int t = 0; t < 3000; ++t) {
        const RandomView rv = randomView(rng, t % 3 == 2);
        const Mat4 M = viewMatrix(rv.view, rv.dims, rv.spacing);
        const ShearWarp f = factorize(M, rv.dims, rv.spacing);
        cases.insert({f.principalAxis, (f.si >= 0 ? 1 : 0) + (f.sj >= 0 ? 2 : 0)});
        orders.insert({f.principalAxis, f.frontIsK0});
        double scale = 1;
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 4; ++c) scale = std::max(scale, std::abs(M.m[r][c]));
        for (int p = 0; p < 10; ++p) {
            const Vec3 ijk{u01(rng) * (f.permDims[0] - 1), u01(rng) * (f.permDims[1] - 1),
                           u01(rng) * (f.permDims[2] - 1)};
            const auto uv = f.shear(ijk);
            const auto xy = f.applyWarp(uv[0], uv[1]);
            const Vec3 ref = f.mPrime.apply(ijk);
            ASSERT_NEAR(xy[0], ref[0], 1e-10 * scale * 100) << "view " << t;
            ASSERT_NEAR(xy[1], ref[1], 1e-10 * scale * 100) << "view " << t;
            // M' is M composed with the permutation.
            const Vec3 viaObject = M.apply(f.toXYZ(ijk));
            for (int a = 0; a < 3; ++a) ASSERT_NEAR(viaObject[a], ref[a], 1e-9 * scale * 100);
            // Inverse warp round trip.
            const auto back = f.inverseWarp(xy[0], xy[1]);
            ASSERT_NEAR(back[0], uv[0], 1e-6);
            ASSERT_NEAR(back[1], uv[1], 1e-6);
        }
    }
    EXPECT_EQ(cases.size(), 12u) << "not every axis/sign case was exercised";
    EXPECT_EQ(orders.size(), 6u) << "not every axis/order case was exercised";
}

TEST(Factorization, PrincipalAxisIsLargestViewComponentAndShearIsBounded) {
    std::mt19937 rng(99);
    for (int t = 0; t < 500; ++t) {
        RandomView rv = randomView(rng, false);
        rv.spacing = {1, 1, 1};
        const Mat4 M = viewMatrix(rv.view, rv.dims, rv.spacing);
        const ShearWarp f = factorize(M, rv.dims, rv.spacing);
        const Vec3 v = viewDirection(M);
        for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(v[a]), std::abs(v[f.principalAxis]) + 1e-12);
        // Isotropic voxels: |s| <= 1 for the principal axis.
        EXPECT_LE(std::abs(f.si), 1 + 1e-12);
        EXPECT_LE(std::abs(f.sj), 1 + 1e-12);
    }
}

TEST(Factorization, RaysAreSlicePointsWithEqualShearedPosition) {
    // Points of one (u, v) on consecutive slices project to one image pixel, the front slice
    // has the smaller depth, and their physical distance is the sample distance.
    std::mt19937 rng(7);
    for (int t = 0; t < 500; ++t) {
        const RandomView rv = randomView(rng, false);
        const Mat4 M = viewMatrix(rv.view, rv.dims, rv.spacing);
        const ShearWarp f = factorize(M, rv.dims, rv.spacing);
        const double u = 0.3 * f.interWidth, v = 0.6 * f.interHeight;
        auto onSlice = [&](double k) { return Vec3{u - f.offsetI(k), v - f.offsetJ(k), k}; };
        const double K1 = double(f.permDims[2] - 1);
        const Vec3 p0 = f.mPrime.apply(onSlice(0)), p1 = f.mPrime.apply(onSlice(K1));
        EXPECT_NEAR(p0[0], p1[0], 1e-8);
        EXPECT_NEAR(p0[1], p1[1], 1e-8);
        if (K1 > 0) {
            EXPECT_EQ(f.frontIsK0, p0[2] < p1[2]) << "view " << t;
        }
        const Vec3 a = f.toXYZ(onSlice(3)), b = f.toXYZ(onSlice(4));
        double d2 = 0;
        for (int c = 0; c < 3; ++c) d2 += std::pow((a[c] - b[c]) * rv.spacing[c], 2);
        EXPECT_NEAR(std::sqrt(d2), f.sampleDistancePhysical(), 1e-9);
    }
}

TEST(Factorization, IntermediateImageHoldsEverySlice) {
    std::mt19937 rng(42);
    for (int t = 0; t < 500; ++t) {
        const RandomView rv = randomView(rng, t % 2 == 0);
        const ShearWarp f =
            factorize(viewMatrix(rv.view, rv.dims, rv.spacing), rv.dims, rv.spacing);
        for (int64_t k : {int64_t(0), f.permDims[2] - 1}) {
            for (double i : {0.0, double(f.permDims[0] - 1)})
                for (double j : {0.0, double(f.permDims[1] - 1)}) {
                    const auto uv = f.shear({i, j, double(k)});
                    EXPECT_GE(uv[0], -1e-9);
                    EXPECT_GE(uv[1], -1e-9);
                    // The last integer pixel at or before the corner lies inside the image.
                    EXPECT_LE(std::floor(uv[0] + 1e-9), f.interWidth - 1);
                    EXPECT_LE(std::floor(uv[1] + 1e-9), f.interHeight - 1);
                }
        }
    }
}

TEST(Factorization, IdentityViewLooksAlongMinusZ) {
    View v;
    v.width = v.height = 101;
    const Dims d{11, 21, 31};
    const Mat4 M = viewMatrix(v, d, {1, 1, 1});
    const ShearWarp f = factorize(M, d, {1, 1, 1});
    EXPECT_EQ(f.principalAxis, 2);
    EXPECT_NEAR(f.si, 0, 1e-12);
    EXPECT_NEAR(f.sj, 0, 1e-12);
    // Viewer on +z: the highest slice is in front.
    EXPECT_FALSE(f.frontIsK0);
    // Volume centre maps to the image centre; +x to the right, +y up (row decreases).
    const Vec3 c = M.apply({5, 10, 15});
    EXPECT_NEAR(c[0], 50, 1e-9);
    EXPECT_NEAR(c[1], 50, 1e-9);
    EXPECT_GT(M.apply({6, 10, 15})[0], c[0]);
    EXPECT_LT(M.apply({5, 11, 15})[1], c[1]);
}

TEST(View, ViewAlongTurnsTheDirectionTowardTheViewer) {
    for (const Vec3& d : std::vector<Vec3>{{1, 1, 1}, {0, 1, 0}, {0, -2, 0}, {3, -1, 2}}) {
        const View v = viewAlong(d, 64, 48);
        EXPECT_EQ(v.width, 64);
        EXPECT_EQ(v.height, 48);
        const Mat4 r = viewRotation(v);
        const Vec3 e = r.applyLinear(normalize(d));
        EXPECT_NEAR(e[0], 0, 1e-12);
        EXPECT_NEAR(e[1], 0, 1e-12);
        EXPECT_NEAR(e[2], 1, 1e-12);
        // A rotation: orthonormal rows, right-handed.
        const Vec3 x = r.applyLinear({1, 0, 0}), y = r.applyLinear({0, 1, 0}),
                   z = r.applyLinear({0, 0, 1});
        EXPECT_NEAR(dot(x, x), 1, 1e-12);
        EXPECT_NEAR(dot(x, y), 0, 1e-12);
        EXPECT_NEAR(dot(cross(x, y), z), 1, 1e-12);
    }
    EXPECT_THROW(viewAlong({0, 0, 0}, 8, 8), InputError);
}

// Issue 19 rows 6 and 7: non-finite angles and degenerate views are InputErrors naming what
// made them so.
TEST(Factorization, Issue19NonFiniteAnglesAndDegenerateViewsAreInputErrors) {
    const Dims dims{16, 16, 16};
    const double bad[] = {std::nan(""), INFINITY, -INFINITY};
    for (const double x : bad) {
        for (int which = 0; which < 3; ++which) {
            View v;
            v.width = v.height = 32;
            (which == 0 ? v.azimuth : which == 1 ? v.elevation : v.roll) = x;
            const char* name = which == 0   ? "View::azimuth"
                               : which == 1 ? "View::elevation"
                                            : "View::roll";
            try {
                viewMatrix(v, dims, {1, 1, 1});
                ADD_FAILURE() << name << " = " << x << " accepted";
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
                EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
            }
        }
    }
    View v;
    v.width = v.height = 32;
    EXPECT_THROW(viewMatrix(v, dims, {1e300, 1e300, 1e300}), InputError);
    v.zoom = 1e-300;
    EXPECT_THROW(viewMatrix(v, dims, {1, 1, 1}), InputError);
    Mat4 zero = Mat4::identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) zero.m[r][c] = 0;
    try {
        factorize(zero, dims, {1, 1, 1});
        ADD_FAILURE() << "degenerate matrix accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("view direction"), std::string::npos) << e.what();
    }
}
