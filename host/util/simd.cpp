// CPU feature switch for the AVX2 loops.
#include "util/simd.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace fsw {

namespace {

bool cpuHasAvx2() {
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)  // as the AVX2 loops
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

std::atomic<bool>& flag() {
    static std::atomic<bool> on{[] {
        const char* env = std::getenv("FSW_SIMD");
        return cpuHasAvx2() && !(env && std::strcmp(env, "0") == 0);
    }()};
    return on;
}

}  // namespace

bool avx2Enabled() {
    return flag().load(std::memory_order_relaxed);
}

void setAvx2Enabled(bool on) {
    flag().store(on && cpuHasAvx2(), std::memory_order_relaxed);
}

}  // namespace fsw
