// FFTW plan cache: guru64 plans over axis subsets, made under one planner mutex.
#include "spectral/fftw_plans.hpp"

#include <fftw3.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "util/parallel.hpp"

namespace fsw::spectral {

namespace {

// FFTW's thread support (fftw3_threads / fftw3f_threads are linked), initialised once,
// under the planner mutex (fftw_init_threads is a planner-state call).
bool threadsReady(Precision p) {
    static const bool d = fftw_init_threads() != 0;
    static const bool f = fftwf_init_threads() != 0;
    return p == Precision::Double ? d : f;
}

void planWithThreads(Precision p, int threads) {
    if (p == Precision::Double)
        fftw_plan_with_nthreads(threads);
    else
        fftwf_plan_with_nthreads(threads);
}

}  // namespace

void setPlannerThreads(Precision p, int threads) {
    if (threadsReady(p)) planWithThreads(p, threads);
}

namespace {

std::map<FftDesc, std::shared_ptr<const FftPlan>>& cache() {
    static std::map<FftDesc, std::shared_ptr<const FftPlan>> c;
    return c;
}

void validate(const FftDesc& d) {
    for (int64_t n : d.dims)
        if (n < 1) throw std::invalid_argument("FftDesc: every dimension must be >= 1");
    if (d.axes == 0 || d.axes > 7) throw std::invalid_argument("FftDesc: axes must be in 1..7");
    if ((d.kind == FftKind::R2C || d.kind == FftKind::C2R) && !(d.axes & 1u))
        throw std::invalid_argument("FftDesc: R2C/C2R must transform axis 0 (the halved axis)");
}

// Strides (in elements) of a dense array whose axis-0 extent is e0.
Dims3 strides(int64_t e0, const Dims3& dims) {
    return {1, e0, e0 * dims[1]};
}

struct GuruDims {
    std::vector<fftw_iodim64> dims, loops;
};

// FFTW lists transform dims slowest first: axis 0 (fastest, the halved one for R2C/C2R)
// comes last. Loop dims of extent 1 are left out.
GuruDims guruDims(const FftDesc& d) {
    const int64_t h0 = d.dims[0] / 2 + 1;
    int64_t inE0 = d.dims[0], outE0 = d.dims[0];
    if (d.kind == FftKind::R2C) {
        inE0 = d.inPlace ? 2 * h0 : d.dims[0];
        outE0 = h0;
    } else if (d.kind == FftKind::C2R) {
        inE0 = h0;
        outE0 = d.inPlace ? 2 * h0 : d.dims[0];
    }
    const Dims3 is = strides(inE0, d.dims), os = strides(outE0, d.dims);
    GuruDims g;
    for (int a = 2; a >= 0; --a) {
        const fftw_iodim64 dim{d.dims[a], is[a], os[a]};
        if (d.axes & (1u << a))
            g.dims.push_back(dim);
        else if (d.dims[a] > 1)
            g.loops.push_back(dim);
    }
    return g;
}

template <typename Real>
struct Fftw;

template <>
struct Fftw<double> {
    using Plan = fftw_plan;
    using Complex = fftw_complex;
    static Plan c2c(const GuruDims& g, void* in, void* out, int sign, unsigned flags) {
        return fftw_plan_guru64_dft(int(g.dims.size()), g.dims.data(), int(g.loops.size()),
                                    g.loops.data(), static_cast<Complex*>(in),
                                    static_cast<Complex*>(out), sign, flags);
    }
    static Plan r2c(const GuruDims& g, void* in, void* out, unsigned flags) {
        return fftw_plan_guru64_dft_r2c(int(g.dims.size()), g.dims.data(), int(g.loops.size()),
                                        g.loops.data(), static_cast<double*>(in),
                                        static_cast<Complex*>(out), flags);
    }
    static Plan c2r(const GuruDims& g, void* in, void* out, unsigned flags) {
        return fftw_plan_guru64_dft_c2r(int(g.dims.size()), g.dims.data(), int(g.loops.size()),
                                        g.loops.data(), static_cast<Complex*>(in),
                                        static_cast<double*>(out), flags);
    }
    static void destroy(void* p) { fftw_destroy_plan(static_cast<Plan>(p)); }
};

template <>
struct Fftw<float> {
    using Plan = fftwf_plan;
    using Complex = fftwf_complex;
    // fftwf_iodim64 is a distinct type with the same fields.
    static std::vector<fftwf_iodim64> convert(const std::vector<fftw_iodim64>& v) {
        std::vector<fftwf_iodim64> out;
        for (const fftw_iodim64& d : v) out.push_back({d.n, d.is, d.os});
        return out;
    }
    static Plan c2c(const GuruDims& g, void* in, void* out, int sign, unsigned flags) {
        return fftwf_plan_guru64_dft(int(g.dims.size()), convert(g.dims).data(),
                                     int(g.loops.size()), convert(g.loops).data(),
                                     static_cast<Complex*>(in), static_cast<Complex*>(out), sign,
                                     flags);
    }
    static Plan r2c(const GuruDims& g, void* in, void* out, unsigned flags) {
        return fftwf_plan_guru64_dft_r2c(
            int(g.dims.size()), convert(g.dims).data(), int(g.loops.size()),
            convert(g.loops).data(), static_cast<float*>(in), static_cast<Complex*>(out), flags);
    }
    static Plan c2r(const GuruDims& g, void* in, void* out, unsigned flags) {
        return fftwf_plan_guru64_dft_c2r(
            int(g.dims.size()), convert(g.dims).data(), int(g.loops.size()),
            convert(g.loops).data(), static_cast<Complex*>(in), static_cast<float*>(out), flags);
    }
    static void destroy(void* p) { fftwf_destroy_plan(static_cast<Plan>(p)); }
};

// Makes the plan on scratch arrays (FFTW_MEASURE overwrites them). Caller holds the mutex.
template <typename Real>
void* makePlan(const FftDesc& d) {
    using F = Fftw<Real>;
    const GuruDims g = guruDims(d);
    const std::size_t elemIn = d.realInput() ? sizeof(Real) : 2 * sizeof(Real);
    const std::size_t elemOut = d.realOutput() ? sizeof(Real) : 2 * sizeof(Real);
    const std::size_t bytesIn = std::size_t(d.inputElements()) * elemIn;
    const std::size_t bytesOut = std::size_t(d.outputElements()) * elemOut;
    void* in = fftwAllocate(d.inPlace ? std::max(bytesIn, bytesOut) : bytesIn);
    void* out = in;
    if (!d.inPlace) {
        try {
            out = fftwAllocate(bytesOut);
        } catch (...) {
            fftwFree(in);
            throw;
        }
    }
    const unsigned flags = d.rigor == PlanRigor::Measure ? FFTW_MEASURE : FFTW_ESTIMATE;
    void* plan = nullptr;
    switch (d.kind) {
        case FftKind::Forward:
            plan = F::c2c(g, in, out, FFTW_FORWARD, flags);
            break;
        case FftKind::Backward:
            plan = F::c2c(g, in, out, FFTW_BACKWARD, flags);
            break;
        case FftKind::R2C:
            plan = F::r2c(g, in, out, flags);
            break;
        case FftKind::C2R:
            plan = F::c2r(g, in, out, flags);
            break;
    }
    if (!d.inPlace) fftwFree(out);
    fftwFree(in);
    if (!plan) throw std::runtime_error("FFTW could not make a plan");
    return plan;
}

const char* kindName(FftKind k) {
    switch (k) {
        case FftKind::Forward:
            return "Forward";
        case FftKind::Backward:
            return "Backward";
        case FftKind::R2C:
            return "R2C";
        case FftKind::C2R:
            return "C2R";
    }
    return "?";
}

auto descTie(const FftDesc& d) {
    return std::tie(d.kind, d.precision, d.dims, d.axes, d.inPlace, d.threads, d.rigor);
}

}  // namespace

bool FftDesc::operator<(const FftDesc& o) const {
    return descTie(*this) < descTie(o);
}
bool FftDesc::operator==(const FftDesc& o) const {
    return descTie(*this) == descTie(o);
}

int64_t FftDesc::inputElements() const {
    const int64_t rest = dims[1] * dims[2];
    const int64_t h0 = dims[0] / 2 + 1;
    switch (kind) {
        case FftKind::R2C:
            return (inPlace ? 2 * h0 : dims[0]) * rest;
        case FftKind::C2R:
            return h0 * rest;
        default:
            return dims[0] * rest;
    }
}

int64_t FftDesc::outputElements() const {
    const int64_t rest = dims[1] * dims[2];
    const int64_t h0 = dims[0] / 2 + 1;
    switch (kind) {
        case FftKind::R2C:
            return h0 * rest;
        case FftKind::C2R:
            return (inPlace ? 2 * h0 : dims[0]) * rest;
        default:
            return dims[0] * rest;
    }
}

std::mutex& fftwPlannerMutex() {
    static std::mutex m;
    return m;
}

bool fftwThreadsAvailable(Precision precision) {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    return threadsReady(precision);
}

bool isSimdAligned(const void* p) {
    // fftw_alignment_of takes a non-const pointer but only inspects its address.
    return fftw_alignment_of(static_cast<double*>(const_cast<void*>(p))) == 0;
}

void* fftwAllocate(std::size_t bytes) {
    void* p = fftw_malloc(bytes == 0 ? 1 : bytes);
    if (!p) throw std::bad_alloc();
    return p;
}

void fftwFree(void* p) noexcept {
    fftw_free(p);
}

std::shared_ptr<const FftPlan> getPlan(const FftDesc& request) {
    FftDesc d = request;
    d.threads = resolveThreads(d.threads);
    validate(d);
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    auto& c = cache();
    if (auto it = c.find(d); it != c.end()) return it->second;
    const bool ready = threadsReady(d.precision);
    const int threads = ready ? d.threads : 1;
    if (ready) planWithThreads(d.precision, threads);
    void* plan = d.precision == Precision::Double ? makePlan<double>(d) : makePlan<float>(d);
    std::shared_ptr<const FftPlan> p(new FftPlan(d, plan, threads));
    c.emplace(d, p);
    return p;
}

std::size_t planCacheSize() {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    return cache().size();
}

void clearPlanCache() {
    std::map<FftDesc, std::shared_ptr<const FftPlan>> dropped;
    {
        std::lock_guard<std::mutex> lock(fftwPlannerMutex());
        dropped.swap(cache());
    }
    // Destructors run here, outside the lock (each one takes it).
}

FftPlan::~FftPlan() {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    if (desc_.precision == Precision::Double)
        Fftw<double>::destroy(plan_);
    else
        Fftw<float>::destroy(plan_);
}

void FftPlan::check(FftKind kind, Precision precision, const void* in, const void* out) const {
    if (kind != desc_.kind || precision != desc_.precision)
        throw std::invalid_argument(
            std::string("FftPlan::execute: argument types do not match a ") + kindName(desc_.kind) +
            " plan of this precision");
    if ((in == out) != desc_.inPlace)
        throw std::invalid_argument("FftPlan::execute: in-place-ness differs from the plan's");
    if (!isSimdAligned(in) || !isSimdAligned(out))
        throw std::invalid_argument("FftPlan::execute: buffers must be SIMD-aligned (fftw_malloc)");
}

void FftPlan::execute(std::complex<double>* in, std::complex<double>* out) const {
    const FftKind k = desc_.kind == FftKind::Backward ? FftKind::Backward : FftKind::Forward;
    check(k, Precision::Double, in, out);
    fftw_execute_dft(static_cast<fftw_plan>(plan_), reinterpret_cast<fftw_complex*>(in),
                     reinterpret_cast<fftw_complex*>(out));
}

void FftPlan::execute(double* in, std::complex<double>* out) const {
    check(FftKind::R2C, Precision::Double, in, out);
    fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), in, reinterpret_cast<fftw_complex*>(out));
}

void FftPlan::execute(std::complex<double>* in, double* out) const {
    check(FftKind::C2R, Precision::Double, in, out);
    fftw_execute_dft_c2r(static_cast<fftw_plan>(plan_), reinterpret_cast<fftw_complex*>(in), out);
}

void FftPlan::execute(std::complex<float>* in, std::complex<float>* out) const {
    const FftKind k = desc_.kind == FftKind::Backward ? FftKind::Backward : FftKind::Forward;
    check(k, Precision::Float, in, out);
    fftwf_execute_dft(static_cast<fftwf_plan>(plan_), reinterpret_cast<fftwf_complex*>(in),
                      reinterpret_cast<fftwf_complex*>(out));
}

void FftPlan::execute(float* in, std::complex<float>* out) const {
    check(FftKind::R2C, Precision::Float, in, out);
    fftwf_execute_dft_r2c(static_cast<fftwf_plan>(plan_), in,
                          reinterpret_cast<fftwf_complex*>(out));
}

void FftPlan::execute(std::complex<float>* in, float* out) const {
    check(FftKind::C2R, Precision::Float, in, out);
    fftwf_execute_dft_c2r(static_cast<fftwf_plan>(plan_), reinterpret_cast<fftwf_complex*>(in),
                          out);
}

}  // namespace fsw::spectral
