// The warp's interior loop with SSE2 (the x86-64 baseline, so no run-time check): two pixels per
// iteration, their coordinates in double lanes and their filter weights computed together, each
// pixel's taps summed four channels at a time in the portable loop's order (warp_rows.hpp).
#include "render/warp/warp_rows.hpp"

#if defined(__SSE2__)

namespace fsw::warp {

namespace {

// acc += w * t with the weight in lane `L` of `w`.
template <int L>
inline __m128 addTap(__m128 acc, __m128 w, const float* t) {
    return _mm_add_ps(acc,
                      _mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(L, L, L, L)), _mm_loadu_ps(t)));
}

// Bilinear: wts = {wu0 wv0, wu1 wv0, wu0 wv1, wu1 wv1}, taps in that order.
inline __m128 bilinearSum(__m128 wts, const float* t, std::size_t stride) {
    __m128 acc = addTap<0>(_mm_setzero_ps(), wts, t);
    acc = addTap<1>(acc, wts, t + 4);
    acc = addTap<2>(acc, wts, t + stride);
    return addTap<3>(acc, wts, t + stride + 4);
}

// Catmull-Rom: taps from t (offset (-1, -1)); wu = {wu0..wu3}, wv likewise.
inline __m128 catmullRomSum(__m128 wu, __m128 wv, const float* t, std::size_t stride) {
    __m128 acc = _mm_setzero_ps();
    for (int dy = 0; dy < 4; ++dy, t += stride) {
        const float wvy =
            _mm_cvtss_f32(dy == 0   ? wv
                          : dy == 1 ? _mm_shuffle_ps(wv, wv, _MM_SHUFFLE(1, 1, 1, 1))
                          : dy == 2 ? _mm_shuffle_ps(wv, wv, _MM_SHUFFLE(2, 2, 2, 2))
                                    : _mm_shuffle_ps(wv, wv, _MM_SHUFFLE(3, 3, 3, 3)));
        const __m128 w = _mm_mul_ps(wu, _mm_set1_ps(wvy));  // wu[dx] * wv[dy]
        acc = addTap<0>(acc, w, t);
        acc = addTap<1>(acc, w, t + 4);
        acc = addTap<2>(acc, w, t + 8);
        acc = addTap<3>(acc, w, t + 12);
    }
    return acc;
}

// Two Catmull-Rom sums at once (independent chains, each in catmullRomSum's order).
inline void catmullRomSum2(__m128 wuA, __m128 wvA, const float* tA, __m128 wuB, __m128 wvB,
                           const float* tB, std::size_t stride, __m128& accA, __m128& accB) {
    __m128 a = _mm_setzero_ps(), b = _mm_setzero_ps();
    alignas(16) float wvs[8];
    _mm_store_ps(wvs, wvA);
    _mm_store_ps(wvs + 4, wvB);
    for (int dy = 0; dy < 4; ++dy, tA += stride, tB += stride) {
        const __m128 wa = _mm_mul_ps(wuA, _mm_set1_ps(wvs[dy]));
        const __m128 wb = _mm_mul_ps(wuB, _mm_set1_ps(wvs[4 + dy]));
        a = addTap<0>(a, wa, tA);
        b = addTap<0>(b, wb, tB);
        a = addTap<1>(a, wa, tA + 4);
        b = addTap<1>(b, wb, tB + 4);
        a = addTap<2>(a, wa, tA + 8);
        b = addTap<2>(b, wb, tB + 8);
        a = addTap<3>(a, wa, tA + 12);
        b = addTap<3>(b, wb, tB + 12);
    }
    accA = a;
    accB = b;
}

}  // namespace

// Interior pixels [x0, x1], two at a time: the coordinates in double lanes, the weights of
// both pixels together; the same operations per value as warpSpanScalar<Bilinear, true>.
template <bool Bilinear>
void warpInteriorSse2(const WarpRow& r, float* orow, int x0, int x1, Drawn& drawn) {
    const __m128d a00 = _mm_set1_pd(r.a00), a10 = _mm_set1_pd(r.a10);
    const __m128d cu = _mm_set1_pd(r.cu), cv = _mm_set1_pd(r.cv);
    const __m128d b0 = _mm_set1_pd(r.b0), b1 = _mm_set1_pd(r.b1);
    const std::size_t stride = r.stride;
    const float* const inter = r.inter;
    const std::array<int, 2>* const reach = r.reach + r.reachPad;
    const __m128 one = _mm_set1_ps(1.0f);
    int x = x0;
    for (; x + 1 <= x1; x += 2) {
        const __m128d xv = _mm_set_pd(double(x + 1), double(x));
        const __m128d u = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a00, xv), cu), b0);
        const __m128d v = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a10, xv), cv), b1);
        const __m128i iu = _mm_cvttpd_epi32(u), iv = _mm_cvttpd_epi32(v);  // floor: u, v >= 0
        const __m128 fu = _mm_cvtpd_ps(_mm_sub_pd(u, _mm_cvtepi32_pd(iu)));
        const __m128 fv = _mm_cvtpd_ps(_mm_sub_pd(v, _mm_cvtepi32_pd(iv)));
        const __m128 f = _mm_movelh_ps(fu, fv);  // fu_a, fu_b, fv_a, fv_b
        alignas(16) int ii[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(ii), _mm_unpacklo_epi64(iu, iv));
        __m128 w[4];  // Bilinear: weights of pixel a, b; Catmull-Rom: wu_a, wu_b, wv_a, wv_b
        if (Bilinear) {
            const __m128 g = _mm_sub_ps(one, f);      // 1 - f
            const __m128 lo = _mm_unpacklo_ps(g, f);  // 1-fu_a, fu_a, 1-fu_b, fu_b
            const __m128 hi = _mm_unpackhi_ps(g, f);  // 1-fv_a, fv_a, 1-fv_b, fv_b
            w[0] = _mm_mul_ps(_mm_shuffle_ps(lo, lo, _MM_SHUFFLE(1, 0, 1, 0)),
                              _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(1, 1, 0, 0)));
            w[1] = _mm_mul_ps(_mm_shuffle_ps(lo, lo, _MM_SHUFFLE(3, 2, 3, 2)),
                              _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(3, 3, 2, 2)));
        } else {
            // catmullRom() on the four lanes, then a transpose to per-pixel weight vectors.
            const __m128 half = _mm_set1_ps(0.5f);
            const __m128 t2 = _mm_mul_ps(f, f), t3 = _mm_mul_ps(t2, f);
            const __m128 negT3 = _mm_xor_ps(t3, _mm_set1_ps(-0.0f));  // -t3
            w[0] = _mm_mul_ps(half,
                              _mm_sub_ps(_mm_add_ps(negT3, _mm_mul_ps(_mm_set1_ps(2.0f), t2)), f));
            w[1] = _mm_mul_ps(half, _mm_add_ps(_mm_sub_ps(_mm_mul_ps(_mm_set1_ps(3.0f), t3),
                                                          _mm_mul_ps(_mm_set1_ps(5.0f), t2)),
                                               _mm_set1_ps(2.0f)));
            w[2] = _mm_mul_ps(half, _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(-3.0f), t3),
                                                          _mm_mul_ps(_mm_set1_ps(4.0f), t2)),
                                               f));
            w[3] = _mm_mul_ps(half, _mm_sub_ps(t3, t2));
            _MM_TRANSPOSE4_PS(w[0], w[1], w[2], w[3]);
        }
        if (!Bilinear) {
            const std::array<int, 2> ra = reach[ii[2]], rb = reach[ii[3]];
            if (ii[0] >= ra[0] && ii[0] <= ra[1] && ii[1] >= rb[0] && ii[1] <= rb[1]) {
                Acc accA, accB;
                catmullRomSum2(w[0], w[2],
                               inter + std::size_t(ii[2] - 1) * stride + std::size_t(ii[0] - 1) * 4,
                               w[1], w[3],
                               inter + std::size_t(ii[3] - 1) * stride + std::size_t(ii[1] - 1) * 4,
                               stride, accA.v, accB.v);
                accA.store(orow + std::size_t(x) * 4);
                accB.store(orow + std::size_t(x + 1) * 4);
                drawn.add(x, x + 1);
                continue;
            }
        }
        for (int k = 0; k < 2; ++k) {
            float* const p = orow + std::size_t(x + k) * 4;
            const int pu = ii[k], pv = ii[2 + k];
            const std::array<int, 2> rc = reach[pv];
            if (pu < rc[0] || pu > rc[1]) {  // every tap on zero texels
                if (mayBeNonzero(r, x + k)) storeZero(p);
                continue;
            }
            drawn.add(x + k, x + k);
            Acc acc;
            if (Bilinear)
                acc.v = bilinearSum(w[k], inter + std::size_t(pv) * stride + std::size_t(pu) * 4,
                                    stride);
            else
                acc.v = catmullRomSum(
                    w[k], w[2 + k], inter + std::size_t(pv - 1) * stride + std::size_t(pu - 1) * 4,
                    stride);
            acc.store(p);
        }
    }
    if (x <= x1) warpSpanScalar<Bilinear, true>(r, orow, x, x1, drawn);
}

template void warpInteriorSse2<true>(const WarpRow&, float*, int, int, Drawn&);
template void warpInteriorSse2<false>(const WarpRow&, float*, int, int, Drawn&);

}  // namespace fsw::warp

#endif
