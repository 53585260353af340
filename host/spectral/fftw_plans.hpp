// FFTW plans made once and cached: C2C (forward, backward), R2C and C2R, float and double,
// over any subset of the axes of a dense 3D array (1D, 2D, 3D, batched 2D slices, lines along
// one axis of a volume), in place or out of place, on one or more threads.
//
// Plans are made on scratch arrays and run with FFTW's new-array execute, so one cached plan
// serves every buffer with fftw_malloc's SIMD alignment (AlignedVector gives it; execute()
// checks it). FFTW's planner is not thread-safe: every plan creation and destruction here
// holds fftwPlannerMutex(); executing a plan is thread-safe.
//
// Transforms are unnormalized, as in FFTW (see spectrum.hpp for the one convention of
// host/spectral/).
#pragma once
#include <array>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>
#include <vector>

namespace fsw::spectral {

using Dims3 = std::array<int64_t, 3>;  // dims[0] varies fastest in memory

enum class Precision { Float, Double };

template <typename T>
constexpr Precision precisionOf() {
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "float or double");
    return std::is_same_v<T, float> ? Precision::Float : Precision::Double;
}

// Forward: C2C, exp(-2 pi i k n / N). Backward: C2C, exp(+2 pi i k n / N).
// R2C: forward, real in, half spectrum out. C2R: backward, half spectrum in, real out.
enum class FftKind { Forward, Backward, R2C, C2R };

enum class PlanRigor { Estimate, Measure };  // FFTW_ESTIMATE (fast to plan), FFTW_MEASURE

// One transform over the axes in `axes` (bit a = axis a) of a dense 3D array, repeated over
// the other axes (the batch). Examples: 1D of length n: dims {n, 1, 1}, axes 1; B 2D slices:
// dims {n0, n1, B}, axes 3; lines along axis 2 of a volume: axes 4; 3D: axes 7.
// C2C: dims are the complex array's. R2C/C2R: dims are the real (logical) array's; axis 0 is
// the halved one and must be transformed; the complex side is {dims[0]/2+1, dims[1], dims[2]};
// in place, the real side is padded to 2 (dims[0]/2+1) along axis 0 (FFTW's layout).
struct FftDesc {
    FftKind kind = FftKind::Forward;
    Precision precision = Precision::Double;
    Dims3 dims{1, 1, 1};
    unsigned axes = 7;
    bool inPlace = false;
    int threads = 1;  // 0: all hardware threads
    PlanRigor rigor = PlanRigor::Estimate;

    bool operator<(const FftDesc& o) const;
    bool operator==(const FftDesc& o) const;

    bool realInput() const { return kind == FftKind::R2C; }
    bool realOutput() const { return kind == FftKind::C2R; }
    // Element counts (real or complex elements) of the input and output arrays.
    int64_t inputElements() const;
    int64_t outputElements() const;
};

class FftPlan {
  public:
    ~FftPlan();
    FftPlan(const FftPlan&) = delete;
    FftPlan& operator=(const FftPlan&) = delete;

    const FftDesc& desc() const { return desc_; }
    // Threads the plan really uses: 1 when FFTW's thread library is not available.
    int threads() const { return threads_; }

    // New-array execute. Both pointers must be SIMD-aligned (fftw_malloc / AlignedVector),
    // the kind and precision must match the plan's, and in == out exactly when in place.
    // Out-of-place Forward and R2C leave the input intact; C2R overwrites its input (FFTW).
    void execute(std::complex<double>* in, std::complex<double>* out) const;
    void execute(double* in, std::complex<double>* out) const;
    void execute(std::complex<double>* in, double* out) const;
    void execute(std::complex<float>* in, std::complex<float>* out) const;
    void execute(float* in, std::complex<float>* out) const;
    void execute(std::complex<float>* in, float* out) const;

  private:
    friend std::shared_ptr<const FftPlan> getPlan(const FftDesc& desc);
    FftPlan(const FftDesc& desc, void* plan, int threads)
        : desc_(desc), plan_(plan), threads_(threads) {}
    void check(FftKind kind, Precision precision, const void* in, const void* out) const;

    FftDesc desc_;
    void* plan_;  // fftw_plan or fftwf_plan
    int threads_;
};

// The cached plan for `desc` (made on first use; threads 0 is resolved to the hardware
// count before lookup). Thread-safe. Throws std::invalid_argument for a bad descriptor.
std::shared_ptr<const FftPlan> getPlan(const FftDesc& desc);
std::size_t planCacheSize();
// Drops the cache's references (plans still held elsewhere live on).
void clearPlanCache();

// Whether FFTW's thread library could be used (fftw3_threads / fftw3f_threads), per precision.
bool fftwThreadsAvailable(Precision precision);
// Held by every FFTW planner call made here; share it when calling FFTW's planner elsewhere.
std::mutex& fftwPlannerMutex();
// Sets the thread count of the next FFTW plans made by direct planner calls elsewhere (when
// the thread library is available). Call with fftwPlannerMutex() held.
void setPlannerThreads(Precision precision, int threads);

// fftw_malloc's SIMD alignment (FFTW's own test, fftw_alignment_of(p) == 0).
bool isSimdAligned(const void* p);

void* fftwAllocate(std::size_t bytes);  // throws std::bad_alloc
void fftwFree(void* p) noexcept;

// std::allocator for FFTW buffers (fftw_malloc alignment).
template <typename T>
struct FftwAllocator {
    using value_type = T;
    FftwAllocator() = default;
    template <typename U>
    FftwAllocator(const FftwAllocator<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(fftwAllocate(n * sizeof(T))); }
    void deallocate(T* p, std::size_t) noexcept { fftwFree(p); }
    template <typename U>
    bool operator==(const FftwAllocator<U>&) const {
        return true;
    }
    template <typename U>
    bool operator!=(const FftwAllocator<U>&) const {
        return false;
    }
};

template <typename T>
using AlignedVector = std::vector<T, FftwAllocator<T>>;

}  // namespace fsw::spectral
