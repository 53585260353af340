// OpenCL faults: a buffer over the device's largest allocation is refused before the driver
// sees it (naming the bytes, the limit and the device), a refused frame leaves the renderer
// usable, and "auto" picks a GPU only where there is one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "fsw/backend.hpp"
#include "fsw/error.hpp"
#include "fsw/generators.hpp"
#include "fsw/renderer.hpp"
#include "opencl/runtime.hpp"

using namespace fsw;

namespace {

#define FSW_REQUIRE_OPENCL_DEVICE()       \
    if (fsw::listOpenCLDevices().empty()) \
    GTEST_SKIP() << "no OpenCL platform/device in this process (the ICD loader found none)"

class ScopedMaxAlloc {
  public:
    explicit ScopedMaxAlloc(const char* bytes) { setenv("FSW_OPENCL_MAX_ALLOC", bytes, 1); }
    ~ScopedMaxAlloc() { unsetenv("FSW_OPENCL_MAX_ALLOC"); }
};

TEST(OpenCLFaults, ABufferOverTheLargestAllocationIsRefusedBeforeAllocating) {
    FSW_REQUIRE_OPENCL_DEVICE();
    opencl::DeviceContext& ctx = opencl::deviceContext(0);
    const uint64_t limit = ctx.maxAllocBytes();
    ASSERT_GT(limit, 0u);
    EXPECT_LE(limit, ctx.info().globalMemBytes);
    try {
        ctx.buffer(std::size_t(limit) + 1);
        FAIL() << "a buffer over CL_DEVICE_MAX_MEM_ALLOC_SIZE was made";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(std::to_string(limit + 1) + " bytes"), std::string::npos) << m;
        EXPECT_NE(m.find(std::to_string(limit)), std::string::npos) << m;
        EXPECT_NE(m.find(ctx.name()), std::string::npos) << m;
        EXPECT_NE(m.find("CL_DEVICE_MAX_MEM_ALLOC_SIZE"), std::string::npos) << m;
    }
    ScopedMaxAlloc lowered("4096");
    EXPECT_EQ(ctx.maxAllocBytes(), 4096u);
    EXPECT_NO_THROW(ctx.buffer(4096));
    EXPECT_THROW(ctx.buffer(4097), InputError);
}

TEST(OpenCLFaults, ABadLimitIsNamed) {
    FSW_REQUIRE_OPENCL_DEVICE();
    ScopedMaxAlloc bad("lots");
    try {
        opencl::deviceContext(0).maxAllocBytes();
        FAIL() << "FSW_OPENCL_MAX_ALLOC=lots accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("FSW_OPENCL_MAX_ALLOC"), std::string::npos);
    }
}

// Every method on OpenCL: a frame refused for its buffers, then the same renderer renders the
// next frame as a renderer that never failed does.
TEST(OpenCLFaults, ARefusedFrameLeavesTheRendererUsable) {
    FSW_REQUIRE_OPENCL_DEVICE();
    const Volume v = MarschnerLobbField::standard(24).sample();
    const TransferFunction tf = TransferFunction::preset("iso-solid");
    View view;
    view.width = view.height = 96;
    view.azimuth = 25;
    for (Method m : {Method::Classic, Method::Preintegrated, Method::Fourier}) {
        RenderOptions o;
        o.method = m;
        o.backend = Backend::OpenCL;
        o.device = 0;
        auto r = makeRenderer(v, o);
        {
            ScopedMaxAlloc lowered("1024");  // smaller than any frame's image buffer
            EXPECT_THROW(r->render(tf, view), InputError) << int(m);
        }
        const Image after = r->render(tf, view);
        const Image fresh = makeRenderer(v, o)->render(tf, view);
        const ImageDiff d = compareImages(after, fresh);
        EXPECT_EQ(d.maxError, 0.0) << "method " << int(m);
    }
}

TEST(OpenCLFaults, AutoTakesTheFirstGpuElseTheCpu) {
    int expected = -1;
    for (const DeviceInfo& d : listOpenCLDevices())
        if (d.type == "GPU") {
            expected = d.index;
            break;
        }
    int device = -2;
    const Backend b = autoBackend(&device);
    EXPECT_EQ(device, expected);
    EXPECT_EQ(b, expected >= 0 ? Backend::OpenCL : Backend::Cpu);
}

}  // namespace
