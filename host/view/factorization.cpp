// Shear-warp factorization of a parallel projection (design.md §2).
#include "fsw/factorization.hpp"

#include <cmath>
#include <sstream>

#include "fsw/error.hpp"

namespace fsw {

Vec3 viewDirection(const Mat4& m) {
    const Vec3 r0{m[0][0], m[0][1], m[0][2]}, r1{m[1][0], m[1][1], m[1][2]};
    return cross(r0, r1);
}

ShearWarp factorize(const Mat4& mView, const Dims& dims, const Vec3d& spacing) {
    ShearWarp f;
    const Vec3 v = viewDirection(mView);
    const double av[3] = {std::abs(v[0]), std::abs(v[1]), std::abs(v[2])};
    if (!(av[0] + av[1] + av[2] >= 1e-300) || !std::isfinite(av[0] + av[1] + av[2])) {
        std::ostringstream m;
        m << "factorize: degenerate view matrix: its view direction is (" << v[0] << ", " << v[1]
          << ", " << v[2]
          << ") (expected a finite, non-zero direction: check the view's zoom, angles or "
             "matrix and the volume spacing)";
        throw InputError(m.str());
    }
    int c = 2;
    if (av[0] > av[1] && av[0] > av[2])
        c = 0;
    else if (av[1] > av[2])
        c = 1;
    f.principalAxis = c;
    // (i,j,k) = (x,y,z) | (y,z,x) | (z,x,y)
    if (c == 2)
        f.perm = {0, 1, 2};
    else if (c == 0)
        f.perm = {1, 2, 0};
    else
        f.perm = {2, 0, 1};
    for (int a = 0; a < 3; ++a) {
        f.permDims[a] = dims[f.perm[a]];
        f.permSpacing[a] = spacing[f.perm[a]];
    }
    // M' = M_view * P^-1: column a of M' is column perm[a] of M_view.
    f.mPrime = mView;
    for (int r = 0; r < 4; ++r)
        for (int a = 0; a < 3; ++a) f.mPrime.m[r][a] = mView.m[r][f.perm[a]];
    const Mat4& m = f.mPrime;
    const Vec3 vp = viewDirection(m);
    f.si = -vp[0] / vp[2];
    f.sj = -vp[1] / vp[2];
    const double kMax = double(f.permDims[2] - 1);
    f.ti = f.si >= 0 ? 0 : -f.si * kMax;
    f.tj = f.sj >= 0 ? 0 : -f.sj * kMax;
    // Depth change along vp; increasing k moves away from the viewer when vp_k and that
    // change have the same sign.
    const double dDepth = m[2][0] * vp[0] + m[2][1] * vp[1] + m[2][2] * vp[2];
    f.frontIsK0 = vp[2] * dDepth > 0;
    const double eps = 1e-9;
    f.interWidth = int(std::floor(std::abs(f.si) * kMax + eps)) + int(f.permDims[0]);
    f.interHeight = int(std::floor(std::abs(f.sj) * kMax + eps)) + int(f.permDims[1]);
    f.warp[0] = {m[0][0], m[0][1], m[0][3] - f.ti * m[0][0] - f.tj * m[0][1]};
    f.warp[1] = {m[1][0], m[1][1], m[1][3] - f.ti * m[1][0] - f.tj * m[1][1]};
    return f;
}

double ShearWarp::sampleDistanceVoxels() const {
    return std::sqrt(1 + si * si + sj * sj);
}

double ShearWarp::sampleDistancePhysical() const {
    const double a = si * permSpacing[0], b = sj * permSpacing[1], c = permSpacing[2];
    return std::sqrt(a * a + b * b + c * c);
}

std::array<double, 2> ShearWarp::shear(const Vec3& p) const {
    return {p[0] + offsetI(p[2]), p[1] + offsetJ(p[2])};
}

std::array<double, 2> ShearWarp::applyWarp(double u, double v) const {
    return {warp[0][0] * u + warp[0][1] * v + warp[0][2],
            warp[1][0] * u + warp[1][1] * v + warp[1][2]};
}

std::array<double, 2> ShearWarp::inverseWarp(double x, double y) const {
    const double a = warp[0][0], b = warp[0][1], c = warp[1][0], d = warp[1][1];
    const double det = a * d - b * c;
    const double px = x - warp[0][2], py = y - warp[1][2];
    return {(d * px - b * py) / det, (-c * px + a * py) / det};
}

std::array<double, 6> ShearWarp::inverseWarpAffine() const {
    const auto o = inverseWarp(0, 0), ex = inverseWarp(1, 0), ey = inverseWarp(0, 1);
    return {ex[0] - o[0], ey[0] - o[0], ex[1] - o[1], ey[1] - o[1], o[0], o[1]};
}

Vec3 ShearWarp::toIJK(const Vec3& xyz) const {
    return {xyz[perm[0]], xyz[perm[1]], xyz[perm[2]]};
}

Vec3 ShearWarp::toXYZ(const Vec3& ijk) const {
    Vec3 r{};
    for (int a = 0; a < 3; ++a) r[perm[a]] = ijk[a];
    return r;
}

}  // namespace fsw
