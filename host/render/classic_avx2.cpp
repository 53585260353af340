// AVX2 compositing of a slice row: eight samples interpolated, tested and indexed at once
// (taps by unaligned loads, opaque pixels masked by the skip links and jumped in runs), then
// the visible ones classified and composited one RGBA vector each. Gathering the table into
// planar registers instead measured 1.7x slower: 8 gathers of 8 per 8 samples.
#include "render/classic_avx2.hpp"

#include "classify/classification_lut.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define FSW_HAVE_AVX2_LOOPS 1
#endif

namespace fsw {

#if defined(FSW_HAVE_AVX2_LOOPS)

__attribute__((target("avx2"))) int64_t compositeRunUnshadedAvx2(
    const float* row, int off, int64_t rowStride, float wi, float wj, const float* table, float lo,
    float hi, bool terminate, float ert, OpaqueLinks& links, int u, int end, float* dst) {
    constexpr int n = ClassificationLut::kEntries;
    const __m256 vwi = _mm256_set1_ps(wi), vwj = _mm256_set1_ps(wj);
    const __m256 vlo = _mm256_set1_ps(lo), vhi = _mm256_set1_ps(hi);
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 scale = _mm256_set1_ps(float(n - 1));
    const __m256i maxIndex = _mm256_set1_epi32(n - 2);
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i last = _mm256_set1_epi32(end);
    const int* next = links.data();
    int64_t walked = 0;
    while (u <= end) {
        const __m256i lane = _mm256_add_epi32(_mm256_set1_epi32(u), iota);
        __m256i valid = _mm256_cmpgt_epi32(_mm256_add_epi32(last, _mm256_set1_epi32(1)), lane);
        if (terminate)
            valid = _mm256_and_si256(
                valid, _mm256_cmpeq_epi32(
                           _mm256_loadu_si256(reinterpret_cast<const __m256i*>(next + u)), lane));
        walked += __builtin_popcount(unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(valid))));
        const float* p = row + (u + off);
        const float* q = p + rowStride;
        const __m256 p0 = _mm256_loadu_ps(p), p1 = _mm256_loadu_ps(p + 1);
        const __m256 q0 = _mm256_loadu_ps(q), q1 = _mm256_loadu_ps(q + 1);
        const __m256 top = _mm256_add_ps(p0, _mm256_mul_ps(vwi, _mm256_sub_ps(p1, p0)));
        const __m256 bot = _mm256_add_ps(q0, _mm256_mul_ps(vwi, _mm256_sub_ps(q1, q0)));
        const __m256 s = _mm256_add_ps(top, _mm256_mul_ps(vwj, _mm256_sub_ps(bot, top)));
        __m256 vis = _mm256_and_ps(
            _mm256_castsi256_ps(valid),
            _mm256_and_ps(_mm256_cmp_ps(s, vlo, _CMP_GT_OQ), _mm256_cmp_ps(s, vhi, _CMP_LT_OQ)));
        unsigned todo = unsigned(_mm256_movemask_ps(vis));
        if (todo) {
            // std::clamp(s, 0, 1) * (n - 1); max_ps yields 0 for a NaN s, so every index is valid.
            const __m256 x = _mm256_mul_ps(_mm256_min_ps(_mm256_max_ps(s, zero), one), scale);
            const __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(x), maxIndex);
            alignas(32) int at[8];
            alignas(32) float w[8];
            _mm256_store_si256(reinterpret_cast<__m256i*>(at), _mm256_slli_epi32(i, 2));
            _mm256_store_ps(w, _mm256_sub_ps(x, _mm256_cvtepi32_ps(i)));
            // Pixel by pixel: the table's two entries and the RGBA pixel are one vector each.
            while (todo) {
                const int l = __builtin_ctz(todo);
                todo &= todo - 1;
                const float* a = table + at[l];
                const __m128 lo4 = _mm_loadu_ps(a), hi4 = _mm_loadu_ps(a + 4);
                const __m128 c =
                    _mm_add_ps(lo4, _mm_mul_ps(_mm_set1_ps(w[l]), _mm_sub_ps(hi4, lo4)));
                if (!(_mm_cvtss_f32(_mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 3, 3))) > 0)) continue;
                float* d = dst + std::size_t(u + l) * 4;
                const __m128 dv = _mm_loadu_ps(d);
                const __m128 tr =
                    _mm_sub_ps(_mm_set1_ps(1.0f), _mm_shuffle_ps(dv, dv, _MM_SHUFFLE(3, 3, 3, 3)));
                const __m128 r = _mm_add_ps(dv, _mm_mul_ps(tr, c));
                _mm_storeu_ps(d, r);
                if (terminate &&
                    _mm_cvtss_f32(_mm_shuffle_ps(r, r, _MM_SHUFFLE(3, 3, 3, 3))) >= ert)
                    links.markOpaque(u + l);
            }
        }
        u += 8;
        if (terminate && u <= end) u = links.find(u);
    }
    return walked;
}

#else

int64_t compositeRunUnshadedAvx2(const float*, int, int64_t, float, float, const float*, float,
                                 float, bool, float, OpaqueLinks&, int, int, float*) {
    return -1;  // never called: avx2Enabled() is false here
}

#endif

}  // namespace fsw
