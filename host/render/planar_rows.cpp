// Planar compositing rows: the per-thread buffer and the AVX2 copy back to interleaved pixels.
#include "render/planar_rows.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#include "render/avx2_composite.hpp"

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

void Band::copyInto(Image& image, int v0, int rows) const {
    for (int r = 0; r < rows; ++r) toRgbaAvx2(row(r), width_, image.at(0, v0 + r));
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))

__attribute__((target("avx2"))) void toRgbaAvx2(const float* row, int width, float* rgba) {
    const int whole = width / kPixels;
    for (int b = 0; b < whole; ++b) {
        const float* src = row + std::size_t(b) * kFloats;
        __m256 c[4], p[4];
        for (int ch = 0; ch < 4; ++ch) c[ch] = _mm256_load_ps(src + 8 * ch);
        avx2::transposeBlock(c, p);
        float* dst = rgba + std::size_t(b) * kFloats;
        for (int q = 0; q < 4; ++q) _mm256_storeu_ps(dst + 8 * q, p[q]);
    }
    for (int x = whole * kPixels; x < width; ++x)
        for (int ch = 0; ch < 4; ++ch) rgba[std::size_t(x) * 4 + ch] = row[offset(x, ch)];
}

#else

void toRgbaAvx2(const float*, int, float*) {}  // never called: avx2Enabled() is false here

#endif

}  // namespace fsw::planar
