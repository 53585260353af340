// Pre-integration tables (Engel et al. 2001; Schulze et al. 2003; design.md §4): the colour
// and opacity of a ray segment of length d whose scalar varies linearly from s_f (front) to
// s_b (back), for every pair (s_f, s_b) on a size x size grid over the normalized range.
//
// With extinction tau(s) = -ln(1 - alpha_tf(s)) / d_ref (the transfer function's opacity is
// per unit length d_ref = 1) and s(w) = (1 - w) s_f + w s_b:
//   alpha = 1 - exp(-d int_0^1 tau(s(w)) dw),
//   C     = d int_0^1 tau(s(w)) c(s(w)) exp(-d int_0^w tau(s(w')) dw') dw   (premultiplied).
// Exact: numerical integration with self-attenuation, to a stated tolerance. Fast: integral
// functions T(s) = int tau, K(s) = int tau c (no self-attenuation inside the segment).
#pragma once
#include <vector>

#include "fsw/export.hpp"
#include "fsw/transfer_function.hpp"

namespace fsw {

enum class PreintegrationMethod { Exact, Fast };
enum class TableLookup { Nearest, Bilinear };

struct FSW_API PreintegrationTable {
    int size = 0;       // entries per axis; entry q holds scalar q / (size - 1)
    double length = 1;  // segment length d in units of the TF's reference length
    PreintegrationMethod method = PreintegrationMethod::Exact;
    // size * size * 4, premultiplied; entry (sf, sb) at (sb * size + sf) * 4
    std::vector<float> rgba;

    // Premultiplied RGBA of the segment (s_f, s_b), scalars normalized to [0, 1] (clamped).
    void lookup(float sf, float sb, TableLookup mode, float out[4]) const;
};

// Builds the table on the CPU (threads: 0 = all cores). Throws InputError for size < 2 or
// > 4096, or a length that is not positive and finite.
FSW_API PreintegrationTable buildPreintegrationTable(
    const TransferFunction& tf, double length, int size = 256,
    PreintegrationMethod method = PreintegrationMethod::Exact, int threads = 0);

// ---- additions (host/classify/preintegration.cpp) ----
//
// How the two builds compute (details atop host/classify/preintegration.cpp):
// - both integrate the TF's own linear pieces (cut at its control points, so a peak between
//   s_f and s_b is never stepped over); the opacity is exact in both (closed form);
// - Exact composites colour with self-attenuation; measured within 2e-6 of a 2M-step brute
//   force (tests/classify/test_preintegration.cpp);
// - Fast: colour = alpha * (K(s_b) - K(s_f)) / (T(s_b) - T(s_f)), the tau-weighted mean colour
//   times alpha (Engel's d (K(s_b) - K(s_f)) / (s_b - s_f) to first order in the opacity, but
//   within [0, alpha] for opaque segments); symmetric in s_f, s_b; good for low opacity only.
// - the diagonal s_f == s_b is point sampling with opacity correction in both:
//   a = 1 - (1 - alpha_tf(s))^d, C = c(s) a.

// The largest opacity per unit length the tables use: alpha_tf >= 1 - 1e-6 is clamped there,
// so extinction is at most tau = -ln(1e-6) = 13.8 per unit length (an opaque TF point stays a
// very large finite extinction; a segment of length 1 through it has alpha = 1 - 1e-6).
constexpr double kPreintegrationMaxAlpha = 1.0 - 1e-6;

// Exact build: the a-priori colour error estimate per TF piece crossed by a segment that the
// substep count is derived from (the measured error against brute-force integration is
// reported in tests/classify/test_preintegration.cpp; opacity is integrated in closed form).
constexpr double kPreintegrationColourTolerance = 1e-6;

// Opacity and colour correction of one premultiplied entry for a segment `ratio` = d'/d times
// as long (design.md §4): a' = 1 - (1 - a)^ratio, C' = C a'/a (C' = 0 where a = 0).
FSW_API void correctEntryForLength(const float in[4], double ratio, float out[4]);

// `table` corrected entry by entry to the segment length `newLength` (same size and method).
// Exact for a constant TF; for a varying one an approximation (the paper's colour
// correction), since the table is not a function of the opacity alone. Throws InputError for
// a newLength that is not positive and finite or a malformed table.
FSW_API PreintegrationTable correctForLength(const PreintegrationTable& table, double newLength,
                                             int threads = 0);

}  // namespace fsw
