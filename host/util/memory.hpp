// What the machine can still give: available memory, for refusing absurd requests before
// allocating.
#pragma once
#include <cstdint>
#include <string>

namespace fsw {

// Bytes this process can still allocate: the least of MemAvailable (/proc/meminfo), the
// cgroup v2 limit less its use, and RLIMIT_AS (ulimit -v) less the address space in use
// (UINT64_MAX when none can be read).
uint64_t availableMemoryBytes();

// Throws InputError "<what> would need N MiB but only M MiB are available" when `bytes`
// exceeds the available memory.
void checkMemory(uint64_t bytes, const std::string& what);

}  // namespace fsw
