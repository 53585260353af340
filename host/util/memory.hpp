// What the machine can still give: available memory, for refusing absurd requests before
// allocating.
#pragma once
#include <cstdint>
#include <string>

namespace fsw {

// MemAvailable from /proc/meminfo in bytes (UINT64_MAX when it cannot be read).
uint64_t availableMemoryBytes();

// Throws InputError "<what> would need N MiB but only M MiB are available" when `bytes`
// exceeds the available memory.
void checkMemory(uint64_t bytes, const std::string& what);

}  // namespace fsw
