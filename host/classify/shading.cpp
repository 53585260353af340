// Normal matrix for shading.
#include "classify/shading.hpp"

namespace fsw {

Mat4 normalMatrix(const Mat4& m) {
    Mat4 lin = m;
    for (int r = 0; r < 3; ++r) lin.m[r][3] = 0;
    const Mat4 inv = inverseAffine(lin);
    Mat4 t = Mat4::identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) t.m[r][c] = inv.m[c][r];
    return t;
}

}  // namespace fsw
