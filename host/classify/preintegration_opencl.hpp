// Pre-integration tables on OpenCL (kernels/preintegration.cl), and the host-side preparation
// both builders share (host/classify/preintegration.cpp), so that the CPU and the device
// integrate the same pieces with the same arithmetic.
//
// Both builders work on the transfer function's own control points, not on a sampled copy:
// the TF is piecewise linear in colour and opacity, so its intervals (TfPieces) describe it
// exactly, a peak narrower than any sampling grid is never lost, and the opacity of a piece
// integrates in closed form. (A 4096-entry sampled TF, the other option, would put every
// table entry through up to 4096 pieces and blur features narrower than 1/4096.)
#pragma once
#include <vector>

#include "fsw/preintegration.hpp"

namespace fsw {

namespace preint {

// One linear piece [x0, x1] of the TF per 10 doubles: x0, x1, r0, g0, b0, u0, r1, g1, b1, u1,
// where u = max(1 - alpha_tf, 1e-6) and the values are the limits from inside the piece (a
// step, two points at one position, is a zero-width gap between pieces). A piece whose u
// crosses 1e-6 is split there, so u is linear in every piece. The pieces cover [0, 1] in
// order; the constant tails below the first and above the last point are pieces.
constexpr int kPieceStride = 10;
// Exact build: substeps per piece at most.
constexpr int kMaxSubsteps = 2048;
std::vector<double> tfPieces(const TransferFunction& tf);

// The TF at every table node s_q = q / (size - 1) as TransferFunction::evaluate gives it:
// r, g, b, u = 1 - alpha per node (the diagonal s_f == s_b is point sampling).
std::vector<double> nodeValues(const TransferFunction& tf, int size);

// Fast build: cumulative integral functions at the table nodes, T(s_q) = int_0^s_q tau ds
// (1 per node) and K(s_q) = int_0^s_q tau c ds (3 per node), integrated piece by piece on a
// fine grid (kFastGridCells per unit scalar; tau in closed form). Split as hi + lo so that a
// float device can form differences without cancellation (lo is 0 in double).
constexpr int kFastGridCells = 8192;
struct FastIntegrals {
    std::vector<double> tHi, tLo, kHi, kLo;
};
FastIntegrals fastIntegrals(const std::vector<double>& pieces, int size, bool splitForFloat);

// Throws InputError unless 2 <= size <= 4096 and length is positive and finite.
void validate(int size, double length, const char* what);

}  // namespace preint

// The table of buildPreintegrationTable computed on OpenCL device `device` (a flat index;
// -1 = FSW_DEVICE or 0, see resolveOpenCLDevice): one work item per entry. In double on fp64
// devices (then equal to the CPU's table to float rounding), else in float
// (FSW_OPENCL_FP32=1 forces float). Throws InputError for bad arguments or no device, Error
// for OpenCL failures.
PreintegrationTable buildPreintegrationTableOpenCL(
    int device, const TransferFunction& tf, double length, int size = 256,
    PreintegrationMethod method = PreintegrationMethod::Exact);

}  // namespace fsw
