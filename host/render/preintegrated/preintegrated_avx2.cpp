// AVX2 slabs in aligned blocks of eight pixels: their front and back scalars interpolated and
// their table entries indexed at once, the entries looked up two pixels per register, then
// composited eight at once onto planar rows (planar_rows.hpp).
#include "render/preintegrated/preintegrated_avx2.hpp"

#include <algorithm>

#include "render/common/avx2_composite.hpp"
#include "render/common/avx2_row_blocks.hpp"
#include "render/common/avx2_shading.hpp"
#include "render/common/slice_stack.hpp"
#include "util/prefetch.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define FSW_HAVE_AVX2_LOOPS 1
#endif

namespace fsw {

#if defined(FSW_HAVE_AVX2_LOOPS)

namespace {

using namespace avx2;

// TableView::clamp01(s) * scale (NaN reads as 0).
__attribute__((target("avx2"))) inline __m256 scaled8(__m256 s, __m256 scale) {
    const __m256 c = _mm256_and_ps(_mm256_cmp_ps(s, _mm256_setzero_ps(), _CMP_GT_OQ),
                                   _mm256_min_ps(s, _mm256_set1_ps(1.0f)));
    return _mm256_mul_ps(c, scale);
}

// TableView::nearest's index: int(clamp01(s) * scale + 0.5f).
__attribute__((target("avx2"))) inline __m256i nearest8(__m256 s, __m256 scale) {
    return _mm256_cvttps_epi32(_mm256_add_ps(scaled8(s, scale), _mm256_set1_ps(0.5f)));
}

// A slab row's frame-wide constants in registers.
struct SlabConstants {
    __m256 wiF, wjF, wiB, wjB, scale, vert, half, codeZero, codeScale;
    __m256i size, sizeLess2;
    std::size_t rowEntries;  // floats per table row
    int64_t rowStride3;
    ShadeConstants shade;
};

template <bool kShade>
FSW_AVX2_INLINE SlabConstants slabConstants(const SlabRun& a) {
    SlabConstants k;
    k.wiF = _mm256_set1_ps(a.wiF);
    k.wjF = _mm256_set1_ps(a.wjF);
    k.wiB = _mm256_set1_ps(a.wiB);
    k.wjB = _mm256_set1_ps(a.wjB);
    k.scale = _mm256_set1_ps(a.table.scale);
    k.vert = _mm256_set1_ps(a.ert);
    k.half = _mm256_set1_ps(0.5f);
    k.codeZero = _mm256_set1_ps(a.codeZero);
    k.codeScale = _mm256_set1_ps(a.codeScale);
    k.size = _mm256_set1_epi32(a.table.size);
    k.sizeLess2 = _mm256_set1_epi32(a.table.size - 2);
    k.rowEntries = std::size_t(a.table.size) * 4;
    k.rowStride3 = a.rowStride * 3;
    if (kShade) k.shade = shadeConstants(*a.shader);
    return k;
}

// The slabs of pixels first .. first + 7 (kBilinear: TableView::bilinear's four entries and
// weights, else TableView::nearest; kShade: a.shader shades each slab) composited onto the
// planar block where `valid`; returns the planar lanes that reached the ERT threshold.
template <bool kBilinear, bool kShade>
FSW_AVX2_INLINE __m256 compositeSlabBlock(const SlabRun& a, const SlabConstants& k, int first,
                                          __m256i valid, float* planarRow) {
    const __m256 sf = a.codesFront ? codedBilerp8(a.codesFront + (first + a.offF), a.rowStride,
                                                  k.wiF, k.wjF, k.codeZero, k.codeScale)
                                   : bilerp8(a.front + (first + a.offF), a.rowStride, k.wiF, k.wjF);
    const __m256 sb = a.codesBack ? codedBilerp8(a.codesBack + (first + a.offB), a.rowStride, k.wiB,
                                                 k.wjB, k.codeZero, k.codeScale)
                                  : bilerp8(a.back + (first + a.offB), a.rowStride, k.wiB, k.wjB);
    const float* rgba = a.table.rgba;
    alignas(32) int at[8];
    alignas(32) double lit[8], spec[8];
    __m256 wf = _mm256_setzero_ps(), wb = _mm256_setzero_ps();
    if (kBilinear) {
        // qf = min(int(xf), size - 2), wf = xf - qf; likewise for the back scalar.
        const __m256 xf = scaled8(sf, k.scale), xb = scaled8(sb, k.scale);
        const __m256i qf = _mm256_min_epi32(_mm256_cvttps_epi32(xf), k.sizeLess2);
        const __m256i qb = _mm256_min_epi32(_mm256_cvttps_epi32(xb), k.sizeLess2);
        wf = _mm256_sub_ps(xf, _mm256_cvtepi32_ps(qf));
        wb = _mm256_sub_ps(xb, _mm256_cvtepi32_ps(qb));
        const __m256i q = _mm256_add_epi32(_mm256_mullo_epi32(qb, k.size), qf);
        _mm256_store_si256(reinterpret_cast<__m256i*>(at), _mm256_slli_epi32(q, 2));
    } else {
        const __m256i q = _mm256_add_epi32(_mm256_mullo_epi32(nearest8(sb, k.scale), k.size),
                                           nearest8(sf, k.scale));
        _mm256_store_si256(reinterpret_cast<__m256i*>(at), _mm256_slli_epi32(q, 2));
    }
    if (kShade) {
        // g = 0.5f (front + back), per component, as the portable loop.
        __m256 gf[3], gb[3], g[3];
        gradient8(a.gradFront + int64_t(first + a.offF) * 3, k.rowStride3, k.wiF, k.wjF, gf);
        gradient8(a.gradBack + int64_t(first + a.offB) * 3, k.rowStride3, k.wiB, k.wjB, gb);
        for (int c = 0; c < 3; ++c) g[c] = _mm256_mul_ps(k.half, _mm256_add_ps(gf[c], gb[c]));
        litSpec8(k.shade, g, lit, spec);
    }
    // Every lane's entries exist (its scalars are clamped), so every pair is looked up, open
    // or not (the closed lanes are masked when compositing): a test per pair is a branch the
    // predictor misses, as in the classic loop.
    __m256 c2[4];
    for (int pair = 0; pair < 4; ++pair) {
        const int l = 2 * pair;
        const __m256i sel = pairLanes(l);
        __m256 c;
        if (kBilinear) {
            // Entries (qf, qb), (qf + 1, qb) in one 32-byte load, the row qb + 1 in another;
            // t = e0 + wf (e0' - e0), b likewise, c = t + wb (b - t) per channel.
            const float* p0 = rgba + at[l];
            const float* p1 = rgba + at[l + 1];
            const __m256 r0 = _mm256_loadu_ps(p0), s0 = _mm256_loadu_ps(p1);
            const __m256 r1 = _mm256_loadu_ps(p0 + k.rowEntries),
                         s1 = _mm256_loadu_ps(p1 + k.rowEntries);
            const __m256 lo0 = _mm256_permute2f128_ps(r0, s0, 0x20);
            const __m256 hi0 = _mm256_permute2f128_ps(r0, s0, 0x31);
            const __m256 lo1 = _mm256_permute2f128_ps(r1, s1, 0x20);
            const __m256 hi1 = _mm256_permute2f128_ps(r1, s1, 0x31);
            const __m256 wfp = _mm256_permutevar8x32_ps(wf, sel);
            const __m256 wbp = _mm256_permutevar8x32_ps(wb, sel);
            const __m256 t = _mm256_add_ps(lo0, _mm256_mul_ps(wfp, _mm256_sub_ps(hi0, lo0)));
            const __m256 b = _mm256_add_ps(lo1, _mm256_mul_ps(wfp, _mm256_sub_ps(hi1, lo1)));
            c = _mm256_add_ps(t, _mm256_mul_ps(wbp, _mm256_sub_ps(b, t)));
        } else {
            const __m128 e0 = _mm_loadu_ps(rgba + at[l]);
            const __m128 e1 = _mm_loadu_ps(rgba + at[l + 1]);
            c = _mm256_insertf128_ps(_mm256_castps128_ps256(e0), e1, 1);
        }
        if (kShade) c = shadePair(c, lit, spec, l);
        c2[pair] = c;
    }
    return compositeBlock(c2, _mm256_castsi256_ps(valid), planarRow + std::size_t(first) * 4,
                          k.vert);
}

// Pixels [u, end] block by block, the blocks tested against `a.zero` where it is given.
template <bool kBilinear, bool kShade>
FSW_AVX2_INLINE int64_t compositeSlabRun(const SlabRun& a, OpaqueLinks& links, int u, int end,
                                         float* planarRow) {
    constexpr int kB = SliceStack::kBlock;
    const SlabConstants k = slabConstants<kShade>(a);
    const int* next = links.data();
    const bool terminate = a.terminate;
    int64_t walked = 0;
    while (u <= end) {
        // The block of pixel u (planar_rows.hpp); its pixels before u are masked.
        const int first = u & ~(planar::kPixels - 1);
        const int last = std::min(first + planar::kPixels - 1, end);
        if (a.zero) {
            // Every tap of pixels u..last lies in these blocks (at most two per slice).
            const int f0 = (u + a.offF) / kB, f1 = (last + a.offF) / kB;
            const int b0 = (u + a.offB) / kB, b1 = (last + a.offB) / kB;
            const float lo = std::min(std::min(a.blockMinF[f0], a.blockMinF[f1]),
                                      std::min(a.blockMinB[b0], a.blockMinB[b1]));
            const float hi = std::max(std::max(a.blockMaxF[f0], a.blockMaxF[f1]),
                                      std::max(a.blockMaxB[b0], a.blockMaxB[b1]));
            if (a.zero->transparent(lo, hi)) {
                u = last + 1;
                if (terminate && u <= end) u = links.find(u);
                continue;
            }
        }
        const __m256i valid = openLanes(first, u, end, terminate, next);
        const unsigned todo = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(valid)));
        if (!todo) {
            u = links.find(u);  // the block's open pixels are opaque: jump
            continue;
        }
        walked += __builtin_popcount(todo);
        const __m256 reached = compositeSlabBlock<kBilinear, kShade>(a, k, first, valid, planarRow);
        if (terminate) markOpaqueLanes(links, first, reached);
        u = first + planar::kPixels;
    }
    return walked;
}

// The pixels `px` by the set bits of the row's blocks (as compositeClassicRowAvx2): those whose
// front or back tap block is visible.
template <bool kBilinear, bool kShade>
FSW_AVX2_INLINE int64_t compositeSlabRow(const SlabRun& a, const SlabRowPixels& px,
                                         OpaqueLinks& links, float* planarRow) {
    if (px.first > px.end) return 0;
    const SlabConstants k = slabConstants<kShade>(a);
    int* const next = links.data();
    const TapBlocks front(px.frontBits, px.tapWords, a.offF);
    const TapBlocks back(px.backBits, px.tapWords, a.offB);
    const RowVisit row(px.first, px.end);
    int64_t walked = 0;
    for (int w = row.firstWord(); w <= row.lastWord(); ++w) {
        const TapWord fw = front.word(64 * w), bw = back.word(64 * w);
        const uint64_t m0 = (fw.any() | bw.any()) & px.openBlocks[w] & row.range(w);
        if (!m0) continue;
        if (px.prefetch) {  // the next slab's back slice (its front is this one's back)
            int xa, xb;
            row.pixels(w, m0, xa, xb);
            prefetchTapRows(a.codesBack, a.back, px.nextSlice + xa + a.offB, xb - xa + 2,
                            a.rowStride, px.prefetchTop);
        }
        uint64_t closed = 0;  // blocks whose pixels are all opaque now
        for (uint64_t m = m0; m; m &= m - 1) {
            const int bit = __builtin_ctzll(m), first = 8 * (64 * w + bit);
            __m256i x, links0;
            const __m256i valid =
                _mm256_and_si256(_mm256_or_si256(front.lanes(fw, bit), back.lanes(bw, bit)),
                                 row.openLanes(first / 8, a.terminate, next, x, links0));
            const unsigned open = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(valid)));
            if (!open) continue;
            walked += __builtin_popcount(open);
            const __m256 reached =
                compositeSlabBlock<kBilinear, kShade>(a, k, first, valid, planarRow);
            if (a.terminate)
                closed |= allOpaque(markOpaqueLanes(links, first, reached, links0), x) << bit;
        }
        px.openBlocks[w] &= ~closed;
    }
    return walked;
}

}  // namespace

__attribute__((target("avx2"))) int64_t compositeSlabRunAvx2(const SlabRun& run, OpaqueLinks& links,
                                                             int u, int end, float* planarRow) {
    if (run.shader)
        return run.bilinear ? compositeSlabRun<true, true>(run, links, u, end, planarRow)
                            : compositeSlabRun<false, true>(run, links, u, end, planarRow);
    return run.bilinear ? compositeSlabRun<true, false>(run, links, u, end, planarRow)
                        : compositeSlabRun<false, false>(run, links, u, end, planarRow);
}

__attribute__((target("avx2"))) int64_t compositeSlabRowAvx2(const SlabRun& run,
                                                             const SlabRowPixels& px,
                                                             OpaqueLinks& links, float* planarRow) {
    if (run.shader)
        return run.bilinear ? compositeSlabRow<true, true>(run, px, links, planarRow)
                            : compositeSlabRow<false, true>(run, px, links, planarRow);
    return run.bilinear ? compositeSlabRow<true, false>(run, px, links, planarRow)
                        : compositeSlabRow<false, false>(run, px, links, planarRow);
}

#else

int64_t compositeSlabRunAvx2(const SlabRun&, OpaqueLinks&, int, int, float*) {
    return -1;  // never called: avx2Enabled() is false here
}

int64_t compositeSlabRowAvx2(const SlabRun&, const SlabRowPixels&, OpaqueLinks&, float*) {
    return -1;  // never called: avx2Enabled() is false here
}

#endif

}  // namespace fsw
