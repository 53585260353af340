// TBB-backed parallel loops.
#include "util/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace fsw {

int resolveThreads(int requested) {
    if (requested > 0) return std::min(requested, kMaxParallelThreads);
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1 : std::min(int(n), kMaxParallelThreads);
}

namespace {

// One arena per thread count, made once: an arena per call would set up its thread slots on
// every loop of every frame. Never destroyed (no TBB call during static destruction).
tbb::task_arena& arena(int threads) {
    static std::mutex mutex;
    static auto* arenas = new std::map<int, std::unique_ptr<tbb::task_arena>>();
    std::lock_guard<std::mutex> lock(mutex);
    auto& a = (*arenas)[threads];
    if (!a) a = std::make_unique<tbb::task_arena>(threads);
    return *a;
}

}  // namespace

void parallelFor(int64_t n, int threads, int64_t grain,
                 const std::function<void(int64_t, int64_t)>& fn) {
    if (n <= 0) return;
    const int t = resolveThreads(threads);
    if (t == 1 || n <= grain) {
        fn(0, n);
        return;
    }
    arena(t).execute([&] {
        tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, grain > 0 ? grain : 1),
                          [&](const tbb::blocked_range<int64_t>& r) { fn(r.begin(), r.end()); });
    });
}

}  // namespace fsw
