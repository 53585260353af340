// What the fuzz harnesses share: a per-process scratch folder for the files a reader is given
// (the readers take paths), writing bytes there, and the expected outcome of bad input.
//
// Every harness calls its target and catches fsw::InputError (bad input, the documented
// outcome) and fsw::Error; any other exception escapes to libFuzzer, which reports it as a
// crash, as it reports sanitizer errors, leaks, timeouts and out-of-memory.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "fsw/error.hpp"

namespace fsw::fuzz {


// /dev/shm/fsw-fuzz-<pid> (or under the temporary folder where /dev/shm is missing), made on
// first use and removed at exit.
inline const std::string& scratchDir() {
    static const std::string dir = [] {
        namespace fs = std::filesystem;
        std::error_code ec;
        const fs::path base =
            fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
        const fs::path d = base / ("fsw-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(d);
        static const std::string removeAtExit = d.string();
        std::atexit([] {
            std::error_code e;
            std::filesystem::remove_all(removeAtExit, e);
        });
        return d.string();
    }();
    return dir;
}

// The path of `name` in the scratch folder.
inline std::string scratchPath(const std::string& name) {
    return scratchDir() + "/" + name;
}

// Writes the bytes to `name` in the scratch folder (truncating it) and returns its path.
inline std::string writeScratch(const std::string& name, const void* data, std::size_t n) {
    const std::string path = scratchPath(name);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (n && std::fwrite(data, 1, n, f) != n) std::abort();
    std::fclose(f);
    return path;
}

// Removes `name` from the scratch folder (a file left by the previous input).
inline void removeScratch(const std::string& name) {
    std::error_code ec;
    std::filesystem::remove(scratchPath(name), ec);
}

// Runs fn; bad input (fsw::InputError) and fsw's other errors are the expected outcomes.
template <typename Fn>
void expectFswErrorsOnly(Fn&& fn) {
    try {
        fn();
    } catch (const fsw::InputError&) {
    } catch (const fsw::Error&) {
    }
}

// The input split at its first NUL byte: the part before (a text header) and after it (the
// data file's bytes); without a NUL all of it is the header and the data is empty.
struct Split {
    const uint8_t* head;
    std::size_t headSize;
    const uint8_t* tail;
    std::size_t tailSize;
};
inline Split splitAtNul(const uint8_t* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i)
        if (data[i] == 0) return {data, i, data + i + 1, size - i - 1};
    return {data, size, data + size, 0};
}

}  // namespace fsw::fuzz
