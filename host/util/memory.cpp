// Available memory from /proc/meminfo.
#include "util/memory.hpp"

#include <fstream>
#include <limits>
#include <sstream>

#include "fsw/error.hpp"

namespace fsw {

uint64_t availableMemoryBytes() {
    std::ifstream f("/proc/meminfo");
    std::string key;
    uint64_t value = 0;
    std::string unit;
    while (f >> key >> value >> unit) {
        if (key == "MemAvailable:") return value * 1024;
    }
    return std::numeric_limits<uint64_t>::max();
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
