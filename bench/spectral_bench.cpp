// fsw-bench spectral: ms per call (median), GB/s or GFLOP/s of each spectral operation and
// FFT of the Fourier pipeline at its sizes, on the CPU (host/spectral, FFTW) and on OpenCL (the
// kernels of spectral_opencl.hpp, clFFT), on the inputs of spectral/problems.hpp; every timed
// result is checked against the problem's CPU reference (max_rel_err).
//
// Float data. Columns: threads (CPU: FFTW threads for FFT rows, 1 for the serial operations;
// OpenCL: the device's compute units); median_ms and min_ms over --reps calls, each waited for,
// input restored before each call and not timed; first_ms, the first call (OpenCL: with PoCL's
// kernel compile and clFFT's plan bake; FFTW plans are made before it); gb_per_s = the
// problem's bytes() (input read + output written) / median; gflop_per_s = 5 N log2 N per
// complex transform (2.5 N log2 N real) / median.
#include <algorithm>
#include <complex>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "commands.hpp"
#include "fsw/error.hpp"
#include "opencl/runtime.hpp"
#include "spectral/clfft_plans.hpp"
#include "research/spectral_problems.hpp"
#include "spectral/spectral_opencl.hpp"
#include "util/parallel.hpp"
#include "util/timer.hpp"

namespace fsw::bench {

namespace {

using namespace fsw::spectral;
using C = std::complex<float>;
using CVec = AlignedVector<C>;
using BufferPtr = std::shared_ptr<::cl::Buffer>;

// One backend's form of a case: reset() restores the input (not timed), run() makes one call
// and waits for it, result() is the output of the last run (a real output as complex, imag 0).
struct Impl {
    std::function<void()> reset = [] {};
    std::function<void()> run;
    std::function<CVec()> result;
};

struct Case {
    std::string op, dims, layout, params;
    double bytes = 0;  // per call, for memory-bound operations
    double flops = 0;  // per call, for FFTs
    double tolerance = 0;
    std::function<CVec()> reference;  // the problem's runCpu on the same input
    std::function<Impl(int threads)> cpu;
    std::function<Impl(opencl::DeviceContext&)> ocl;
};

struct Row {
    std::string backend;
    const Case* c = nullptr;
    int threads = 1, reps = 0;
    double medianMs = 0, minMs = 0, firstMs = 0, err = 0;
};

std::string dimsStr(const Dims3& n) {
    return std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" + std::to_string(n[2]);
}

const char* layoutStr(Layout l) {
    return l == Layout::Half ? "half" : "full";
}

std::string fmt(double v, const char* f) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

CVec toComplex(const AlignedVector<float>& x) {
    CVec c(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) c[i] = x[i];
    return c;
}

// ---- OpenCL helpers (blocking transfers) ----

BufferPtr deviceBuffer(opencl::DeviceContext& ctx, std::size_t bytes) {
    return std::make_shared<::cl::Buffer>(ctx.buffer(bytes));
}

template <typename V>
BufferPtr upload(opencl::DeviceContext& ctx, const V* p, std::size_t count) {
    BufferPtr b = deviceBuffer(ctx, count * sizeof(V));
    ctx.write(*b, count * sizeof(V), p);
    return b;
}

template <typename V>
CVec downloadAsComplex(opencl::DeviceContext& ctx, const ::cl::Buffer& b, std::size_t count) {
    AlignedVector<V> host(count);
    ctx.read(b, count * sizeof(V), host.data());
    if constexpr (std::is_same_v<V, C>)
        return host;
    else
        return toComplex(host);
}

void copyBuffer(opencl::DeviceContext& ctx, const ::cl::Buffer& src, const ::cl::Buffer& dst,
                std::size_t bytes) {
    ctx.check(ctx.queue().enqueueCopyBuffer(src, dst, 0, 0, bytes), "clEnqueueCopyBuffer");
    ctx.finish();
}

// ---- case builders ----

// zeroPad or crop (out of place): ZeroPadProblem / CropProblem.
template <typename P>
Case resizeCase(const P& p, bool pad) {
    auto in = std::make_shared<const Spectrum<float>>(p.makeInput(1));
    const SpectrumShape outShape = p.outputShape();
    Case c;
    c.op = P::kName;
    c.dims = dimsStr(p.shape.n);
    c.layout = layoutStr(p.shape.layout);
    c.params = "axis=" + std::to_string(p.axis) + ";m=" + std::to_string(p.m);
    c.bytes = p.bytes();
    c.tolerance = P::tolerance();
    c.reference = [p, in] { return p.runCpu(*in).data; };
    c.cpu = [p, in, outShape, pad](int) {
        auto out = std::make_shared<Spectrum<float>>(outShape);
        Impl i;
        i.run = [p, in, out, pad] {
            if (pad)
                zeroPad(in->ptr(), p.shape, p.axis, p.m, out->ptr());
            else
                crop(in->ptr(), p.shape, p.axis, p.m, out->ptr());
        };
        i.result = [out] { return out->data; };
        return i;
    };
    c.ocl = [p, in, outShape, pad](opencl::DeviceContext& ctx) {
        const std::size_t count = std::size_t(outShape.storedSize());
        BufferPtr bin = upload(ctx, in->ptr(), in->data.size());
        BufferPtr bout = deviceBuffer(ctx, count * sizeof(C));
        Impl i;
        i.run = [&ctx, p, bin, bout, pad] {
            if (pad)
                ocl::zeroPad(ctx, *bin, p.shape, p.axis, p.m, *bout);
            else
                ocl::crop(ctx, *bin, p.shape, p.axis, p.m, *bout);
            ctx.finish();
        };
        i.result = [&ctx, bout, count] { return downloadAsComplex<C>(ctx, *bout, count); };
        return i;
    };
    return c;
}

// An in-place operation on a spectrum: the input is restored before every call (not timed).
// cpuOp applies it on the host; oclOp(ctx) uploads what it needs once and returns the
// device form.
using OclOp = std::function<void(const ::cl::Buffer&)>;
Case inPlaceCase(std::shared_ptr<const Spectrum<float>> in, std::function<void(C*)> cpuOp,
                 std::function<OclOp(opencl::DeviceContext&)> oclOp) {
    Case c;
    c.dims = dimsStr(in->shape.n);
    c.layout = layoutStr(in->shape.layout);
    c.cpu = [in, cpuOp](int) {
        auto work = std::make_shared<CVec>(in->data);
        Impl i;
        i.reset = [in, work] { std::copy(in->data.begin(), in->data.end(), work->begin()); };
        i.run = [work, cpuOp] { cpuOp(work->data()); };
        i.result = [work] { return *work; };
        return i;
    };
    c.ocl = [in, oclOp](opencl::DeviceContext& ctx) {
        const std::size_t count = in->data.size();
        BufferPtr bin = upload(ctx, in->ptr(), count);
        BufferPtr work = deviceBuffer(ctx, count * sizeof(C));
        OclOp op = oclOp(ctx);
        Impl i;
        i.reset = [&ctx, bin, work, count] { copyBuffer(ctx, *bin, *work, count * sizeof(C)); };
        i.run = [&ctx, work, op] {
            op(*work);
            ctx.finish();
        };
        i.result = [&ctx, work, count] { return downloadAsComplex<C>(ctx, *work, count); };
        return i;
    };
    return c;
}

Case phaseShiftCase(const PhaseShiftProblem<float>& p) {
    auto in = std::make_shared<const Spectrum<float>>(p.makeInput(2));
    auto f = std::make_shared<const std::vector<C>>(p.factors());
    const SpectrumShape shape = p.shape;
    Case c = inPlaceCase(
        in, [shape, f](C* data) { multiplySlices(data, shape, f->data()); },
        [shape, f](opencl::DeviceContext& ctx) -> OclOp {
            BufferPtr bf = upload(ctx, f->data(), f->size());
            return [&ctx, shape, bf](const ::cl::Buffer& data) {
                ocl::multiplySlices(ctx, data, shape, *bf);
            };
        });
    c.op = std::string(p.kName) + "/multiply_slices";
    c.params = "f0=" + fmt(p.f0, "%g") + ";f1=" + fmt(p.f1, "%g");
    c.bytes = p.bytes();
    c.tolerance = p.tolerance();
    c.reference = [p, in] { return p.runCpu(*in).data; };
    return c;
}

Case derivativeCase(const DerivativeProblem<float>& p) {
    auto in = std::make_shared<const Spectrum<float>>(p.makeInput(3));
    auto f = std::make_shared<const std::vector<C>>(p.factors());
    const SpectrumShape shape = p.shape;
    const int axis = p.axis;
    Case c = inPlaceCase(
        in, [shape, axis, f](C* data) { multiplyAlongAxis(data, shape, axis, f->data()); },
        [shape, axis, f](opencl::DeviceContext& ctx) -> OclOp {
            BufferPtr bf = upload(ctx, f->data(), f->size());
            return [&ctx, shape, axis, bf](const ::cl::Buffer& data) {
                ocl::multiplyAlongAxis(ctx, data, shape, axis, *bf);
            };
        });
    c.op = std::string(p.kName) + "/multiply_along_axis";
    c.params = "axis=" + std::to_string(p.axis) + ";n_original=" + std::to_string(p.nOriginal);
    c.bytes = p.bytes();
    c.tolerance = p.tolerance();
    c.reference = [p, in] { return p.runCpu(*in).data; };
    return c;
}

Case windowCase(const WindowProblem<float>& p) {
    auto in = std::make_shared<const Spectrum<float>>(p.makeInput(4));
    auto f = std::make_shared<std::vector<std::vector<float>>>();
    for (int a = 0; a < 3; ++a) f->push_back(p.factors(a));
    const SpectrumShape shape = p.shape;
    Case c = inPlaceCase(
        in,
        [shape, f](C* data) {
            for (int a = 0; a < 3; ++a) multiplyAlongAxis(data, shape, a, (*f)[a].data());
        },
        [shape, f](opencl::DeviceContext& ctx) -> OclOp {
            std::vector<BufferPtr> bf;
            for (int a = 0; a < 3; ++a) bf.push_back(upload(ctx, (*f)[a].data(), (*f)[a].size()));
            return [&ctx, shape, bf](const ::cl::Buffer& data) {
                for (int a = 0; a < 3; ++a) ocl::multiplyRealAlongAxis(ctx, data, shape, a, *bf[a]);
            };
        });
    c.op = std::string(p.kName) + "/multiply_real_along_axis";
    c.params = "hann;axes=all";
    c.bytes = p.bytes();
    c.tolerance = p.tolerance();
    c.reference = [p, in] { return p.runCpu(*in).data; };
    return c;
}

Case hermitianCase(const HermitianFixupProblem<float>& p) {
    auto in = std::make_shared<const Spectrum<float>>(p.makeInput(5));
    const SpectrumShape shape = p.shape;
    Case c = inPlaceCase(
        in, [shape](C* data) { enforceHermitian(data, shape); },
        [shape](opencl::DeviceContext& ctx) -> OclOp {
            return [&ctx, shape](const ::cl::Buffer& data) {
                ocl::enforceHermitian(ctx, data, shape);
            };
        });
    c.op = p.kName;
    c.params = "noise=" + fmt(p.noise, "%g");
    c.bytes = p.bytes();
    c.tolerance = p.tolerance();
    c.reference = [p, in] { return p.runCpu(*in).data; };
    return c;
}

// An out-of-place FFT of `desc` (FFTW or clFFT): the input is restored before every call (C2R
// overwrites it) and the output has outCount elements of Out.
template <typename Out>
void fftImpls(Case& c, FftDesc desc, std::shared_ptr<const CVec> in, std::size_t outCount) {
    c.cpu = [desc, in, outCount](int threads) {
        FftDesc d = desc;
        d.threads = threads;
        auto plan = getPlan(d);
        auto work = std::make_shared<CVec>(*in);
        auto out = std::make_shared<AlignedVector<Out>>(outCount);
        Impl i;
        i.reset = [in, work] { std::copy(in->begin(), in->end(), work->begin()); };
        i.run = [plan, work, out] { plan->execute(work->data(), out->data()); };
        i.result = [out] {
            if constexpr (std::is_same_v<Out, C>)
                return *out;
            else
                return toComplex(*out);
        };
        return i;
    };
    c.ocl = [desc, in, outCount](opencl::DeviceContext& ctx) {
        const std::size_t count = in->size();
        BufferPtr bin = upload(ctx, in->data(), count);
        BufferPtr work = deviceBuffer(ctx, count * sizeof(C));
        BufferPtr out = deviceBuffer(ctx, outCount * sizeof(Out));
        Impl i;
        i.reset = [&ctx, bin, work, count] { copyBuffer(ctx, *bin, *work, count * sizeof(C)); };
        i.run = [&ctx, desc, work, out] {
            ocl::clfftExecute(ctx, desc, *work, *out);
            ctx.finish();
        };
        i.result = [&ctx, out, outCount] { return downloadAsComplex<Out>(ctx, *out, outCount); };
        return i;
    };
}

Case sliceInverseFftCase(const SliceInverseFftProblem<float>& p) {
    auto in = std::make_shared<const CVec>(p.makeInput(6).data);
    FftDesc d;
    d.kind = FftKind::C2R;
    d.precision = Precision::Float;
    d.dims = p.n;
    d.axes = 3;
    Case c;
    c.op = std::string(p.kName) + "/c2r_2d";
    c.dims = dimsStr(p.n);
    c.layout = "half";
    c.params = "batch=" + std::to_string(p.n[2]);
    c.flops = p.flops();
    c.tolerance = p.tolerance();
    c.reference = [p, in] {
        Spectrum<float> X(p.inputShape());
        X.data = *in;
        return toComplex(p.runCpu(X));
    };
    fftImpls<float>(c, d, in, std::size_t(p.n[0] * p.n[1] * p.n[2]));
    return c;
}

Case complexFftCase(const ComplexFftProblem<float>& p, const std::string& what) {
    auto in = std::make_shared<const CVec>(p.makeInput(7));
    Case c;
    c.op = std::string(p.kName) + "/" + what;
    c.dims = dimsStr(p.n);
    c.layout = "full";
    c.params = std::string(p.direction == FftKind::Backward ? "backward" : "forward") +
               ";axes=" + std::to_string(p.axes) +
               ";batch=" + std::to_string(p.count() / p.points());
    c.flops = p.flops();
    c.tolerance = p.tolerance();
    c.reference = [p, in] { return p.runCpu(*in); };
    fftImpls<C>(c, p.desc(), in, std::size_t(p.count()));
    return c;
}

// The pipeline's sizes: a 41^3 volume with a one-voxel border (43^3), slices zoomed by ~10 to
// 432 x 432 (2^4 3^3) in stacks of 8, 420 x 420 (2^2 3 5 7) slice FFTs, and K' = 1400
// (2^3 5^2 7) samples along k of the mixed-domain volume (its half spectrum in (i, j):
// 22 x 43). Every transformed length is 13-smooth (clFFT), 7-smooth where it matters.
std::vector<std::function<Case()>> cases() {
    const Layout H = Layout::Half, F = Layout::Full;
    std::vector<std::function<Case()>> out;
    out.push_back([=] {
        return resizeCase(ZeroPadProblem<float>{{{43, 43, 8}, H}, 0, 432}, true);
    });
    out.push_back([=] {
        return resizeCase(ZeroPadProblem<float>{{{432, 43, 8}, H}, 1, 432}, true);
    });
    out.push_back([=] {
        return resizeCase(CropProblem<float>{{{432, 432, 8}, H}, 1, 420}, false);
    });
    out.push_back([=] {
        return phaseShiftCase(PhaseShiftProblem<float>{{{432, 432, 8}, H}, 0.3, 0.7});
    });
    out.push_back([=] {
        return derivativeCase(DerivativeProblem<float>{{{432, 432, 8}, H}, 0, 43});
    });
    out.push_back([=] {
        return derivativeCase(DerivativeProblem<float>{{{432, 432, 8}, H}, 1, 43});
    });
    out.push_back([=] {
        return windowCase(WindowProblem<float>{{{43, 43, 43}, H}, Window::Hann});
    });
    out.push_back([=] {
        return hermitianCase(HermitianFixupProblem<float>{{{432, 432, 8}, F}, 1e-3});
    });
    out.push_back([] { return sliceInverseFftCase(SliceInverseFftProblem<float>{{420, 420, 8}}); });
    out.push_back([] {
        return complexFftCase(ComplexFftProblem<float>{{420, 420, 1}, 3, FftKind::Backward},
                              "c2c_2d");
    });
    out.push_back([] {
        return complexFftCase(ComplexFftProblem<float>{{22, 43, 1400}, 4, FftKind::Backward},
                              "c2c_1d_k");
    });
    return out;
}

// Times impl: the first call (with PoCL's kernel compile and clFFT's plan bake; FFTW plans
// are made before it), one more warm-up call, then `reps` calls; the input is reset before
// each call, outside the timing.
Row measure(Impl& impl, int reps) {
    Row r;
    impl.reset();
    Timer first;
    impl.run();
    r.firstMs = first.ms();
    impl.reset();
    impl.run();
    std::vector<double> ms;
    for (int k = 0; k < reps; ++k) {
        impl.reset();
        Timer t;
        impl.run();
        ms.push_back(t.ms());
    }
    r.reps = reps;
    r.medianMs = median(ms);
    r.minMs = ms.empty() ? 0.0 : *std::min_element(ms.begin(), ms.end());
    return r;
}

}  // namespace

BenchAction addSpectralBench(CLI::App& app) {
    struct Args {
        std::string backend = "both", json;
        int reps = 20, threads = 0, device = 0;
    };
    auto a = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "spectral", "Spectral operations and FFTs of the Fourier pipeline: ms/call, GB/s, GFLOP/s");
    sub->add_option("--backend", a->backend, "cpu, opencl or both")
        ->check(CLI::IsMember({"cpu", "opencl", "both"}))
        ->capture_default_str();
    sub->add_option("--reps", a->reps, "Timed calls per operation (after 2 warm-up calls)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_option("--threads", a->threads, "FFTW threads (0 = all)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    sub->add_option("--device", a->device, "OpenCL device index (see fsw devices)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    sub->add_option("--json", a->json, "Write the figures as JSON");
    return [a]() {
        Timer wall;
        const bool wantCpu = a->backend != "opencl", wantOcl = a->backend != "cpu";
        const int threads = resolveThreads(a->threads);
        opencl::DeviceContext* ctx = nullptr;
        if (wantOcl) {
            std::string why;
            try {
                const auto& list = opencl::devices();
                if (list.empty())
                    why = "no OpenCL platform or device found";
                else if (a->device >= int(list.size()))
                    throw InputError("--device " + std::to_string(a->device) + ": only " +
                                     std::to_string(list.size()) + " OpenCL device(s)");
                else
                    ctx = &opencl::deviceContext(a->device);
            } catch (const InputError&) {
                throw;
            } catch (const Error& e) {
                why = e.what();
            }
            if (!ctx) {
                if (!wantCpu) throw InputError("spectral --backend opencl: " + why);
                std::fprintf(stderr, "fsw-bench spectral: skipping the OpenCL rows: %s\n",
                             why.c_str());
            } else {
                std::fprintf(stderr, "fsw-bench spectral: OpenCL device %d: %s (%s), clFFT %s\n",
                             a->device, ctx->name().c_str(), ctx->info().platform.c_str(),
                             ocl::clfftVersion().c_str());
            }
        }

        std::printf(
            "bench,backend,op,dims,layout,params,threads,reps,median_ms,min_ms,first_ms,"
            "gb_per_s,gflop_per_s,max_rel_err\n");
        std::fflush(stdout);
        nlohmann::json rows = nlohmann::json::array();
        int failures = 0, cpuRows = 0;
        const auto emit = [&](const Case& c, const Row& r) {
            const double gbs = c.bytes > 0 ? c.bytes / (r.medianMs * 1e6) : 0.0;
            const double gflops = c.flops > 0 ? c.flops / (r.medianMs * 1e6) : 0.0;
            std::printf("spectral,%s,%s,%s,%s,%s,%d,%d,%.4f,%.4f,%.1f,%s,%s,%.2g\n",
                        r.backend.c_str(), c.op.c_str(), c.dims.c_str(), c.layout.c_str(),
                        c.params.c_str(), r.threads, r.reps, r.medianMs, r.minMs, r.firstMs,
                        c.bytes > 0 ? fmt(gbs, "%.2f").c_str() : "",
                        c.flops > 0 ? fmt(gflops, "%.2f").c_str() : "", r.err);
            std::fflush(stdout);
            nlohmann::json j = {{"backend", r.backend}, {"op", c.op},
                                {"dims", c.dims},       {"layout", c.layout},
                                {"params", c.params},   {"threads", r.threads},
                                {"reps", r.reps},       {"median_ms", r.medianMs},
                                {"min_ms", r.minMs},    {"first_ms", r.firstMs},
                                {"max_rel_err", r.err}, {"tolerance", c.tolerance}};
            if (c.bytes > 0) {
                j["bytes"] = c.bytes;
                j["gb_per_s"] = gbs;
            }
            if (c.flops > 0) {
                j["flops"] = c.flops;
                j["gflop_per_s"] = gflops;
            }
            rows.push_back(j);
            if (!(r.err <= c.tolerance)) {
                std::fprintf(stderr,
                             "fsw-bench spectral: %s %s %s: max relative error %.3g exceeds "
                             "the tolerance %.3g\n",
                             r.backend.c_str(), c.op.c_str(), c.dims.c_str(), r.err, c.tolerance);
                ++failures;
            }
        };

        for (const auto& make : cases()) {
            const Case c = make();
            const CVec ref = c.reference();
            const auto errOf = [&](const CVec& got) {
                return got.size() == ref.size()
                           ? relativeMaxError(got.data(), ref.data(), int64_t(ref.size()))
                           : 1e30;
            };
            if (wantCpu) {
                Impl impl = c.cpu(threads);
                Row r = measure(impl, a->reps);
                r.backend = "cpu";
                r.threads = c.flops > 0 ? threads : 1;  // the other operations are serial
                r.err = errOf(impl.result());
                emit(c, r);
                ++cpuRows;
            }
            if (ctx) {
                try {
                    Impl impl = c.ocl(*ctx);
                    Row r = measure(impl, a->reps);
                    r.backend = "opencl";
                    r.threads = ctx->info().computeUnits;
                    r.err = errOf(impl.result());
                    emit(c, r);
                } catch (const Error& e) {
                    std::fprintf(stderr, "fsw-bench spectral: opencl %s %s failed: %s\n",
                                 c.op.c_str(), c.dims.c_str(), e.what());
                    ++failures;
                }
            }
        }
        const double wallS = wall.ms() / 1000.0;
        nlohmann::json j = {{"bench", "spectral"},     {"backend", a->backend},
                            {"precision", "float"},    {"reps", a->reps},
                            {"fftw_threads", threads}, {"rows", rows},
                            {"wall_s", wallS},         {"peak_rss_mb", peakRssMb()}};
        if (ctx) {
            j["device"] = ctx->name();
            j["platform"] = ctx->info().platform;
            j["clfft_version"] = ocl::clfftVersion();
        }
        writeJson(a->json, j);
        std::fprintf(stderr, "fsw-bench spectral: %d rows in %.1f s\n", int(rows.size()), wallS);
        if (failures) return 1;
        return cpuRows > 0 || ctx ? 0 : 2;
    };
}

const BenchRegistration spectralBenchReg("spectral", addSpectralBench);

}  // namespace fsw::bench
