// Planar compositing rows: the per-thread buffer and the AVX2 copy back to interleaved pixels.
#include "render/common/planar_rows.hpp"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstring>
#include <vector>

#include "render/common/avx2_composite.hpp"
#include "util/image_spans.hpp"

namespace fsw::planar {

float* bandBuffer(std::size_t floats) {
    thread_local std::vector<float> buffer;
    if (buffer.size() < floats + 8) buffer.resize(floats + 8);
    const std::uintptr_t p = reinterpret_cast<std::uintptr_t>(buffer.data());
    return reinterpret_cast<float*>((p + 31) & ~std::uintptr_t(31));
}

void Band::clear(int rows) const {
    std::memset(data_, 0, std::size_t(rows) * floats_ * sizeof(float));
}

void Band::copyInto(Image& image, std::array<int, 2>* spans, int v0, int rows) const {
    assert(image.width() == width_ && v0 + rows <= image.height());
    float* const pixels = ImageSpanAccess::pixels(image);
    for (int r = 0; r < rows; ++r)
        spans[v0 + r] =
            toRgbaAvx2(row(r), width_, pixels + std::size_t(v0 + r) * std::size_t(width_) * 4);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))

__attribute__((target("avx2"))) std::array<int, 2> toRgbaAvx2(const float* row, int width,
                                                              float* rgba) {
    const int whole = width / kPixels;
    int first = width, last = -1;
    const __m256 zero = _mm256_setzero_ps();
    for (int b = 0; b < whole; ++b) {
        const float* src = row + std::size_t(b) * kFloats;
        __m256 c[4], p[4];
        for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_load_ps(src + 8 * ch);
        avx2::transposeBlock(c, p);
        float* dst = rgba + std::size_t(b) * kFloats;
        // Bits 4x .. 4x + 3 of `nonzero`: the channels of pixel x of the block that are not
        // zero (p[q] holds pixels 2q, 2q + 1); NaN counts as nonzero.
        uint32_t nonzero = 0;
        for (int q = 0; q < 4; ++q) {
            _mm256_storeu_ps(dst + 8 * q, p[q]);
            nonzero |= uint32_t(_mm256_movemask_ps(_mm256_cmp_ps(p[q], zero, _CMP_NEQ_UQ)))
                       << (8 * q);
        }
        if (nonzero) {
            first = std::min(first, b * kPixels + __builtin_ctz(nonzero) / 4);
            last = b * kPixels + (31 - __builtin_clz(nonzero)) / 4;
        }
    }
    for (int x = whole * kPixels; x < width; ++x) {
        bool nonzero = false;
        for (int ch = 0; ch < 4; ++ch) {
            const float value = row[offset(x, ch)];
            rgba[std::size_t(x) * 4 + ch] = value;
            nonzero |= value != 0;
        }
        if (nonzero) {
            first = std::min(first, x);
            last = x;
        }
    }
    return {first, last};
}

#else

std::array<int, 2> toRgbaAvx2(const float*, int, float*) {  // never called: no AVX2 here
    return {0, -1};
}

#endif

}  // namespace fsw::planar
