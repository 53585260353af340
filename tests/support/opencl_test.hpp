// The fixture of the tests that need an OpenCL device: they skip, with a message, where the
// ICD loader finds none in this process.
#pragma once
#include <gtest/gtest.h>

#include "fsw/backend.hpp"

namespace fsw::test {

class OpenCLBackendTest : public ::testing::Test {
  protected:
    void SetUp() override {
        if (listOpenCLDevices().empty())
            GTEST_SKIP() << "no OpenCL platform/device in this process (the ICD loader found none)";
    }
};

}  // namespace fsw::test
