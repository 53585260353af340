// The public face of fsw (include/fsw/): VolumeView over caller memory in any stride order,
// the Renderer interface and makeRenderer for every method, option checks in the library's
// terms, progress and cancellation, the thread rule, the version.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fsw/fsw.hpp"

using namespace fsw;

namespace {

// The test volume: band-limited and smooth, of three different sizes (an axis mixed up in a
// stride walk changes the image).
constexpr int kX = 20, kY = 17, kZ = 23;
constexpr int kN = 20;  // the period of the samples
const Dims kDims{kX, kY, kZ};

// Voxel (x, y, z) of the test volume, a few low frequencies in [0, 200].
float sample(int x, int y, int z) {
    const double t = 2 * M_PI / kN;
    return float(100 + 40 * std::sin(t * x) * std::cos(2 * t * y) + 50 * std::cos(t * z + 0.3) +
                 10 * std::sin(t * (x + y + z)));
}

// The same volume dense, x fastest (a C-order array a[z][y][x]).
std::vector<float> cOrder() {
    std::vector<float> v(std::size_t(kX) * kY * kZ);
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) v[std::size_t((z * kY + y) * kX + x)] = sample(x, y, z);
    return v;
}

// x slowest, z fastest, with a gap of `pad` elements after every z run: a Fortran-order
// a(z, y, x) cut out of a larger array.
std::vector<float> xSlowest(int pad, Strides& strides) {
    const int64_t rz = kZ + pad;
    strides = {rz * kY, rz, 1};
    std::vector<float> v(std::size_t(rz * kY * kX), std::nanf(""));  // the gaps are never read
    for (int x = 0; x < kX; ++x)
        for (int y = 0; y < kY; ++y)
            for (int z = 0; z < kZ; ++z)
                v[std::size_t(x * strides[0] + y * rz + z)] = sample(x, y, z);
    return v;
}

bool sameImage(const Image& a, const Image& b) {
    return a.width() == b.width() && a.height() == b.height() && a.pixels() == b.pixels();
}

double alphaSum(const Image& img) {
    double s = 0;
    for (std::size_t i = 3; i < img.pixels().size(); i += 4) s += img.pixels()[i];
    return s;
}

View smallView(double az = 30, double el = 20) {
    View v;
    v.azimuth = az;
    v.elevation = el;
    v.width = v.height = 64;
    return v;
}

RenderOptions optionsFor(Method m) {
    RenderOptions o;
    o.method = m;
    o.threads = 2;
    return o;
}

const Method kMethods[] = {Method::Fourier, Method::Classic, Method::Preintegrated,
                           Method::Spatial};

TransferFunction rampTF() {
    return TransferFunction({{0.0, 1, 1, 1, 0}, {0.4, 1, 0.6, 0.3, 0.02}, {1.0, 1, 1, 1, 0.3}});
}

}  // namespace

TEST(VolumeView, StridedAndFortranOrderRenderBitForBitAsTheCOrderCopy) {
    const std::vector<float> c = cOrder();
    Strides s;
    const std::vector<float> f = xSlowest(3, s);
    const VolumeView dense(c.data(), ScalarType::Float32, kDims);
    const VolumeView strided(f.data(), ScalarType::Float32, kDims, s);
    EXPECT_TRUE(dense.dense());
    EXPECT_FALSE(strided.dense());
    EXPECT_EQ(strided.range().lo, dense.range().lo);
    EXPECT_EQ(strided.range().hi, dense.range().hi);
    for (Method m : kMethods) {
        for (bool shade : {false, true}) {
            RenderOptions o = optionsFor(m);
            o.shading.enabled = shade;
            const Image a = makeRenderer(dense, o)->render(rampTF(), smallView());
            const Image b = makeRenderer(strided, o)->render(rampTF(), smallView());
            EXPECT_GT(alphaSum(a), 10.0) << "an empty image proves nothing";
            EXPECT_TRUE(sameImage(a, b)) << "method " << int(m) << " shading " << shade;
        }
    }
}

TEST(VolumeView, IntegerTypesThroughStridesMatchAVolume) {
    // uint16 in x-slowest order against a Volume holding the same samples.
    Volume vol(kDims, ScalarType::UInt16);
    std::vector<uint16_t> buf(std::size_t(kX) * kY * kZ);
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) {
                const uint16_t v = uint16_t(std::lround(sample(x, y, z) * 100));
                vol.setValueAt(vol.index(x, y, z), v);
                buf[std::size_t((x * kY + y) * kZ + z)] = v;
            }
    const VolumeView view(buf.data(), ScalarType::UInt16, kDims, Strides{kY * kZ, kZ, 1});
    const RenderOptions o = optionsFor(Method::Classic);
    EXPECT_TRUE(sameImage(makeRenderer(vol, o)->render(rampTF(), smallView()),
                          makeRenderer(view, o)->render(rampTF(), smallView())));
}

TEST(VolumeView, DoesNotCopyAndInvalidateReadsTheDataAgain) {
    std::vector<float> data = cOrder();
    const VolumeView view(data.data(), ScalarType::Float32, kDims, denseStrides(kDims), {1, 1, 1},
                          ValueRange{0, 200});
    for (Method m : kMethods) {
        const RenderOptions o = optionsFor(m);
        std::vector<float> keep = data;
        std::unique_ptr<Renderer> before = makeRenderer(view, o);
        const Image first = before->render(rampTF(), smallView());
        // Change the caller's buffer after the view was made: a renderer made now sees it.
        for (float& v : data) v = 200 - v;
        const Image changed = makeRenderer(view, o)->render(rampTF(), smallView());
        EXPECT_FALSE(sameImage(first, changed)) << "method " << int(m);
        // A renderer made before keeps its own representation until told...
        EXPECT_TRUE(sameImage(first, before->render(rampTF(), smallView()))) << int(m);
        // ...also for a view along another principal axis, whose slices it had not built yet
        // (read from its own copy, not from the caller's memory)...
        const VolumeView old(keep.data(), ScalarType::Float32, kDims, denseStrides(kDims),
                             {1, 1, 1}, ValueRange{0, 200});
        EXPECT_TRUE(sameImage(makeRenderer(old, o)->render(rampTF(), smallView(90, 10)),
                              before->render(rampTF(), smallView(90, 10))))
            << int(m);
        // ...and after invalidate() renders the new data, as a fresh renderer does.
        before->invalidate(view);
        EXPECT_TRUE(sameImage(changed, before->render(rampTF(), smallView()))) << int(m);
        EXPECT_THROW(before->invalidate(VolumeView()), InputError);
        data = keep;
    }
}

TEST(VolumeView, RangeIsComputedNaNRefusedWithThePositionAndBadArgumentsNamed) {
    std::vector<float> data = cOrder();
    const VolumeView view(data.data(), ScalarType::Float32, kDims);
    float lo = data[0], hi = data[0];
    for (float v : data) lo = std::min(lo, v), hi = std::max(hi, v);
    EXPECT_EQ(view.range().lo, lo);
    EXPECT_EQ(view.range().hi, hi);
    // Two bad voxels in different slices (so in different threads' chunks): the first in z
    // order is named.
    data[std::size_t((15 * kY + 2) * kX + 1)] = std::nanf("");
    data[std::size_t((7 * kY + 5) * kX + 3)] = std::nanf("");
    try {
        VolumeView bad(data.data(), ScalarType::Float32, kDims);
        FAIL() << "NaN accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("NaN at voxel (3, 5, 7)"), std::string::npos)
            << e.what();
    }
    // A given range skips the scan, but the renderer still refuses the NaN.
    const VolumeView given(data.data(), ScalarType::Float32, kDims, denseStrides(kDims), {1, 1, 1},
                           ValueRange{0, 200});
    try {
        makeRenderer(given, optionsFor(Method::Classic));
        FAIL() << "NaN accepted with a given range";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("NaN at voxel (3, 5, 7)"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(VolumeView(nullptr, ScalarType::UInt8, {4, 4, 4}), InputError);
    EXPECT_THROW(VolumeView(data.data(), ScalarType::Float32, {kX, 0, kZ}), InputError);
    EXPECT_THROW(VolumeView(data.data(), ScalarType::Float32, kDims, Strides{1, -kX, 1}),
                 InputError);
    EXPECT_THROW(VolumeView(data.data(), ScalarType::Float32, kDims, denseStrides(kDims), {1, 1, 1},
                            ValueRange{2, 1}),
                 InputError);
    EXPECT_THROW(VolumeView(data.data(), ScalarType::Float32, kDims, denseStrides(kDims), {1, 1, 1},
                            ValueRange{-1e308, 1e308}),
                 InputError);  // a span that overflows
    EXPECT_THROW(VolumeView(data.data(), ScalarType::Float32, {int64_t(1) << 32, 1 << 20, 1}),
                 InputError);  // dims whose dense strides would overflow
    EXPECT_THROW(VolumeView(data.data(), ScalarType::Float32, kDims,
                            Strides{1, int64_t(1) << 40, int64_t(1) << 60}),
                 InputError);  // strides that reach past any memory
}

TEST(VolumeView, AVolumeWithoutUpdateRangeStillRenders) {
    // Filled through bytes() with no updateRange(): the view computes the range.
    Volume vol(kDims, ScalarType::Float32);
    const std::vector<float> c = cOrder();
    std::memcpy(vol.bytes(), c.data(), c.size() * sizeof(float));
    EXPECT_FALSE(vol.hasRange());
    const Image img = render(vol, rampTF(), smallView(), optionsFor(Method::Classic));
    Volume ranged = vol;
    ranged.updateRange();
    EXPECT_TRUE(ranged.hasRange());
    EXPECT_GT(alphaSum(img), 10.0);
    EXPECT_TRUE(sameImage(img, render(ranged, rampTF(), smallView(), optionsFor(Method::Classic))));
    // Writing after updateRange() makes the computed range stale; a given one stays.
    ranged.bytes()[0] = 0;
    EXPECT_FALSE(ranged.hasRange());
    ranged.setRange(0, 1);
    ranged.bytes()[0] = 0;
    EXPECT_TRUE(ranged.hasRange());
}

TEST(RendererApi, DefaultMethodIsFourierAndEveryMethodReusesTheImage) {
    EXPECT_EQ(RenderOptions().method, Method::Fourier);
    const std::vector<float> c = cOrder();
    const VolumeView view(c.data(), ScalarType::Float32, kDims);
    EXPECT_EQ(makeRenderer(view)->method(), Method::Fourier);
    for (Method m : kMethods) {
        std::unique_ptr<Renderer> r = makeRenderer(view, optionsFor(m));
        Image out;
        RenderStats stats;
        r->render(rampTF(), smallView(), out, &stats);
        const float* buffer = out.pixels().data();
        const Image first = out;
        r->render(rampTF(), smallView(10, 5), out);
        r->render(rampTF(), smallView(), out, &stats);
        EXPECT_EQ(out.pixels().data(), buffer) << "method " << int(m) << ": buffer not reused";
        EXPECT_TRUE(sameImage(first, out)) << int(m);
        EXPECT_GT(stats.slices, 0);
        EXPECT_EQ(r->intermediate().width(), stats.interWidth);
        EXPECT_GT(r->estimateFrameBytes(smallView()), uint64_t(64 * 64 * 16));
    }
}

TEST(RendererApi, OptionsAreCheckedInTheLibrarysTerms) {
    const std::vector<float> c = cOrder();
    const VolumeView view(c.data(), ScalarType::Float32, kDims);
    auto message = [&](const RenderOptions& o) -> std::string {
        try {
            makeRenderer(view, o);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    RenderOptions o;
    o.fourier.step = -1;
    EXPECT_NE(message(o).find("RenderOptions::fourier.step is -1"), std::string::npos);
    o = RenderOptions();
    o.threads = 100000;
    EXPECT_NE(message(o).find("RenderOptions::threads is 100000"), std::string::npos);
    o = optionsFor(Method::Classic);
    o.fourier.zoom = 2;
    EXPECT_NE(message(o).find("fourier applies to Method::Fourier and Method::Spatial"),
              std::string::npos);
    o = optionsFor(Method::Fourier);
    o.fourier.filter = Filter::DoC0_1EF;
    EXPECT_NE(message(o).find("Method::Spatial only"), std::string::npos);
    o = optionsFor(Method::Fourier);
    o.preintegrated.tableSize = 64;  // the table is only used with classify = Preintegrated
    EXPECT_NE(message(o).find("fourier.classify = Preintegrated"), std::string::npos);
    o.fourier.classify = FourierOptions::Classify::Preintegrated;
    EXPECT_EQ(message(o), "");
    o = optionsFor(Method::Spatial);
    o.backend = Backend::OpenCL;
    EXPECT_NE(message(o).find("Method::Spatial: not yet on OpenCL"), std::string::npos);
    for (const std::string& m : {message(o), message(RenderOptions())})
        EXPECT_EQ(m.find("--"), std::string::npos) << "a CLI flag in a library error: " << m;
    // A renderer's options change, its method does not.
    std::unique_ptr<Renderer> r = makeRenderer(view, optionsFor(Method::Classic));
    RenderOptions shaded = optionsFor(Method::Classic);
    shaded.shading.enabled = true;
    r->setOptions(shaded);
    EXPECT_TRUE(r->options().shading.enabled);
    EXPECT_THROW(r->setOptions(optionsFor(Method::Fourier)), InputError);
    View bad = smallView();
    bad.azimuth = std::nan("");
    EXPECT_THROW(r->render(rampTF(), bad), InputError);
}

TEST(RendererApi, ProgressRisesToOneAndCancelStopsTheNextBatch) {
    const std::vector<float> c = cOrder();
    const VolumeView view(c.data(), ScalarType::Float32, kDims);
    for (Method m : {Method::Fourier, Method::Spatial}) {
        std::unique_ptr<Renderer> r = makeRenderer(view, optionsFor(m));
        std::vector<double> seen;
        RenderControl control;
        control.progress = [&](double f) { seen.push_back(f); };
        Image out;
        r->render(rampTF(), smallView(), out, nullptr, &control);
        ASSERT_GE(seen.size(), 3u) << "progress once per slice batch";
        EXPECT_EQ(seen.back(), 1.0);
        for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
        // Raised from the callback after the first batch: the next batch check throws.
        std::atomic<bool> cancel{false};
        int calls = 0;
        control.cancel = &cancel;
        control.progress = [&](double) {
            ++calls;
            cancel = true;
        };
        EXPECT_THROW(r->render(rampTF(), smallView(), out, nullptr, &control), Cancelled);
        EXPECT_EQ(calls, 1);
        // The renderer stays usable.
        cancel = false;
        control.progress = nullptr;
        const Image again = r->render(rampTF(), smallView(), nullptr, &control);
        EXPECT_GT(alphaSum(again), 10.0);
    }
    // Classic checks the flag when the frame starts.
    std::atomic<bool> raised{true};
    RenderControl stop;
    stop.cancel = &raised;
    EXPECT_THROW(makeRenderer(view, optionsFor(Method::Classic))
                     ->render(rampTF(), smallView(), nullptr, &stop),
                 Cancelled);
}

TEST(RendererApi, ASlowFourierFrameIsAbandonedWithinFiftyMilliseconds) {
    // 48^3 at 512^2 and zoom 8: each slice batch is a few milliseconds of a frame of seconds.
    const int n = 48;
    std::vector<float> data(std::size_t(n) * n * n);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                data[std::size_t((z * n + y) * n + x)] =
                    float(std::sin(0.3 * x) * std::cos(0.2 * y) + std::sin(0.25 * z));
    const VolumeView view(data.data(), ScalarType::Float32, {n, n, n});
    RenderOptions o = optionsFor(Method::Fourier);
    o.shading.enabled = true;
    o.fourier.zoom = 8;
    o.fourier.step = 0.25;
    std::unique_ptr<Renderer> r = makeRenderer(view, o);
    View v = smallView();
    v.width = v.height = 512;
    std::atomic<bool> cancel{false};
    std::atomic<bool> started{false};
    RenderControl control;
    control.cancel = &cancel;
    control.progress = [&](double) { started = true; };
    using Clock = std::chrono::steady_clock;
    Clock::time_point raisedAt;
    std::thread canceller([&] {
        while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        raisedAt = Clock::now();
        cancel = true;
    });
    Image out;
    bool cancelled = false;
    try {
        r->render(rampTF(), v, out, nullptr, &control);
    } catch (const Cancelled&) {
        cancelled = true;
    }
    const Clock::time_point stoppedAt = Clock::now();
    canceller.join();
    ASSERT_TRUE(cancelled) << "the frame finished before the cancel: make it slower";
    const double ms = std::chrono::duration<double, std::milli>(stoppedAt - raisedAt).count();
#if defined(FSW_TEST_SANITIZED)
    const double limit = 200;  // AddressSanitizer slows a batch several times
#else
    const double limit = 50;
#endif
    EXPECT_LT(ms, limit) << "from the raised flag to the exception";
    std::printf("cancel: stopped %.1f ms after the flag\n", ms);
}

// The thread rule: distinct renderers render at once. One thread each (RenderOptions::threads
// = 1 renders on the calling thread), so that ThreadSanitizer (scripts/test.sh --tsan) sees
// every synchronization: TBB's scheduler is not instrumented.
namespace {
RenderOptions singleThreaded(Method m) {
    RenderOptions o = optionsFor(m);
    o.threads = 1;
    return o;
}
}  // namespace

TEST(RendererApi, DistinctRenderersRenderConcurrentlyOnTheCpu) {
    const std::vector<float> c = cOrder();
    const VolumeView view(c.data(), ScalarType::Float32, kDims);
    for (Method m : kMethods) {
        std::unique_ptr<Renderer> a = makeRenderer(view, singleThreaded(m));
        std::unique_ptr<Renderer> b = makeRenderer(view, singleThreaded(m));
        const Image expectA = a->render(rampTF(), smallView(10, 10));
        const Image expectB = b->render(rampTF(), smallView(100, -30));
        Image gotA, gotB;
        std::thread ta([&] {
            for (int i = 0; i < 3; ++i) a->render(rampTF(), smallView(10, 10), gotA);
        });
        std::thread tb([&] {
            for (int i = 0; i < 3; ++i) b->render(rampTF(), smallView(100, -30), gotB);
        });
        ta.join();
        tb.join();
        EXPECT_TRUE(sameImage(expectA, gotA)) << int(m);
        EXPECT_TRUE(sameImage(expectB, gotB)) << int(m);
    }
}

TEST(RendererApiOpenCL, DistinctRenderersShareADeviceConcurrentlyAndCancel) {
    if (listOpenCLDevices().empty()) GTEST_SKIP() << "no OpenCL device in this process";
    const std::vector<float> c = cOrder();
    const VolumeView view(c.data(), ScalarType::Float32, kDims);
    for (Method m : {Method::Classic, Method::Preintegrated, Method::Fourier}) {
        RenderOptions o = singleThreaded(m);
        o.backend = Backend::OpenCL;
        std::unique_ptr<Renderer> a = makeRenderer(view, o);
        std::unique_ptr<Renderer> b = makeRenderer(view, o);
        const Image expectA = a->render(rampTF(), smallView(10, 10));
        const Image expectB = b->render(rampTF(), smallView(100, -30));
        EXPECT_GT(alphaSum(expectA), 10.0);
        Image gotA, gotB;
        std::thread ta([&] {
            for (int i = 0; i < 2; ++i) a->render(rampTF(), smallView(10, 10), gotA);
        });
        std::thread tb([&] {
            for (int i = 0; i < 2; ++i) b->render(rampTF(), smallView(100, -30), gotB);
        });
        ta.join();
        tb.join();
        EXPECT_TRUE(sameImage(expectA, gotA)) << int(m);
        EXPECT_TRUE(sameImage(expectB, gotB)) << int(m);
    }
    RenderOptions o = singleThreaded(Method::Fourier);
    o.backend = Backend::OpenCL;
    std::unique_ptr<Renderer> r = makeRenderer(view, o);
    std::atomic<bool> cancel{false};
    RenderControl control;
    control.cancel = &cancel;
    int calls = 0;
    control.progress = [&](double) {
        ++calls;
        cancel = true;
    };
    View v = smallView();
    v.width = v.height = 256;  // several batches of the device's slots
    EXPECT_THROW(r->render(rampTF(), v, nullptr, &control), Cancelled);
    EXPECT_EQ(calls, 1);
}

TEST(Version, HeaderLibraryAndProjectAgree) {
    EXPECT_STREQ(libraryVersionString(), FSW_VERSION_STRING);
    EXPECT_STREQ(FSW_VERSION_STRING, FSW_PROJECT_VERSION);
    const Version v = libraryVersion();
    EXPECT_EQ(v.major, kHeaderVersion.major);
    EXPECT_EQ(v.minor, kHeaderVersion.minor);
    EXPECT_EQ(v.patch, kHeaderVersion.patch);
}

namespace {
long statusKiB(const char* field) {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);)
        if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::strlen(field));
    return -1;
}
}  // namespace

// Issue 19 row 11: a 16384x16384 frame (the documented maximum) that cannot fit is refused
// before allocating, naming the size. The available memory is made small with RLIMIT_AS
// (ulimit -v), which availableMemoryBytes honours, for the duration of the test.
TEST(RendererApi, Issue19AFrameThatCannotFitIsRefusedNamingTheSize) {
    const std::vector<float> c = cOrder();
    const VolumeView volume(c.data(), ScalarType::Float32, kDims);
    for (Method m : kMethods) {
        RenderOptions o = optionsFor(m);
        o.threads = 1;
        std::unique_ptr<Renderer> r = makeRenderer(volume, o);
        View v = smallView();
        v.width = v.height = 16384;
        rlimit old{};
        ASSERT_EQ(getrlimit(RLIMIT_AS, &old), 0);
        const long vmKiB = statusKiB("VmSize:");
        ASSERT_GT(vmKiB, 0);
        rlimit lim = old;
        lim.rlim_cur = rlim_t(vmKiB) * 1024 + (rlim_t(1) << 30);  // 1 GiB more than in use
        if (old.rlim_cur != RLIM_INFINITY && old.rlim_cur < lim.rlim_cur)
            lim.rlim_cur = old.rlim_cur;
        const long start = statusKiB("VmRSS:");
        { std::ofstream("/proc/self/clear_refs") << "5"; }  // resets VmHWM
        const auto t0 = std::chrono::steady_clock::now();
        std::string message;
        ASSERT_EQ(setrlimit(RLIMIT_AS, &lim), 0);
        try {
            r->render(rampTF(), v);
        } catch (const InputError& e) {
            message = e.what();
        } catch (const std::exception& e) {
            message = std::string("not an InputError: ") + e.what();
        }
        setrlimit(RLIMIT_AS, &old);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const long rise = (statusKiB("VmHWM:") - start) * 1024L;
        EXPECT_NE(message.find("16384x16384"), std::string::npos) << int(m) << ": " << message;
        EXPECT_NE(message.find("MiB"), std::string::npos) << int(m) << ": " << message;
        EXPECT_LT(s, 1.0) << int(m);
        EXPECT_LT(rise, 64L << 20) << int(m);
        std::printf(
            "[ figures  ] method %d: 16384x16384 refused in %.3f s, peak RSS rise %.1f "
            "MiB: %s\n",
            int(m), s, double(rise) / (1 << 20), message.c_str());
    }
}

TEST(VolumeView, Int8Int32UInt32AndFloat64RenderAsTheFloat32OfTheSameValues) {
    // Integer values in [-100, 100] (uint32: shifted by 100, with its range shifted too).
    const std::size_t n = std::size_t(kX) * kY * kZ;
    std::vector<float> f32(n);
    std::vector<int8_t> i8(n);
    std::vector<int32_t> i32(n);
    std::vector<uint32_t> u32(n);
    std::vector<double> f64(n);
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) {
                const std::size_t i = std::size_t((z * kY + y) * kX + x);
                const long v = std::lround(sample(x, y, z)) - 100;
                f32[i] = float(v);
                i8[i] = int8_t(v);
                i32[i] = int32_t(v * 1);
                u32[i] = uint32_t(v + 100);
                f64[i] = double(v);
            }
    const VolumeView ref(f32.data(), ScalarType::Float32, kDims);
    const VolumeView views[] = {VolumeView(i8.data(), ScalarType::Int8, kDims),
                                VolumeView(i32.data(), ScalarType::Int32, kDims),
                                VolumeView(u32.data(), ScalarType::UInt32, kDims),
                                VolumeView(f64.data(), ScalarType::Float64, kDims)};
    for (const VolumeView& v : views) {
        const double shift = v.type() == ScalarType::UInt32 ? 100 : 0;
        EXPECT_EQ(v.range().lo, ref.range().lo + shift) << scalarName(v.type());
        EXPECT_EQ(v.range().hi, ref.range().hi + shift) << scalarName(v.type());
        EXPECT_EQ(v.value(3, 4, 5), ref.value(3, 4, 5) + shift);
        for (Method m : kMethods) {
            const RenderOptions o = optionsFor(m);
            const Image a = makeRenderer(ref, o)->render(rampTF(), smallView());
            EXPECT_GT(alphaSum(a), 10.0);
            EXPECT_TRUE(sameImage(a, makeRenderer(v, o)->render(rampTF(), smallView())))
                << scalarName(v.type()) << " method " << int(m);
        }
    }
    // Strided float64 (x slowest) as well.
    std::vector<double> xs(n);
    for (int x = 0; x < kX; ++x)
        for (int y = 0; y < kY; ++y)
            for (int z = 0; z < kZ; ++z)
                xs[std::size_t((x * kY + y) * kZ + z)] = f64[std::size_t((z * kY + y) * kX + x)];
    const VolumeView strided(xs.data(), ScalarType::Float64, kDims, Strides{kY * kZ, kZ, 1});
    // A computed span beyond what a double holds is refused, as a given one is.
    std::vector<double> wide = f64;
    wide[0] = -1.7e308;
    wide[1] = 1.7e308;
    EXPECT_THROW(VolumeView(wide.data(), ScalarType::Float64, kDims), InputError);
    EXPECT_TRUE(sameImage(makeRenderer(ref, optionsFor(Method::Classic))->render(rampTF(), smallView()),
                          makeRenderer(strided, optionsFor(Method::Classic))
                              ->render(rampTF(), smallView())));
}

TEST(VolumeView, NanTransparentRendersAsTheBlockFilledWithTheMinimumInEveryMethod) {
    for (ScalarType t : {ScalarType::Float32, ScalarType::Float64}) {
        std::vector<float> f = cOrder();
        // A NaN block (what a resampling tool writes outside its field of view).
        std::vector<bool> block(f.size(), false);
        for (int z = 0; z < 8; ++z)
            for (int y = 0; y < kY; ++y)
                for (int x = 10; x < kX; ++x) block[std::size_t((z * kY + y) * kX + x)] = true;
        float lo = 1e30f;
        for (std::size_t i = 0; i < f.size(); ++i)
            if (!block[i]) lo = std::min(lo, f[i]);
        std::vector<float> withNan = f, filled = f;
        int64_t count = 0;
        for (std::size_t i = 0; i < f.size(); ++i)
            if (block[i]) withNan[i] = std::nanf(""), filled[i] = lo, ++count;
        std::vector<double> withNan64(withNan.begin(), withNan.end()),
            filled64(filled.begin(), filled.end());
        const void* nanData = t == ScalarType::Float32 ? static_cast<const void*>(withNan.data())
                                                       : withNan64.data();
        const void* fillData = t == ScalarType::Float32 ? static_cast<const void*>(filled.data())
                                                        : filled64.data();
        const VolumeView nanView(nanData, t, kDims, denseStrides(kDims), {1, 1, 1}, std::nullopt,
                                 NanPolicy::Transparent);
        const VolumeView fillView(fillData, t, kDims);
        EXPECT_EQ(nanView.nanCount(), count);
        EXPECT_EQ(nanView.nanPolicy(), NanPolicy::Transparent);
        EXPECT_EQ(nanView.range().lo, fillView.range().lo);
        EXPECT_EQ(nanView.range().hi, fillView.range().hi);
        EXPECT_EQ(fillView.nanCount(), 0);
        for (Method m : kMethods) {
            for (bool shade : {false, true}) {
                RenderOptions o = optionsFor(m);
                o.shading.enabled = shade;
                const Image a = makeRenderer(fillView, o)->render(rampTF(), smallView());
                EXPECT_GT(alphaSum(a), 10.0);
                EXPECT_TRUE(sameImage(a, makeRenderer(nanView, o)->render(rampTF(), smallView())))
                    << scalarName(t) << " method " << int(m) << " shading " << shade;
            }
        }
        // With a given range the NaN voxels take its low end.
        const VolumeView given(nanData, t, kDims, denseStrides(kDims), {1, 1, 1},
                               ValueRange{40, 200}, NanPolicy::Transparent);
        std::vector<float> at40 = f;
        for (std::size_t i = 0; i < f.size(); ++i)
            if (block[i]) at40[i] = 40;
        const VolumeView at40View(at40.data(), ScalarType::Float32, kDims, denseStrides(kDims),
                                  {1, 1, 1}, ValueRange{40, 200});
        EXPECT_TRUE(sameImage(makeRenderer(at40View, optionsFor(Method::Fourier))
                                  ->render(rampTF(), smallView()),
                              makeRenderer(given, optionsFor(Method::Fourier))
                                  ->render(rampTF(), smallView())));
        // Refuse (the default) still names the voxel; Inf is refused under Transparent.
        EXPECT_THROW(VolumeView(nanData, t, kDims), InputError);
        std::vector<float> inf = withNan;
        inf[0] = std::numeric_limits<float>::infinity();
        EXPECT_THROW(VolumeView(inf.data(), ScalarType::Float32, kDims, denseStrides(kDims),
                                {1, 1, 1}, std::nullopt, NanPolicy::Transparent),
                     InputError);
    }
}
