// clFFT plan cache and execution (see clfft_plans.hpp).
#include "spectral/clfft_plans.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define FSW_CLFFT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FSW_CLFFT_ASAN 1
#endif
#endif

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "fsw/error.hpp"
#include "opencl/cl_headers.hpp"
#include "opencl/errors.hpp"
// clFFT.h after the OpenCL headers, so CL_TARGET_OPENCL_VERSION is set.
#include <clFFT.h>

namespace fsw::spectral::ocl {

namespace {

const char* kindName(FftKind k) {
    switch (k) {
        case FftKind::Forward:
            return "forward C2C";
        case FftKind::Backward:
            return "backward C2C";
        case FftKind::R2C:
            return "R2C";
        case FftKind::C2R:
            return "C2R";
    }
    return "?";
}

std::string describe(const FftDesc& d) {
    return std::string("clFFT ") + kindName(d.kind) + " " +
           (d.precision == Precision::Float ? "float" : "double") + " dims {" +
           std::to_string(d.dims[0]) + ", " + std::to_string(d.dims[1]) + ", " +
           std::to_string(d.dims[2]) + "} axes " + std::to_string(d.axes);
}

void checkFft(clfftStatus st, const char* call, const FftDesc& d, const std::string& device) {
    if (st != CLFFT_SUCCESS)
        throw Error(std::string(call) + " failed: " + clfftStatusName(st) + " (" +
                    std::to_string(int(st)) + ") on device '" + device + "' for " + describe(d));
}

struct Plan {
    clfftPlanHandle handle = 0;
    clfftDirection direction = CLFFT_FORWARD;
};

using Key = std::tuple<cl_context, int, int, int64_t, int64_t, int64_t, unsigned>;

struct Cache {
    std::mutex mutex;
    std::map<Key, Plan> plans;
    bool tornDown = false;  // set at exit, by teardownAtExit()
};

// Never destroyed (it is still needed by teardownAtExit, and by any late caller).
Cache& cache() {
    static Cache* c = new Cache;
    return *c;
}

// Destroys every cached plan, then tears clFFT down: run once, as an exit handler.
//
// Why this order is safe. exit() runs atexit handlers and the destructors of static objects
// in the reverse order of their registration. This handler is registered in setupOnce(),
// right after clfftSetup() returned, so it runs before the destructor of everything that
// existed by then:
// - clFFT's singleton FFTRepo (a function-local static constructed by clfftSetup): it
//   would print "Program terminating, but clFFT resources not freed" if its kernel and
//   program maps were still full; clfftTeardown empties them;
// - the OpenCL driver's own static objects and exit handlers (PoCL, its LLVM, the ICD
//   loader): clfftExecute needs a DeviceContext, so the platform was enumerated and the
//   context created before the first clfftSetup. Shared-library destructors (.fini_array)
//   run even later, after every exit handler.
// The DeviceContexts of opencl/runtime.hpp are never destroyed, so each plan's cl_context is
// still valid when clfftDestroyPlan releases it. No fsw call may use clFFT after this (nor
// from another thread while it runs): clfftExecute then throws.
void teardownAtExit() noexcept {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.tornDown) return;
    for (auto& entry : c.plans) clfftDestroyPlan(&entry.second.handle);
    c.plans.clear();
    c.tornDown = true;
    clfftTeardown();
}

// Debian's clFFT 2.12 deletes a plan's action through a base pointer without a virtual
// destructor (clMathLibraries/clFFT pull request #219, unmerged), so every plan destruction
// (clfftDestroyPlan, or clfftTeardown for the plans left) is a new-delete-type-mismatch, which
// AddressSanitizer reports and aborts on. In an ASan build the teardown therefore runs only
// when ASAN_OPTIONS holds new_delete_type_mismatch=0; otherwise it is skipped (clFFT prints
// its exit warning; scripts/lsan.supp covers clFFT's leaks).
bool teardownWanted() {
#ifdef FSW_CLFFT_ASAN
    const char* opts = std::getenv("ASAN_OPTIONS");
    return opts && std::strstr(opts, "new_delete_type_mismatch=0");
#else
    return true;
#endif
}

void setupOnce() {
    static std::once_flag once;
    static clfftStatus status = CLFFT_SUCCESS;
    std::call_once(once, [] {
        clfftSetupData data;
        status = clfftInitSetupData(&data);
        if (status == CLFFT_SUCCESS) status = clfftSetup(&data);
        // After clfftSetup (see teardownAtExit). Should registration fail, clFFT is simply
        // not torn down (its exit warning, as before).
        if (status == CLFFT_SUCCESS && teardownWanted()) std::atexit(teardownAtExit);
    });
    if (status != CLFFT_SUCCESS)
        throw Error("clfftSetup failed: " + clfftStatusName(status) + " (" +
                    std::to_string(int(status)) + ")");
}

int transformRank(const FftDesc& d) {
    switch (d.axes) {
        case 1:
        case 4:
            return 1;
        case 3:
            return 2;
        case 7:
            return 3;
        default:
            return 0;
    }
}

// The transformed axes, in clFFT's order (fastest first).
std::vector<int> transformedAxes(const FftDesc& d) {
    if (d.axes == 4) return {2};
    std::vector<int> axes;
    for (int a = 0; a < transformRank(d); ++a) axes.push_back(a);
    return axes;
}

void validate(const FftDesc& d, const opencl::DeviceContext& ctx) {
    const int rank = transformRank(d);
    if (rank == 0)
        throw Error(describe(d) +
                    ": only axes 1 (1D), 3 (2D), 7 (3D) or 4 (C2C lines along axis 2) are "
                    "supported");
    if (d.axes == 4 && (d.kind == FftKind::R2C || d.kind == FftKind::C2R))
        throw Error(describe(d) + ": R2C and C2R must transform axis 0");
    if (d.inPlace) throw Error(describe(d) + ": only out-of-place transforms are supported");
    for (int a = 0; a < 3; ++a)
        if (d.dims[a] < 1) throw Error(describe(d) + ": lengths must be >= 1");
    for (int a : transformedAxes(d))
        if (!clfftSupportsLength(d.dims[a]))
            throw Error(describe(d) + ": clFFT does not implement length " +
                        std::to_string(d.dims[a]) + " (axis " + std::to_string(a) +
                        "): only lengths whose prime factors are 2, 3, 5, 7, 11, 13 "
                        "(CLFFT_NOTIMPLEMENTED)");
    if (d.precision == Precision::Double && !ctx.info().fp64)
        throw Error(describe(d) + ": device '" + ctx.name() + "' has no fp64");
}

Plan makePlan(opencl::DeviceContext& ctx, const FftDesc& d) {
    const int rank = transformRank(d);
    const std::string& dev = ctx.name();
    size_t lengths[3] = {size_t(d.dims[0]), size_t(d.dims[1]), size_t(d.dims[2])};
    size_t batch = 1;
    for (int a = rank; a < 3; ++a) batch *= lengths[a];
    const bool real = d.kind == FftKind::R2C || d.kind == FftKind::C2R;
    // Strides in elements of each side; the complex side of R2C/C2R has dims[0]/2+1 on axis 0.
    const size_t realLen0 = lengths[0], cplxLen0 = real ? lengths[0] / 2 + 1 : lengths[0];
    size_t realStrides[3] = {1, realLen0, realLen0 * lengths[1]};
    size_t cplxStrides[3] = {1, cplxLen0, cplxLen0 * lengths[1]};
    size_t realDist = 1, cplxDist = 1;
    for (int a = 0; a < rank; ++a) {
        realDist *= a == 0 ? realLen0 : lengths[a];
        cplxDist *= a == 0 ? cplxLen0 : lengths[a];
    }
    if (d.axes == 4) {
        // C2C lines along axis 2: one length-dims[2] transform of stride dims[0] dims[1] per
        // (i0, i1), consecutive lines one element apart.
        const size_t plane = lengths[0] * lengths[1];
        lengths[0] = size_t(d.dims[2]);
        batch = plane;
        cplxStrides[0] = plane;
        cplxDist = 1;
    }

    Plan p;
    const clfftDim dim = rank == 1 ? CLFFT_1D : rank == 2 ? CLFFT_2D : CLFFT_3D;
    checkFft(clfftCreateDefaultPlan(&p.handle, ctx.context()(), dim, lengths),
             "clfftCreateDefaultPlan", d, dev);
    try {
        checkFft(clfftSetPlanPrecision(
                     p.handle, d.precision == Precision::Float ? CLFFT_SINGLE : CLFFT_DOUBLE),
                 "clfftSetPlanPrecision", d, dev);
        checkFft(clfftSetResultLocation(p.handle, CLFFT_OUTOFPLACE), "clfftSetResultLocation", d,
                 dev);
        checkFft(clfftSetPlanBatchSize(p.handle, batch), "clfftSetPlanBatchSize", d, dev);
        // Unnormalized in both directions, as FFTW.
        checkFft(clfftSetPlanScale(p.handle, CLFFT_FORWARD, 1.0f), "clfftSetPlanScale", d, dev);
        checkFft(clfftSetPlanScale(p.handle, CLFFT_BACKWARD, 1.0f), "clfftSetPlanScale", d, dev);
        clfftLayout in = CLFFT_COMPLEX_INTERLEAVED, out = CLFFT_COMPLEX_INTERLEAVED;
        size_t *inStrides = cplxStrides, *outStrides = cplxStrides;
        size_t inDist = cplxDist, outDist = cplxDist;
        p.direction =
            d.kind == FftKind::Forward || d.kind == FftKind::R2C ? CLFFT_FORWARD : CLFFT_BACKWARD;
        if (d.kind == FftKind::R2C) {
            in = CLFFT_REAL;
            out = CLFFT_HERMITIAN_INTERLEAVED;
            inStrides = realStrides;
            inDist = realDist;
        } else if (d.kind == FftKind::C2R) {
            in = CLFFT_HERMITIAN_INTERLEAVED;
            out = CLFFT_REAL;
            outStrides = realStrides;
            outDist = realDist;
        }
        checkFft(clfftSetLayout(p.handle, in, out), "clfftSetLayout", d, dev);
        checkFft(clfftSetPlanInStride(p.handle, dim, inStrides), "clfftSetPlanInStride", d, dev);
        checkFft(clfftSetPlanOutStride(p.handle, dim, outStrides), "clfftSetPlanOutStride", d, dev);
        checkFft(clfftSetPlanDistance(p.handle, inDist, outDist), "clfftSetPlanDistance", d, dev);
        cl_command_queue q = ctx.queue()();
        checkFft(clfftBakePlan(p.handle, 1, &q, nullptr, nullptr), "clfftBakePlan", d, dev);
    } catch (...) {
        clfftDestroyPlan(&p.handle);
        throw;
    }
    return p;
}

}  // namespace

bool clfftSupportsLength(int64_t n) {
    if (n < 1) return false;
    for (int64_t p : {2, 3, 5, 7, 11, 13})
        while (n % p == 0) n /= p;
    return n == 1;
}

std::string clfftStatusName(int status) {
    switch (status) {
        case CLFFT_BUGCHECK:
            return "CLFFT_BUGCHECK";
        case CLFFT_NOTIMPLEMENTED:
            return "CLFFT_NOTIMPLEMENTED";
        case CLFFT_TRANSPOSED_NOTIMPLEMENTED:
            return "CLFFT_TRANSPOSED_NOTIMPLEMENTED";
        case CLFFT_FILE_NOT_FOUND:
            return "CLFFT_FILE_NOT_FOUND";
        case CLFFT_FILE_CREATE_FAILURE:
            return "CLFFT_FILE_CREATE_FAILURE";
        case CLFFT_VERSION_MISMATCH:
            return "CLFFT_VERSION_MISMATCH";
        case CLFFT_INVALID_PLAN:
            return "CLFFT_INVALID_PLAN";
        case CLFFT_DEVICE_NO_DOUBLE:
            return "CLFFT_DEVICE_NO_DOUBLE";
        case CLFFT_DEVICE_MISMATCH:
            return "CLFFT_DEVICE_MISMATCH";
        default:
            return opencl::clErrorName(status);
    }
}

void clfftExecute(opencl::DeviceContext& ctx, const FftDesc& desc, const cl::Buffer& in,
                  const cl::Buffer& out) {
    validate(desc, ctx);
    setupOnce();
    FftDesc d = desc;
    d.threads = 1;
    d.rigor = PlanRigor::Estimate;
    const Key key{ctx.context()(), int(d.kind), int(d.precision), d.dims[0], d.dims[1],
                  d.dims[2],       d.axes};
    // The lock is held through the enqueue: a plan (its kernels' arguments, its temporary
    // buffer) is one object that two renderers on two threads may share, and clFFT does not
    // guard it. The device's one in-order queue then runs the transforms in enqueue order.
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.tornDown) throw Error(describe(d) + ": clFFT was torn down (the process is exiting)");
    auto it = c.plans.find(key);
    if (it == c.plans.end()) it = c.plans.emplace(key, makePlan(ctx, d)).first;
    const Plan plan = it->second;
    cl_command_queue q = ctx.queue()();
    cl_mem inMem = in(), outMem = out();
    checkFft(clfftEnqueueTransform(plan.handle, plan.direction, 1, &q, 0, nullptr, nullptr, &inMem,
                                   &outMem, nullptr),
             "clfftEnqueueTransform", d, ctx.name());
}

void clfftTransform(int device, const FftDesc& desc, const void* in, void* out) {
    opencl::DeviceContext& ctx = opencl::deviceContext(device);
    validate(desc, ctx);
    const std::size_t real = desc.precision == Precision::Float ? sizeof(float) : sizeof(double);
    const std::size_t inBytes =
        std::size_t(desc.inputElements()) * real * (desc.realInput() ? 1 : 2);
    const std::size_t outBytes =
        std::size_t(desc.outputElements()) * real * (desc.realOutput() ? 1 : 2);
    const cl::Buffer bin = ctx.buffer(inBytes), bout = ctx.buffer(outBytes);
    ctx.write(bin, inBytes, in);
    clfftExecute(ctx, desc, bin, bout);
    ctx.read(bout, outBytes, out);
    ctx.finish();
}

std::string clfftVersion() {
    cl_uint major = 0, minor = 0, patch = 0;
    if (clfftGetVersion(&major, &minor, &patch) != CLFFT_SUCCESS) return "unknown";
    return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

std::size_t clfftPlanCacheSize() {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    return c.plans.size();
}

}  // namespace fsw::spectral::ocl
