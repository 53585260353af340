// Parallel loops over an index range on a bounded number of threads (TBB).
#pragma once
#include <cstdint>
#include <functional>

namespace fsw {

// Most threads a loop runs on: the cap validateOptions puts on RenderOptions::threads.
constexpr int kMaxParallelThreads = 256;

// Number of threads for `requested` (0 = all hardware threads), at most
// kMaxParallelThreads: a larger request runs on 256 threads rather than making an arena of
// that many slots.
int resolveThreads(int requested);

// Calls fn(begin, end) on disjoint chunks covering [0, n), on up to `threads` threads.
// `grain` is the chunk size.
void parallelFor(int64_t n, int threads, int64_t grain,
                 const std::function<void(int64_t, int64_t)>& fn);

}  // namespace fsw
