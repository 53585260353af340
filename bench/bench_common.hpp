// Shared pieces of the fsw-bench subcommands: statistics, JSON output, peak memory.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>
#if defined(__linux__)
#include <sched.h>
#endif

namespace fsw::bench {

inline double mean(const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A smooth n^3 uint8 volume (a radial cosine), x fastest.
inline std::vector<uint8_t> smoothVolume(int64_t n) {
    std::vector<uint8_t> v(std::size_t(n * n * n));
    for (int64_t z = 0; z < n; ++z)
        for (int64_t y = 0; y < n; ++y)
            for (int64_t x = 0; x < n; ++x) {
                const double dx = double(x - n / 2), dy = double(y - n / 2), dz = double(z - n / 2);
                const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
                v[std::size_t((z * n + y) * n + x)] =
                    uint8_t(127.5 + 127.5 * std::cos(r * 12.0 / double(n)));
            }
    return v;
}

// Peak resident set size of this process in MiB (VmHWM).
inline double peakRssMb() {
    std::ifstream f("/proc/self/status");
    std::string key;
    while (f >> key) {
        if (key == "VmHWM:") {
            double kb = 0;
            f >> kb;
            return kb / 1024.0;
        }
        f.ignore(1 << 20, '\n');
    }
    return 0.0;
}

// The 1-minute load average (-1 where unknown).
inline double loadAverage() {
    double l[3] = {0, 0, 0};
    return getloadavg(l, 3) < 1 ? -1 : l[0];
}

// The CPUs this process may run on ({-1}: unknown, no pinning).
inline std::vector<int> allowedCpus() {
    std::vector<int> cpus;
#if defined(__linux__)
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0)
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &set)) cpus.push_back(c);
#endif
    if (cpus.empty()) cpus.push_back(-1);
    return cpus;
}

// Pins the calling thread to one CPU for its lifetime (cpu -1: does nothing), then restores
// the thread's CPUs.
class PinnedToCpu {
  public:
    explicit PinnedToCpu(int cpu) {
#if defined(__linux__)
        if (cpu < 0 || sched_getaffinity(0, sizeof old_, &old_) != 0) return;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        pinned_ = sched_setaffinity(0, sizeof one, &one) == 0;
#else
        (void)cpu;
#endif
    }
    ~PinnedToCpu() {
#if defined(__linux__)
        if (pinned_) sched_setaffinity(0, sizeof old_, &old_);
#endif
    }
    // Whether the thread was pinned (false for cpu -1 or where the system refused).
    bool pinned() const {
#if defined(__linux__)
        return pinned_;
#else
        return false;
#endif
    }
    PinnedToCpu(const PinnedToCpu&) = delete;
    PinnedToCpu& operator=(const PinnedToCpu&) = delete;

  private:
#if defined(__linux__)
    cpu_set_t old_;
    bool pinned_ = false;
#endif
};

inline void writeJson(const std::string& path, const nlohmann::json& j) {
    if (path.empty()) return;
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path);
    f << j.dump(2) << "\n";
    std::printf("wrote %s\n", path.c_str());
}

}  // namespace fsw::bench
