// Temporary folders for tests that write files: a fresh folder per test, removed afterwards
// (TempDirTest), or one per process and name (tempDir).
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>

namespace fsw::test {

// `prefix` + the process id + `name`, created.
inline std::filesystem::path tempDir(const std::string& prefix, const std::string& name = "") {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()) + name);
    std::filesystem::create_directories(d);
    return d;
}

// A fresh folder per test (the prefix, the process id, a counter and the test's name: unique
// across tests, processes and repeats), removed afterwards.
class TempDirTest : public ::testing::Test {
  protected:
    explicit TempDirTest(std::string prefix) : prefix_(std::move(prefix)) {}
    void SetUp() override {
        static std::atomic<int> counter{0};
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = tempDir(prefix_, "_" + std::to_string(counter++) + "_" + info->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    // `name` inside the folder.
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    // Writes `text` to `name` inside the folder; returns its path.
    std::string write(const std::string& name, const std::string& text) const {
        const std::string p = path(name);
        std::ofstream(p) << text;
        return p;
    }
    // The number of entries in the folder.
    std::size_t fileCount() const {
        std::size_t n = 0;
        for (auto it = std::filesystem::directory_iterator(dir_);
             it != std::filesystem::directory_iterator(); ++it)
            ++n;
        return n;
    }

    std::filesystem::path dir_;

  private:
    std::string prefix_;
};

}  // namespace fsw::test
