// The OpenCL runtime layer: error names, device list, program cache, build logs in errors,
// embedded kernels. Tests that need a device skip (with a message) when the ICD loader finds
// none in this process.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "fsw/backend.hpp"
#include "fsw/error.hpp"
#include "opencl/kernels.hpp"
#include "opencl/runtime.hpp"

using namespace fsw;
namespace fs = std::filesystem;

namespace {

#define FSW_REQUIRE_OPENCL_DEVICE()       \
    if (fsw::listOpenCLDevices().empty()) \
    GTEST_SKIP() << "no OpenCL platform/device in this process (the ICD loader found none)"

const char* kScaleSource = R"(
__kernel void scale(__global float* x) { x[get_global_id(0)] *= FACTOR; }
)";

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Sets an environment variable for one scope.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old, had_ = true;
        value ? setenv(name, value, 1) : unsetenv(name);
    }
    ~ScopedEnv() { had_ ? setenv(name_, old_.c_str(), 1) : unsetenv(name_); }

  private:
    const char* name_;
    std::string old_;
    bool had_ = false;
};

}  // namespace

TEST(OpenCLErrors, NamesEveryStandardCode) {
    EXPECT_EQ(opencl::clErrorName(0), "CL_SUCCESS");
    EXPECT_EQ(opencl::clErrorName(-1), "CL_DEVICE_NOT_FOUND");
    EXPECT_EQ(opencl::clErrorName(-5), "CL_OUT_OF_RESOURCES");
    EXPECT_EQ(opencl::clErrorName(-11), "CL_BUILD_PROGRAM_FAILURE");
    EXPECT_EQ(opencl::clErrorName(-30), "CL_INVALID_VALUE");
    EXPECT_EQ(opencl::clErrorName(-54), "CL_INVALID_WORK_GROUP_SIZE");
    EXPECT_EQ(opencl::clErrorName(-61), "CL_INVALID_BUFFER_SIZE");
    EXPECT_EQ(opencl::clErrorName(-72), "CL_MAX_SIZE_RESTRICTION_EXCEEDED");
    EXPECT_EQ(opencl::clErrorName(-1001), "CL_PLATFORM_NOT_FOUND_KHR");
    // Every assigned standard code (-1..-19, -30..-72) has its own CL_ name.
    std::set<std::string> seen;
    for (int c = -72; c <= -1; ++c) {
        if (c <= -20 && c >= -29) continue;  // unassigned in the standard
        const std::string n = opencl::clErrorName(c);
        EXPECT_EQ(n.rfind("CL_", 0), 0u) << c;
        EXPECT_EQ(n.find("UNKNOWN"), std::string::npos) << c;
        EXPECT_TRUE(seen.insert(n).second) << "duplicate name " << n;
    }
    EXPECT_EQ(opencl::clErrorName(-25), "CL_UNKNOWN_ERROR(-25)");
    EXPECT_EQ(opencl::clErrorName(12345), "CL_UNKNOWN_ERROR(12345)");
    EXPECT_EQ(opencl::clErrorMessage("clCreateBuffer", -61, "dev", "64 bytes"),
              "clCreateBuffer failed: CL_INVALID_BUFFER_SIZE (-61) on device 'dev': 64 bytes");
    try {
        opencl::checkCl(CL_OUT_OF_HOST_MEMORY, "clFinish", "my-gpu");
        FAIL() << "checkCl did not throw";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "clFinish failed: CL_OUT_OF_HOST_MEMORY (-6) on device 'my-gpu'");
    }
}

TEST(OpenCLBackend, ParsesNamesAndEnvironment) {
    EXPECT_EQ(parseBackend("cpu"), Backend::Cpu);
    EXPECT_EQ(parseBackend("opencl"), Backend::OpenCL);
    EXPECT_THROW(parseBackend("cuda"), InputError);
    {
        ScopedEnv e("FSW_BACKEND", nullptr);
        EXPECT_EQ(backendFromEnv(), Backend::Cpu);
    }
    {
        ScopedEnv e("FSW_BACKEND", "opencl");
        EXPECT_EQ(backendFromEnv(), Backend::OpenCL);
    }
    {
        ScopedEnv e("FSW_BACKEND", "gpu");
        try {
            backendFromEnv();
            FAIL() << "no InputError";
        } catch (const InputError& err) {
            EXPECT_NE(std::string(err.what()).find("FSW_BACKEND"), std::string::npos);
        }
    }
}

TEST(OpenCLKernels, EmbeddedSourceEqualsTheFile) {
    const fs::path file = fs::path(FSW_KERNELS_DIR) / "classic.cl";
    ASSERT_TRUE(fs::exists(file)) << file;
    const std::string& src = opencl::kernelSource("classic");
    EXPECT_FALSE(src.empty());
    EXPECT_EQ(src, readFile(file));
    const auto names = opencl::kernelNames();
    EXPECT_NE(std::find(names.begin(), names.end(), "classic"), names.end());
    EXPECT_THROW(opencl::kernelSource("no-such-kernel"), Error);
}

TEST(OpenCLRuntime, ListsDevicesWithSaneInfo) {
    FSW_REQUIRE_OPENCL_DEVICE();
    const auto devs = listOpenCLDevices();
    for (std::size_t i = 0; i < devs.size(); ++i) {
        EXPECT_EQ(devs[i].index, int(i));
        EXPECT_FALSE(devs[i].name.empty());
        EXPECT_FALSE(devs[i].platform.empty());
        EXPECT_EQ(devs[i].version.rfind("OpenCL", 0), 0u) << devs[i].version;
        EXPECT_GT(devs[i].computeUnits, 0);
        EXPECT_GT(devs[i].globalMemBytes, 0u);
    }
    EXPECT_EQ(listOpenCLDevices().size(), devs.size());  // enumerated once, stable
}

TEST(OpenCLRuntime, ResolvesDeviceIndexFromArgumentAndEnvironment) {
    FSW_REQUIRE_OPENCL_DEVICE();
    const int n = int(listOpenCLDevices().size());
    {
        ScopedEnv e("FSW_DEVICE", nullptr);
        EXPECT_EQ(resolveOpenCLDevice(-1), 0);
        EXPECT_EQ(resolveOpenCLDevice(n - 1), n - 1);
    }
    {
        ScopedEnv e("FSW_DEVICE", std::to_string(n - 1).c_str());
        EXPECT_EQ(resolveOpenCLDevice(-1), n - 1);
        EXPECT_EQ(resolveOpenCLDevice(0), 0);  // an explicit index wins
    }
    {
        ScopedEnv e("FSW_DEVICE", "abc");
        EXPECT_THROW(resolveOpenCLDevice(-1), InputError);
    }
    try {
        resolveOpenCLDevice(n + 3);
        FAIL() << "no InputError";
    } catch (const InputError& err) {
        const std::string m = err.what();
        EXPECT_NE(m.find(std::to_string(n + 3)), std::string::npos) << m;
        EXPECT_NE(m.find(listOpenCLDevices()[0].name), std::string::npos) << m;
    }
}

TEST(OpenCLRuntime, ProgramCacheKeysOnDefinesAndSource) {
    FSW_REQUIRE_OPENCL_DEVICE();
    opencl::DeviceContext& ctx = opencl::deviceContext(0);
    EXPECT_EQ(&ctx, &opencl::deviceContext(0));  // one context per device and process
    opencl::BuildOptions two, three;
    two.define("FACTOR", "2.0f");
    three.define("FACTOR", "3.0f");
    EXPECT_EQ(two.str(), "-D FACTOR=2.0f");
    const int before = ctx.programBuilds();
    const cl::Program a = ctx.program("scale", kScaleSource, two);
    const cl::Program b = ctx.program("scale", kScaleSource, two);
    EXPECT_EQ(a(), b()) << "same key must give the same program";
    EXPECT_EQ(ctx.programBuilds(), before + 1);
    const cl::Program c = ctx.program("scale", kScaleSource, three);
    EXPECT_NE(a(), c()) << "different defines must give a different program";
    const cl::Program d = ctx.program("scale", std::string(kScaleSource) + "\n", two);
    EXPECT_NE(a(), d()) << "different source must give a different program";
    EXPECT_EQ(ctx.programBuilds(), before + 3);

    // The defines reach the compiler.
    for (const auto& [prog, factor] : {std::pair{a, 2.0f}, std::pair{c, 3.0f}}) {
        cl::Kernel k = ctx.kernel(prog, "scale");
        std::vector<float> x{1, 2, 3, 4, 5, 6, 7, 8};
        cl::Buffer buf = ctx.buffer(x.size() * sizeof(float));
        ctx.write(buf, x.size() * sizeof(float), x.data());
        ctx.setArgs(k, "scale", buf);
        ctx.check(ctx.queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(x.size()),
                                                   cl::NDRange(x.size())),
                  "clEnqueueNDRangeKernel");
        std::vector<float> y(x.size());
        ctx.read(buf, y.size() * sizeof(float), y.data());
        for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(y[i], x[i] * factor);
    }
    EXPECT_THROW(ctx.kernel(a, "no_such_kernel"), Error);
}

TEST(OpenCLRuntime, BuildErrorCarriesCallErrorNameDeviceAndLog) {
    FSW_REQUIRE_OPENCL_DEVICE();
    opencl::DeviceContext& ctx = opencl::deviceContext(0);
    const std::string broken =
        "__kernel void broken(__global float* x) { x[0] = fsw_undeclared_symbol; }\n";
    try {
        ctx.program("broken.cl", broken, opencl::BuildOptions().define("SOME_DEFINE", 7));
        FAIL() << "a broken kernel built";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("clBuildProgram"), std::string::npos) << m;
        EXPECT_NE(m.find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << m;
        EXPECT_NE(m.find(ctx.name()), std::string::npos) << m;
        EXPECT_NE(m.find("broken.cl"), std::string::npos) << m;
        EXPECT_NE(m.find("-D SOME_DEFINE=7"), std::string::npos) << m;
        // The compiler's own message, naming the offending identifier.
        EXPECT_NE(m.find("build log:"), std::string::npos) << m;
        EXPECT_NE(m.find("fsw_undeclared_symbol"), std::string::npos) << m;
    }
    // A failed build is not cached: it fails again (and does not return a stale program).
    EXPECT_THROW(ctx.program("broken.cl", broken, opencl::BuildOptions().define("SOME_DEFINE", 7)),
                 Error);
    EXPECT_THROW(opencl::BuildOptions().define("BAD NAME", 1).str(), Error);
}
