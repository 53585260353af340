// View matrix: centred physical coordinates, rotation, zoom, image placement.
#include "fsw/view.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "fsw/error.hpp"

namespace fsw {

Mat4 viewRotation(const View& view) {
    if (view.matrix) {
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                if (!std::isfinite(view.matrix->m[r][c])) {
                    std::ostringstream m;
                    m << "View::matrix[" << r << "][" << c << "] is " << view.matrix->m[r][c]
                      << " (expected finite numbers)";
                    throw InputError(m.str());
                }
        return *view.matrix;
    }
    for (auto [name, a] : {std::pair<const char*, double>{"azimuth", view.azimuth},
                           {"elevation", view.elevation},
                           {"roll", view.roll}})
        if (!std::isfinite(a)) {
            std::ostringstream m;
            m << "View::" << name << " is " << a << " (expected a finite angle in degrees)";
            throw InputError(m.str());
        }
    return Mat4::rotationZ(view.roll) * Mat4::rotationX(view.elevation) *
           Mat4::rotationY(view.azimuth);
}

View viewAlong(const Vec3& direction, int width, int height) {
    const double n = std::sqrt(dot(direction, direction));
    if (!(n > 0) || !std::isfinite(n))
        throw InputError("view direction: expected a non-zero finite vector");
    const Vec3 z = normalize(direction);
    Vec3 x = cross({0, 1, 0}, z);
    if (dot(x, x) < 1e-12) x = cross(z, {1, 0, 0});  // along y: object x stays horizontal
    x = normalize(x);
    const Vec3 y = cross(z, x);
    Mat4 r = Mat4::identity();
    for (int c = 0; c < 3; ++c) {
        r.m[0][c] = x[c];
        r.m[1][c] = y[c];
        r.m[2][c] = z[c];
    }
    View v;
    v.matrix = r;
    v.width = width;
    v.height = height;
    return v;
}

Mat4 viewMatrix(const View& view, const Dims& dims, const Vec3d& spacing) {
    if (view.width <= 0 || view.height <= 0)
        throw InputError("view: image size must be positive (got " + std::to_string(view.width) +
                         "x" + std::to_string(view.height) + ")");
    if (!(view.zoom > 0) || !std::isfinite(view.zoom))
        throw InputError("view: zoom must be a positive number");
    // Object voxel -> centred physical coordinates.
    double diag2 = 0;
    for (int a = 0; a < 3; ++a)
        diag2 += std::pow(double(std::max<int64_t>(dims[a] - 1, 1)) * spacing[a], 2);
    const Mat4 centre =
        Mat4::scale(spacing[0], spacing[1], spacing[2]) *
        Mat4::translation(-(dims[0] - 1) / 2.0, -(dims[1] - 1) / 2.0, -(dims[2] - 1) / 2.0);
    // Eye (x right, y up, z toward the viewer) -> image (column, row down, depth away).
    const double s = view.zoom * std::min(view.width, view.height) / std::sqrt(diag2);
    // s^2 scales the view direction (factorize): it must stay a normal double.
    if (!(s > 1e-150 && s < 1e150) || !std::isfinite(diag2)) {
        std::ostringstream m;
        m << "view: degenerate view matrix from the volume spacing " << spacing[0] << " "
          << spacing[1] << " " << spacing[2] << " and View::zoom " << view.zoom << " (image scale "
          << s
          << " pixels per unit; expected spacing and zoom that give a scale in (1e-150, "
             "1e150))";
        throw InputError(m.str());
    }
    const Mat4 toImage = Mat4::translation((view.width - 1) / 2.0, (view.height - 1) / 2.0, 0) *
                         Mat4::scale(s, -s, -s);
    return toImage * viewRotation(view) * centre;
}

}  // namespace fsw
