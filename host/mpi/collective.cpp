#include "collective.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <vector>

#include "fsw/error.hpp"

namespace fsw::mpi {

namespace {
constexpr int kMessageBytes = 2048;
}

int agree(const Ranks& r, int code, const std::string& message) {
    int worst = code;
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_INT, MPI_MAX, r.comm);
    if (worst == 0) return 0;
    std::vector<int> codes(static_cast<std::size_t>(r.size), 0);
    MPI_Gather(&code, 1, MPI_INT, codes.data(), 1, MPI_INT, 0, r.comm);
    std::vector<char> mine(kMessageBytes, 0), all;
    std::strncpy(mine.data(), message.c_str(), kMessageBytes - 1);
    if (r.rank == 0) all.resize(std::size_t(kMessageBytes) * std::size_t(r.size));
    MPI_Gather(mine.data(), kMessageBytes, MPI_CHAR, all.data(), kMessageBytes, MPI_CHAR, 0,
               r.comm);
    int first = -1, failed = 0;
    for (int k = 0; k < r.size; ++k)
        if (codes[std::size_t(k)] != 0) {
            if (first < 0) first = k;
            ++failed;
        }
    MPI_Bcast(&first, 1, MPI_INT, 0, r.comm);
    if (r.rank == 0) {
        std::fprintf(stderr, "fsw-mpi: rank %d of %d: %s", first, r.size,
                     all.data() + std::size_t(first) * kMessageBytes);
        if (failed > 1) std::fprintf(stderr, " (%d other ranks failed too)", failed - 1);
        std::fprintf(stderr, "\n");
    }
    int firstCode = code;
    MPI_Bcast(&firstCode, 1, MPI_INT, first, r.comm);
    return firstCode;
}

int runStep(const Ranks& r, const std::string& what, const std::function<void()>& step) {
    int code = 0;
    std::string message;
    try {
        step();
    } catch (const InputError& e) {
        code = 2;
        message = what + ": " + e.what();
    } catch (const std::exception& e) {
        code = 1;
        message = what + ": " + e.what();
    }
    return agree(r, code, message);
}

ValueRange wholeRange(const Ranks& r, const ValueRange& mine) {
    double lo = mine.lo, hi = mine.hi;
    MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPI_DOUBLE, MPI_MIN, r.comm);
    MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPI_DOUBLE, MPI_MAX, r.comm);
    return {lo, hi};
}

}  // namespace fsw::mpi
