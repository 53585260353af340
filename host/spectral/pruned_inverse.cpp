// Pruned inverse slice transform on FFTW's advanced interface (plan_many, new-array execute).
#include "spectral/pruned_inverse.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace fsw::spectral {

namespace {

template <typename T>
struct Fftw;

template <>
struct Fftw<double> {
    static void* many(int n, int howmany, std::complex<double>* a, int stride) {
        auto* p = reinterpret_cast<fftw_complex*>(a);
        return fftw_plan_many_dft(1, &n, howmany, p, nullptr, stride, 1, p, nullptr, stride, 1,
                                  FFTW_BACKWARD, FFTW_MEASURE);
    }
    static void* c2r(int n, std::complex<double>* in, double* out) {
        return fftw_plan_dft_c2r_1d(n, reinterpret_cast<fftw_complex*>(in), out, FFTW_MEASURE);
    }
    static void runMany(void* p, std::complex<double>* a) {
        auto* c = reinterpret_cast<fftw_complex*>(a);
        fftw_execute_dft(static_cast<fftw_plan>(p), c, c);
    }
    static void runC2r(void* p, std::complex<double>* in, double* out) {
        fftw_execute_dft_c2r(static_cast<fftw_plan>(p), reinterpret_cast<fftw_complex*>(in), out);
    }
    static void destroy(void* p) { fftw_destroy_plan(static_cast<fftw_plan>(p)); }
};

template <>
struct Fftw<float> {
    static void* many(int n, int howmany, std::complex<float>* a, int stride) {
        auto* p = reinterpret_cast<fftwf_complex*>(a);
        return fftwf_plan_many_dft(1, &n, howmany, p, nullptr, stride, 1, p, nullptr, stride, 1,
                                   FFTW_BACKWARD, FFTW_MEASURE);
    }
    static void* c2r(int n, std::complex<float>* in, float* out) {
        return fftwf_plan_dft_c2r_1d(n, reinterpret_cast<fftwf_complex*>(in), out, FFTW_MEASURE);
    }
    static void runMany(void* p, std::complex<float>* a) {
        auto* c = reinterpret_cast<fftwf_complex*>(a);
        fftwf_execute_dft(static_cast<fftwf_plan>(p), c, c);
    }
    static void runC2r(void* p, std::complex<float>* in, float* out) {
        fftwf_execute_dft_c2r(static_cast<fftwf_plan>(p), reinterpret_cast<fftwf_complex*>(in),
                              out);
    }
    static void destroy(void* p) { fftwf_destroy_plan(static_cast<fftwf_plan>(p)); }
};

}  // namespace

template <typename T>
PrunedSliceInverse<T>::PrunedSliceInverse(int64_t Iz, int64_t Jz, int64_t cols)
    : Iz_(Iz), Jz_(Jz), cols_(cols) {
    if (Iz < 1 || Jz < 1 || cols < 1 || cols > Iz / 2 + 1 || Iz > (1 << 20) || Jz > (1 << 20))
        throw std::invalid_argument("PrunedSliceInverse: bad sizes");
    AlignedVector<std::complex<T>> a(std::size_t(cols * Jz)), in(std::size_t(Iz / 2 + 1));
    AlignedVector<T> out(static_cast<std::size_t>(Iz));
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    setPlannerThreads(precisionOf<T>(), 1);
    colPlan_ = Fftw<T>::many(int(Jz), int(cols), a.data(), int(cols));
    rowPlan_ = Fftw<T>::c2r(int(Iz), in.data(), out.data());
    if (!colPlan_ || !rowPlan_) {
        if (colPlan_) Fftw<T>::destroy(colPlan_);
        if (rowPlan_) Fftw<T>::destroy(rowPlan_);
        throw std::runtime_error("PrunedSliceInverse: FFTW could not make a plan");
    }
}

template <typename T>
PrunedSliceInverse<T>::~PrunedSliceInverse() {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    Fftw<T>::destroy(colPlan_);
    Fftw<T>::destroy(rowPlan_);
}

template <typename T>
void PrunedSliceInverse<T>::columns(std::complex<T>* compact) const {
    if (!isSimdAligned(compact)) throw std::invalid_argument("PrunedSliceInverse: unaligned");
    Fftw<T>::runMany(colPlan_, compact);
}

template <typename T>
void PrunedSliceInverse<T>::row(const std::complex<T>* compact, int64_t j, std::complex<T>* scratch,
                                T* out) const {
    // The plan may overwrite its input (that spares FFTW a copy of it): the bins beyond `cols`
    // are zeroed again for every row.
    std::memcpy(static_cast<void*>(scratch), compact + j * cols_,
                std::size_t(cols_) * sizeof(std::complex<T>));
    std::memset(static_cast<void*>(scratch + cols_), 0,
                std::size_t(Iz_ / 2 + 1 - cols_) * sizeof(std::complex<T>));
    Fftw<T>::runC2r(rowPlan_, scratch, out);
}

template class PrunedSliceInverse<float>;
template class PrunedSliceInverse<double>;

}  // namespace fsw::spectral
