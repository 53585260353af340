// parallelFor / resolveThreads: the thread cap (issue 19 row 5).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "util/parallel.hpp"

using namespace fsw;

TEST(Parallel, Issue19ResolveThreadsIsCappedAt256) {
    EXPECT_EQ(kMaxParallelThreads, 256);
    EXPECT_EQ(resolveThreads(100000), 256);
    EXPECT_EQ(resolveThreads(257), 256);
    EXPECT_EQ(resolveThreads(256), 256);
    EXPECT_EQ(resolveThreads(3), 3);
    EXPECT_GE(resolveThreads(0), 1);
    EXPECT_LE(resolveThreads(0), 256);
}

long statusKiB(const char* field) {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);)
        if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::strlen(field));
    return -1;
}

// A loop asked for 100000 threads (a 100000-slot arena: 7 GB before the cap) runs within a
// bounded rise of the peak RSS (VmHWM, reset first).
TEST(Parallel, Issue19HundredThousandThreadsStayBounded) {
    const long start = statusKiB("VmRSS:");
    { std::ofstream("/proc/self/clear_refs") << "5"; }  // resets VmHWM to the current RSS
    const auto t0 = std::chrono::steady_clock::now();
    std::atomic<int64_t> sum{0};
    parallelFor(1 << 16, 100000, 16, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) sum += i;
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long rise = (statusKiB("VmHWM:") - start) * 1024L;
    EXPECT_EQ(sum.load(), int64_t(1 << 16) * ((1 << 16) - 1) / 2);
    EXPECT_LT(rise, 512L << 20);
    std::printf("[ figures  ] 100000 threads requested: %.3f s, peak RSS rise %.1f MiB\n", s,
                double(rise) / (1 << 20));
}
