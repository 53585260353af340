// The warp's interior loop with AVX2, four pixels per iteration (two per register), taken where
// the CPU has AVX2 (avx2Enabled(), util/simd.hpp): the functions are compiled for AVX2 by their
// target attribute, the rest of the library for the baseline. The same arithmetic per value as
// the SSE2 and portable loops (warp_rows.hpp).
#include "render/warp/warp_rows.hpp"

#if defined(FSW_HAVE_AVX2_WARP)
#include <immintrin.h>

namespace fsw::warp {

namespace {

// Acc::store's clamps (alpha to [0, 1], colour to [0, alpha]) of two pixels, then the store.
__attribute__((target("avx2"))) inline void storeClamped2(float* p, __m256 acc) {
    const __m256 zero = _mm256_setzero_ps(), ones = _mm256_set1_ps(1.0f);
    const __m256 alpha = _mm256_min_ps(ones, _mm256_max_ps(zero, _mm256_permute_ps(acc, 0xFF)));
    const __m256 hi = _mm256_blend_ps(alpha, ones, 0x88);
    _mm256_storeu_ps(p, _mm256_min_ps(hi, _mm256_max_ps(zero, acc)));
}

}  // namespace

// Interior pixels from x0 on, four at a time (AVX2: two pixels per register), the same
// operations per value as warpInteriorSse2. A group whose pixels all miss the reach table is
// zero; any other group is filtered whole (a pixel whose taps are all zero filters to +0,
// what storeZero writes). Returns the first pixel not done (fewer than four left).
template <bool Bilinear>
__attribute__((target("avx2"))) int warpInteriorAvx2(const WarpRow& r, float* orow, int x0, int x1,
                                                     Drawn& drawn) {
    const __m256d a00 = _mm256_set1_pd(r.a00), a10 = _mm256_set1_pd(r.a10);
    const __m256d cu = _mm256_set1_pd(r.cu), cv = _mm256_set1_pd(r.cv);
    const __m256d b0 = _mm256_set1_pd(r.b0), b1 = _mm256_set1_pd(r.b1);
    const __m256d step = _mm256_setr_pd(0, 1, 2, 3);
    const std::size_t stride = r.stride;
    const float* const inter = r.inter;
    const std::array<int, 2>* const reach = r.reach + r.reachPad;
    const __m256 zero = _mm256_setzero_ps();
    int x = x0;
    for (; x + 3 <= x1; x += 4) {
        const __m256d xv = _mm256_add_pd(_mm256_set1_pd(double(x)), step);
        const __m256d u = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a00, xv), cu), b0);
        const __m256d v = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a10, xv), cv), b1);
        const __m128i iu = _mm256_cvttpd_epi32(u), iv = _mm256_cvttpd_epi32(v);  // u, v >= 0
        alignas(16) int pu[4], pv[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(pu), iu);
        _mm_store_si128(reinterpret_cast<__m128i*>(pv), iv);
        bool any = false;
        for (int k = 0; k < 4; ++k) {
            const std::array<int, 2> rc = reach[pv[k]];
            any |= pu[k] >= rc[0] && pu[k] <= rc[1];
        }
        float* const p = orow + std::size_t(x) * 4;
        if (!any) {
            if (x + 3 >= r.zeroLo && x <= r.zeroHi) {
                _mm256_storeu_ps(p, zero);
                _mm256_storeu_ps(p + 8, zero);
            }
            continue;
        }
        drawn.add(x, x + 3);
        const __m128 fu = _mm256_cvtpd_ps(_mm256_sub_pd(u, _mm256_cvtepi32_pd(iu)));
        const __m128 fv = _mm256_cvtpd_ps(_mm256_sub_pd(v, _mm256_cvtepi32_pd(iv)));
        if (Bilinear) {
            const __m128 one = _mm_set1_ps(1.0f);
            const __m128 gu = _mm_sub_ps(one, fu), gv = _mm_sub_ps(one, fv);
            // wu[dx] * wv[dy] of the four pixels, one vector per tap.
            const __m256 w[4] = {_mm256_castps128_ps256(_mm_mul_ps(gu, gv)),
                                 _mm256_castps128_ps256(_mm_mul_ps(fu, gv)),
                                 _mm256_castps128_ps256(_mm_mul_ps(gu, fv)),
                                 _mm256_castps128_ps256(_mm_mul_ps(fu, fv))};
            for (int pair = 0; pair < 2; ++pair) {
                const __m256i sel =
                    _mm256_setr_epi32(2 * pair, 2 * pair, 2 * pair, 2 * pair, 2 * pair + 1,
                                      2 * pair + 1, 2 * pair + 1, 2 * pair + 1);
                const float* ta =
                    inter + std::size_t(pv[2 * pair]) * stride + std::size_t(pu[2 * pair]) * 4;
                const float* tb = inter + std::size_t(pv[2 * pair + 1]) * stride +
                                  std::size_t(pu[2 * pair + 1]) * 4;
                const std::size_t off[4] = {0, 4, stride, stride + 4};
                __m256 acc = zero;
                for (int t = 0; t < 4; ++t)
                    acc = _mm256_add_ps(
                        acc, _mm256_mul_ps(_mm256_permutevar8x32_ps(w[t], sel),
                                           _mm256_loadu2_m128(tb + off[t], ta + off[t])));
                storeClamped2(p + 8 * pair, acc);
            }
        } else {
            // catmullRom() on eight lanes (fu of the four pixels, then fv), then per 128-bit
            // half a transpose: pixel k's wu in the low half of wk, its wv in the high half.
            const __m256 f = _mm256_set_m128(fv, fu);
            const __m256 half = _mm256_set1_ps(0.5f);
            const __m256 t2 = _mm256_mul_ps(f, f), t3 = _mm256_mul_ps(t2, f);
            const __m256 negT3 = _mm256_xor_ps(t3, _mm256_set1_ps(-0.0f));
            const __m256 c0 = _mm256_mul_ps(
                half,
                _mm256_sub_ps(_mm256_add_ps(negT3, _mm256_mul_ps(_mm256_set1_ps(2.0f), t2)), f));
            const __m256 c1 = _mm256_mul_ps(
                half, _mm256_add_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_set1_ps(3.0f), t3),
                                                  _mm256_mul_ps(_mm256_set1_ps(5.0f), t2)),
                                    _mm256_set1_ps(2.0f)));
            const __m256 c2 = _mm256_mul_ps(
                half, _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(-3.0f), t3),
                                                  _mm256_mul_ps(_mm256_set1_ps(4.0f), t2)),
                                    f));
            const __m256 c3 = _mm256_mul_ps(half, _mm256_sub_ps(t3, t2));
            const __m256 lo01 = _mm256_unpacklo_ps(c0, c1), lo23 = _mm256_unpacklo_ps(c2, c3);
            const __m256 hi01 = _mm256_unpackhi_ps(c0, c1), hi23 = _mm256_unpackhi_ps(c2, c3);
            const __m256 wk[4] = {_mm256_shuffle_ps(lo01, lo23, _MM_SHUFFLE(1, 0, 1, 0)),
                                  _mm256_shuffle_ps(lo01, lo23, _MM_SHUFFLE(3, 2, 3, 2)),
                                  _mm256_shuffle_ps(hi01, hi23, _MM_SHUFFLE(1, 0, 1, 0)),
                                  _mm256_shuffle_ps(hi01, hi23, _MM_SHUFFLE(3, 2, 3, 2))};
            for (int pair = 0; pair < 2; ++pair) {
                const int ka = 2 * pair, kb = ka + 1;
                const __m256 wu = _mm256_permute2f128_ps(wk[ka], wk[kb], 0x20);
                const __m256 wv = _mm256_permute2f128_ps(wk[ka], wk[kb], 0x31);
                const float* ta =
                    inter + std::size_t(pv[ka] - 1) * stride + std::size_t(pu[ka] - 1) * 4;
                const float* tb =
                    inter + std::size_t(pv[kb] - 1) * stride + std::size_t(pu[kb] - 1) * 4;
                __m256 acc = zero;
                for (int dy = 0; dy < 4; ++dy, ta += stride, tb += stride) {
                    // wu[dx] * wv[dy] per half, then each dx's weight across its half.
                    const __m256 w =
                        _mm256_mul_ps(wu, _mm256_permutevar_ps(wv, _mm256_set1_epi32(dy)));
                    for (int dx = 0; dx < 4; ++dx)
                        acc = _mm256_add_ps(
                            acc, _mm256_mul_ps(_mm256_permutevar_ps(w, _mm256_set1_epi32(dx)),
                                               _mm256_loadu2_m128(tb + 4 * dx, ta + 4 * dx)));
                }
                storeClamped2(p + 8 * pair, acc);
            }
        }
    }
    return x;
}

template int warpInteriorAvx2<true>(const WarpRow&, float*, int, int, Drawn&);
template int warpInteriorAvx2<false>(const WarpRow&, float*, int, int, Drawn&);

}  // namespace fsw::warp

#endif
