#include "direct_send.hpp"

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

}  // namespace

Image compositeDirectSend(const Ranks& r, const Image& layer, const std::vector<int>& order,
                          CompositeFigures* figures) {
    const int W = layer.width(), H = layer.height(), P = r.size;
    const int floatsPerRow = W * 4;
    std::vector<int> sendCounts(static_cast<std::size_t>(P)),
        sendOffsets(static_cast<std::size_t>(P));
    for (int b = 0; b < P; ++b) {
        sendOffsets[std::size_t(b)] = rowBegin(b, P, H) * floatsPerRow;
        sendCounts[std::size_t(b)] = (rowBegin(b + 1, P, H) - rowBegin(b, P, H)) * floatsPerRow;
    }
    const int myRows = rowBegin(r.rank + 1, P, H) - rowBegin(r.rank, P, H);
    const int bandFloats = myRows * floatsPerRow;
    std::vector<int> recvCounts(static_cast<std::size_t>(P), bandFloats),
        recvOffsets(static_cast<std::size_t>(P));
    for (int b = 0; b < P; ++b) recvOffsets[std::size_t(b)] = b * bandFloats;
    std::vector<float> bands(std::size_t(bandFloats) * std::size_t(P));
    auto t = std::chrono::steady_clock::now();
    MPI_Alltoallv(layer.pixels().data(), sendCounts.data(), sendOffsets.data(), MPI_FLOAT,
                  bands.data(), recvCounts.data(), recvOffsets.data(), MPI_FLOAT, r.comm);
    CompositeFigures fig;
    fig.exchangeMs = msSince(t);
    for (int b = 0; b < P; ++b)
        if (b != r.rank) fig.bytesSent += uint64_t(sendCounts[std::size_t(b)]) * sizeof(float);

    // The band of the front rank, then every other rank's behind it, in order.
    t = std::chrono::steady_clock::now();
    Image mine(W, myRows), behind(W, myRows);
    const auto bandOf = [&](int rank, Image& into) {
        std::memcpy(into.pixels().data(), bands.data() + std::size_t(rank) * bandFloats,
                    std::size_t(bandFloats) * sizeof(float));
    };
    bandOf(order.front(), mine);
    for (std::size_t n = 1; n < order.size(); ++n) {
        bandOf(order[n], behind);
        compositeBehind(mine, behind);
    }
    fig.compositeMs = msSince(t);

    t = std::chrono::steady_clock::now();
    std::vector<int> gatherCounts(static_cast<std::size_t>(P)),
        gatherOffsets(static_cast<std::size_t>(P));
    for (int b = 0; b < P; ++b) {
        gatherOffsets[std::size_t(b)] = sendOffsets[std::size_t(b)];
        gatherCounts[std::size_t(b)] = sendCounts[std::size_t(b)];
    }
    Image whole;
    if (r.rank == 0) whole.reset(W, H);
    MPI_Gatherv(mine.pixels().data(), bandFloats, MPI_FLOAT,
                r.rank == 0 ? whole.pixels().data() : nullptr, gatherCounts.data(),
                gatherOffsets.data(), MPI_FLOAT, 0, r.comm);
    fig.gatherMs = msSince(t);
    if (r.rank != 0) fig.bytesSent += uint64_t(bandFloats) * sizeof(float);
    if (figures) *figures = fig;
    return whole;
}

}  // namespace fsw::mpi
