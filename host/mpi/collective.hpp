// What every rank of fsw-mpi must agree on: whether a step worked everywhere (one message for
// the user, from rank 0, naming the rank that failed), the whole volume's value range.
#pragma once
#include <mpi.h>

#include <functional>
#include <string>

#include "fsw/volume_view.hpp"

namespace fsw::mpi {

struct Ranks {
    MPI_Comm comm = MPI_COMM_WORLD;
    int rank = 0, size = 1;
};

// The outcome of a step on every rank: 0 where all ranks succeeded, else the exit code of the
// first rank that failed (2 bad input, 1 anything else), after rank 0 printed that rank's
// message ("fsw-mpi: rank 2 of 4: <what>: ...", and how many others failed). Collective: every
// rank calls it once per step, failed or not, so no rank waits on one that has given up.
int agree(const Ranks& r, int code, const std::string& message);

// Runs `step`, catching what it throws (InputError: code 2, anything else 1), then agree().
int runStep(const Ranks& r, const std::string& what, const std::function<void()>& step);

// The union of every rank's range (min of lo, max of hi).
ValueRange wholeRange(const Ranks& r, const ValueRange& mine);

}  // namespace fsw::mpi
