// Small fixed-size linear algebra: 4x4 matrices (row-major) for views and warps.
#pragma once
#include <array>

#include "fsw/export.hpp"

namespace fsw {

using Vec3 = std::array<double, 3>;

struct FSW_API Mat4 {
    // m[r][c], row-major; a point is a column vector (x, y, z, 1).
    std::array<std::array<double, 4>, 4> m{};

    static Mat4 identity();
    static Mat4 translation(double x, double y, double z);
    static Mat4 scale(double x, double y, double z);
    // Rotations by `degrees` about the x, y or z axis (right-handed).
    static Mat4 rotationX(double degrees);
    static Mat4 rotationY(double degrees);
    static Mat4 rotationZ(double degrees);

    Mat4 operator*(const Mat4& o) const;
    // Applies to the point (x, y, z, 1); returns (x', y', z') (affine: w ignored).
    Vec3 apply(const Vec3& p) const;
    // Applies the linear 3x3 part only (directions).
    Vec3 applyLinear(const Vec3& d) const;
    double* operator[](int r) { return m[r].data(); }
    const double* operator[](int r) const { return m[r].data(); }
};

// Inverse of an affine 4x4 (last row 0 0 0 1). Throws Error when singular.
FSW_API Mat4 inverseAffine(const Mat4& a);

inline double dot(const Vec3& a, const Vec3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
FSW_API Vec3 cross(const Vec3& a, const Vec3& b);
FSW_API Vec3 normalize(const Vec3& a);

}  // namespace fsw
