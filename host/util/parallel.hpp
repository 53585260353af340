// Parallel loops over an index range on a bounded number of threads (TBB).
#pragma once
#include <cstdint>
#include <functional>

namespace fsw {

// Number of threads for `requested` (0 = all hardware threads).
int resolveThreads(int requested);

// Calls fn(begin, end) on disjoint chunks covering [0, n), on up to `threads` threads.
// `grain` is the chunk size.
void parallelFor(int64_t n, int threads, int64_t grain,
                 const std::function<void(int64_t, int64_t)>& fn);

}  // namespace fsw
