// AVX2 compositing of a slice row in aligned blocks of eight pixels: the row's blocks visited by
// the set bits of its visible and not yet opaque blocks (one loop per row, whatever its runs, so
// that no per-run loop exit is left to the branch predictor), eight samples interpolated, tested
// and indexed at once (taps by unaligned loads, opaque pixels masked), all eight classified two
// per register, transposed to planar channels and composited at once onto planar rows
// (planar_rows.hpp), the pixels reaching the ERT threshold marked opaque by one store. The
// alternatives tried and what they cost: bench/README.md, "Design measurements".
#include "render/classic/classic_avx2.hpp"

#include <algorithm>

#include "classify/classification_lut.hpp"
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

// A run's frame-wide constants in registers.
struct RunConstants {
    __m256 wi, wj, lo, hi, ert, scale, codeZero, codeScale;
    __m256i maxIndex;
};

FSW_AVX2_INLINE RunConstants runConstants(const ClassicRun& a) {
    constexpr int n = ClassificationLut::kEntries;
    return {_mm256_set1_ps(a.wi),       _mm256_set1_ps(a.wj),        _mm256_set1_ps(a.lo),
            _mm256_set1_ps(a.hi),       _mm256_set1_ps(a.ert),       _mm256_set1_ps(float(n - 1)),
            _mm256_set1_ps(a.codeZero), _mm256_set1_ps(a.codeScale), _mm256_set1_epi32(n - 2)};
}

// The samples of pixels first .. first + 7 from coded taps: bilerp8 of the codes, normalized.
FSW_AVX2_INLINE __m256 codedSamples(const ClassicRun& a, const RunConstants& k, int first) {
    return avx2::codedBilerp8(a.codes + (first + a.off), a.rowStride, k.wi, k.wj, k.codeZero,
                              k.codeScale);
}

// The samples of the block's pixels first .. first + 7 of run `a` at the lanes `valid`: which
// are visible (lanes in (lo, hi), returned as bits and in `vis`) and their classified, with
// kShade shaded, RGBA two pixels per register in c2 (of every lane, visible or not).
template <bool kShade>
FSW_AVX2_INLINE unsigned classifyBlock(const ClassicRun& a, const RunConstants& k,
                                       const avx2::ShadeConstants& shade, int first, __m256 valid,
                                       __m256& vis, __m256 c2[4]) {
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 s = a.codes ? codedSamples(a, k, first)
                             : avx2::bilerp8(a.row + (first + a.off), a.rowStride, k.wi, k.wj);
    vis = _mm256_and_ps(valid, _mm256_and_ps(_mm256_cmp_ps(s, k.lo, _CMP_GT_OQ),
                                             _mm256_cmp_ps(s, k.hi, _CMP_LT_OQ)));
    const unsigned todo = unsigned(_mm256_movemask_ps(vis));
    if (!todo) return 0;
    // std::clamp(s, 0, 1) * (n - 1); max_ps yields 0 for a NaN s, so every index is valid.
    const __m256 x = _mm256_mul_ps(_mm256_min_ps(_mm256_max_ps(s, zero), one), k.scale);
    const __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(x), k.maxIndex);
    alignas(32) int at[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(at), _mm256_slli_epi32(i, 2));
    // Through memory: eight loads of the indices instead of the eight extracts GCC would pick
    // (measured faster).
    __asm__("" : "+m"(at));
    const __m256 w = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
    alignas(32) double lit[8], spec[8];
    if (kShade) {
        __m256 g[3];
        avx2::gradient8(a.gradients + int64_t(first + a.off) * 3, a.rowStride * 3, k.wi, k.wj, g);
        avx2::litSpec8(shade, g, lit, spec);
    }
    // Two pixels per register: a 32-byte load at an entry holds it and the next one. Every
    // pair is classified, visible or not (the invisible lanes are masked when compositing):
    // a test per pair is a branch the predictor misses.
    for (int pair = 0; pair < 4; ++pair) {
        const int l = 2 * pair;
        const __m256 e0 = _mm256_loadu_ps(a.table + at[l]);
        const __m256 e1 = _mm256_loadu_ps(a.table + at[l + 1]);
        const __m256 lo = _mm256_permute2f128_ps(e0, e1, 0x20);
        const __m256 hi = _mm256_permute2f128_ps(e0, e1, 0x31);
        const __m256 wp = _mm256_permutevar8x32_ps(w, avx2::pairLanes(l));
        __m256 c = _mm256_add_ps(lo, _mm256_mul_ps(wp, _mm256_sub_ps(hi, lo)));
        if (kShade) c = avx2::shadePair(c, lit, spec, l);
        c2[pair] = c;
    }
    return todo;
}

template <bool kShade>
FSW_AVX2_INLINE int64_t compositeRow(const ClassicRun& a, const ClassicRowPixels& px,
                                     OpaqueLinks& links, float* planarRow) {
    static_assert(SliceStack::kBlock == planar::kPixels, "tap blocks and pixel blocks of eight");
    if (px.first > px.end) return 0;
    const RunConstants k = runConstants(a);
    int* const next = links.data();
    avx2::ShadeConstants shade;
    if (kShade) shade = avx2::shadeConstants(*a.shader);
    const avx2::TapBlocks taps(px.tapBits, px.tapWords, a.off);
    const avx2::RowVisit row(px.first, px.end);
    int64_t walked = 0;
    for (int w = row.firstWord(); w <= row.lastWord(); ++w) {
        const avx2::TapWord tw = taps.word(64 * w);
        const uint64_t m0 = tw.any() & px.openBlocks[w] & row.range(w);
        if (!m0) continue;
        if (px.prefetch) {
            int xa, xb;
            row.pixels(w, m0, xa, xb);
            prefetchTapRows(a.codes, a.row, px.nextSlice + xa + a.off, xb - xa + 2, a.rowStride,
                            px.prefetchTop);
        }
        uint64_t closed = 0;  // blocks whose pixels are all opaque now
        for (uint64_t m = m0; m; m &= m - 1) {
            const int bit = __builtin_ctzll(m), first = 8 * (64 * w + bit);
            // The lanes whose tap block is visible, inside the row and not opaque.
            __m256i x, links0;
            const __m256 valid = _mm256_castsi256_ps(_mm256_and_si256(
                taps.lanes(tw, bit), row.openLanes(first / 8, a.terminate, next, x, links0)));
            const unsigned open = unsigned(_mm256_movemask_ps(valid));
            if (!open) continue;
            walked += __builtin_popcount(open);
            __m256 vis, c2[4];
            if (!classifyBlock<kShade>(a, k, shade, first, valid, vis, c2)) continue;
            const __m256 reached =
                avx2::compositeBlock(c2, vis, planarRow + std::size_t(first) * 4, k.ert);
            // Branchless: a branch on whether any lane reached it is unpredictable where pixels
            // become opaque (engine).
            if (a.terminate)
                closed |= avx2::allOpaque(avx2::markOpaqueLanes(links, first, reached, links0), x)
                          << bit;
        }
        px.openBlocks[w] &= ~closed;
    }
    return walked;
}

}  // namespace

__attribute__((target("avx2"))) int64_t compositeClassicRowAvx2(const ClassicRun& a,
                                                                const ClassicRowPixels& px,
                                                                OpaqueLinks& links,
                                                                float* planarRow) {
    return a.shader ? compositeRow<true>(a, px, links, planarRow)
                    : compositeRow<false>(a, px, links, planarRow);
}

#else

int64_t compositeClassicRowAvx2(const ClassicRun&, const ClassicRowPixels&, OpaqueLinks&, float*) {
    return -1;  // never called: avx2Enabled() is false here
}

#endif

}  // namespace fsw
