#include "direct_send.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>

#include "fsw/brick.hpp"

namespace fsw::mpi {

namespace {

// Rows [rowBegin(b), rowBegin(b + 1)) are rank b's band.
int rowBegin(int band, int bands, int height) {
    return int(int64_t(height) * band / bands);
}

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// A rectangle of pixels: rows [row0, row0 + rows), columns [col0, col0 + cols).
struct Rect {
    int row0 = 0, rows = 0, col0 = 0, cols = 0;
    int floats() const { return rows * cols * 4; }
};

// The smallest rectangle of `img`'s rows [r0, r1) outside which every pixel is zero (premultiplied:
// a pixel with no opacity and no colour), empty when all are.
Rect nonzeroRect(const Image& img, int r0, int r1) {
    const int W = img.width();
    int top = r1, bottom = r0 - 1, left = W, right = -1;
    for (int y = r0; y < r1; ++y) {
        const float* p = img.at(0, y);
        int first = -1, last = -1;
        for (int x = 0; x < W; ++x)
            if (p[4 * x] != 0 || p[4 * x + 1] != 0 || p[4 * x + 2] != 0 || p[4 * x + 3] != 0) {
                if (first < 0) first = x;
                last = x;
            }
        if (first < 0) continue;
        top = std::min(top, y);
        bottom = y;
        left = std::min(left, first);
        right = std::max(right, last);
    }
    if (bottom < top) return {};
    return {top, bottom - top + 1, left, right - left + 1};
}

// The part of `r` within rows [r0, r1).
Rect clipRows(const Rect& r, int r0, int r1) {
    const int a = std::max(r.row0, r0), b = std::min(r.row0 + r.rows, r1);
    if (b <= a || r.cols == 0) return {};
    return {a, b - a, r.col0, r.cols};
}

// Appends the rectangle's pixels of `img`, row by row.
void pack(const Image& img, const Rect& r, std::vector<float>& out) {
    for (int y = r.row0; y < r.row0 + r.rows; ++y) {
        const float* p = img.at(r.col0, y);
        out.insert(out.end(), p, p + std::size_t(r.cols) * 4);
    }
}

// Writes packed pixels into rows of `dst` (W floats x 4 a row, its first row `dstRow0`).
void unpack(const float* src, const Rect& r, int W, int dstRow0, float* dst) {
    for (int y = 0; y < r.rows; ++y)
        std::memcpy(dst + (std::size_t(r.row0 - dstRow0 + y) * W + r.col0) * 4,
                    src + std::size_t(y) * r.cols * 4, std::size_t(r.cols) * 4 * sizeof(float));
}

}  // namespace

Image compositeDirectSend(const Ranks& r, const Image& layer, const std::vector<int>& order,
                          CompositeFigures* figures) {
    const int W = layer.width(), H = layer.height(), P = r.size;
    CompositeFigures fig;
    auto t = std::chrono::steady_clock::now();
    // Each rank sends rank b the part of its layer's nonzero rectangle in b's band of rows.
    const Rect mine = nonzeroRect(layer, 0, H);
    std::vector<std::array<int, 4>> sendRects(static_cast<std::size_t>(P));
    std::vector<int> sendCounts(static_cast<std::size_t>(P)),
        sendOffsets(static_cast<std::size_t>(P));
    std::vector<float> sendBuf;
    for (int b = 0; b < P; ++b) {
        const Rect part = clipRows(mine, rowBegin(b, P, H), rowBegin(b + 1, P, H));
        sendRects[std::size_t(b)] = {part.row0, part.rows, part.col0, part.cols};
        sendOffsets[std::size_t(b)] = int(sendBuf.size());
        sendCounts[std::size_t(b)] = part.floats();
        pack(layer, part, sendBuf);
        if (b != r.rank) fig.bytesSent += uint64_t(part.floats()) * sizeof(float);
    }
    std::vector<std::array<int, 4>> recvRects(static_cast<std::size_t>(P));
    MPI_Alltoall(sendRects.data(), 4, MPI_INT, recvRects.data(), 4, MPI_INT, r.comm);
    std::vector<int> recvCounts(static_cast<std::size_t>(P)),
        recvOffsets(static_cast<std::size_t>(P));
    int total = 0;
    for (int s = 0; s < P; ++s) {
        const std::array<int, 4>& q = recvRects[std::size_t(s)];
        recvOffsets[std::size_t(s)] = total;
        recvCounts[std::size_t(s)] = q[1] * q[3] * 4;
        total += recvCounts[std::size_t(s)];
    }
    std::vector<float> recvBuf(static_cast<std::size_t>(std::max(total, 1)));
    MPI_Alltoallv(sendBuf.data(), sendCounts.data(), sendOffsets.data(), MPI_FLOAT, recvBuf.data(),
                  recvCounts.data(), recvOffsets.data(), MPI_FLOAT, r.comm);
    fig.exchangeMs = msSince(t);

    // The band of the front rank, then every other rank's behind it, in order.
    t = std::chrono::steady_clock::now();
    const int band0 = rowBegin(r.rank, P, H), myRows = rowBegin(r.rank + 1, P, H) - band0;
    Image acc(W, myRows), behind(W, myRows);
    for (std::size_t n = 0; n < order.size(); ++n) {
        const int s = order[n];
        const std::array<int, 4>& q = recvRects[std::size_t(s)];
        Image& into = n == 0 ? acc : behind;
        if (n > 0) std::fill(behind.pixels().begin(), behind.pixels().end(), 0.0f);
        unpack(recvBuf.data() + recvOffsets[std::size_t(s)], Rect{q[0], q[1], q[2], q[3]}, W, band0,
               into.pixels().data());
        if (n > 0) compositeBehind(acc, behind);
    }
    fig.compositeMs = msSince(t);

    // Rank 0 gathers every band's nonzero rectangle into the whole image.
    t = std::chrono::steady_clock::now();
    const Rect done = nonzeroRect(acc, 0, myRows);
    const std::array<int, 4> head = {done.row0 + band0, done.rows, done.col0, done.cols};
    std::vector<std::array<int, 4>> heads(static_cast<std::size_t>(r.rank == 0 ? P : 0));
    MPI_Gather(head.data(), 4, MPI_INT, heads.data(), 4, MPI_INT, 0, r.comm);
    std::vector<float> packed;
    pack(acc, done, packed);
    std::vector<int> counts(heads.size()), offsets(heads.size());
    int gathered = 0;
    for (std::size_t s = 0; s < heads.size(); ++s) {
        offsets[s] = gathered;
        counts[s] = heads[s][1] * heads[s][3] * 4;
        gathered += counts[s];
    }
    std::vector<float> all(static_cast<std::size_t>(r.rank == 0 ? std::max(gathered, 1) : 0));
    MPI_Gatherv(packed.data(), int(packed.size()), MPI_FLOAT, all.data(), counts.data(),
                offsets.data(), MPI_FLOAT, 0, r.comm);
    if (r.rank != 0) fig.bytesSent += uint64_t(packed.size()) * sizeof(float);
    Image whole;
    if (r.rank == 0) {
        whole.reset(W, H);
        for (std::size_t s = 0; s < heads.size(); ++s) {
            const std::array<int, 4>& q = heads[s];
            unpack(all.data() + offsets[s], Rect{q[0], q[1], q[2], q[3]}, W, 0,
                   whole.pixels().data());
        }
    }
    fig.gatherMs = msSince(t);
    if (figures) *figures = fig;
    return whole;
}

}  // namespace fsw::mpi
