// Available memory from /proc/meminfo.
#include "util/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "fsw/error.hpp"

namespace fsw {

namespace {

uint64_t meminfoAvailable() {
    std::ifstream f("/proc/meminfo");
    std::string key;
    uint64_t value = 0;
    std::string unit;
    while (f >> key >> value >> unit) {
        if (key == "MemAvailable:") return value * 1024;
    }
    return std::numeric_limits<uint64_t>::max();
}

// cgroup v2: memory.max - memory.current of this process's group (a container's limit).
uint64_t cgroupAvailable() {
    std::ifstream maxFile("/sys/fs/cgroup/memory.max"), curFile("/sys/fs/cgroup/memory.current");
    std::string maxText;
    uint64_t limit = 0, current = 0;
    if (!(maxFile >> maxText) || maxText == "max" || !(curFile >> current))
        return std::numeric_limits<uint64_t>::max();
    std::istringstream in(maxText);
    if (!(in >> limit)) return std::numeric_limits<uint64_t>::max();
    return limit > current ? limit - current : 0;
}

// RLIMIT_AS (ulimit -v) less the address space in use.
uint64_t addressSpaceAvailable() {
    rlimit r{};
    if (getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY)
        return std::numeric_limits<uint64_t>::max();
    std::ifstream f("/proc/self/statm");
    uint64_t pages = 0;
    if (!(f >> pages)) return std::numeric_limits<uint64_t>::max();
    const uint64_t used = pages * uint64_t(sysconf(_SC_PAGESIZE));
    return uint64_t(r.rlim_cur) > used ? uint64_t(r.rlim_cur) - used : 0;
}

}  // namespace

uint64_t availableMemoryBytes() {
    return std::min({meminfoAvailable(), cgroupAvailable(), addressSpaceAvailable()});
}

void checkMemory(uint64_t bytes, const std::string& what) {
    const uint64_t avail = availableMemoryBytes();
    if (bytes <= avail) return;
    std::ostringstream s;
    s << what << " would need " << bytes / (1024 * 1024) << " MiB but only "
      << avail / (1024 * 1024) << " MiB of memory are available";
    throw InputError(s.str());
}

}  // namespace fsw
