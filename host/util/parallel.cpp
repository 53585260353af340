// TBB-backed parallel loops.
#include "util/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <thread>

namespace fsw {

int resolveThreads(int requested) {
    if (requested > 0) return requested;
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1 : int(n);
}

void parallelFor(int64_t n, int threads, int64_t grain,
                 const std::function<void(int64_t, int64_t)>& fn) {
    if (n <= 0) return;
    const int t = resolveThreads(threads);
    if (t == 1 || n <= grain) {
        fn(0, n);
        return;
    }
    tbb::task_arena arena(t);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, grain > 0 ? grain : 1),
                          [&](const tbb::blocked_range<int64_t>& r) { fn(r.begin(), r.end()); });
    });
}

}  // namespace fsw
