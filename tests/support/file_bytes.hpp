// Test files from bytes: writing them, and gzip/zlib streams of them (the readers' own
// compressors, host/io/io_util.hpp).
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "io/io_util.hpp"

namespace fsw::test {

inline void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    ASSERT_TRUE(f.good()) << path;
}

inline std::string gzip(const std::string& s) {
    const std::vector<uint8_t> z = io::gzipCompress(s.data(), s.size());
    return std::string(z.begin(), z.end());
}

inline std::string zlib(const std::string& s) {
    const std::vector<uint8_t> z = io::zlibCompress(s.data(), s.size());
    return std::string(z.begin(), z.end());
}

}  // namespace fsw::test
