// The FFTW wrapper: cached plans, the sign and axis conventions against a direct DFT, batched
// and axis-subset transforms, in place, threads, and the mixed-domain pipeline step.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <thread>
#include <vector>

#include "spectral/fftw_plans.hpp"
#include "research/spectral_problems.hpp"
#include "spectral/resize.hpp"
#include "spectral/spectrum.hpp"

using namespace fsw::spectral;

namespace {

constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

template <typename T>
AlignedVector<std::complex<T>> randomComplex(int64_t count, uint64_t seed) {
    const auto re = randomField<T>({count, 1, 1}, seed),
               im = randomField<T>({count, 1, 1}, seed + 1);
    AlignedVector<std::complex<T>> z(static_cast<std::size_t>(count));
    for (int64_t i = 0; i < count; ++i) z[i] = {re[i], im[i]};
    return z;
}

// Direct 3D DFT of a dense complex array (axis 0 fastest), sign -1 (forward) or +1.
std::vector<cd> directDft(const std::vector<cd>& x, const Dims3& n, int sign) {
    std::vector<cd> out(x.size());
    for (int64_t k2 = 0; k2 < n[2]; ++k2)
        for (int64_t k1 = 0; k1 < n[1]; ++k1)
            for (int64_t k0 = 0; k0 < n[0]; ++k0) {
                cd sum = 0;
                for (int64_t j2 = 0; j2 < n[2]; ++j2)
                    for (int64_t j1 = 0; j1 < n[1]; ++j1)
                        for (int64_t j0 = 0; j0 < n[0]; ++j0) {
                            const double turns = double(k0 * j0) / double(n[0]) +
                                                 double(k1 * j1) / double(n[1]) +
                                                 double(k2 * j2) / double(n[2]);
                            sum += x[j0 + n[0] * (j1 + n[1] * j2)] *
                                   std::polar(1.0, sign * 2 * kPi * turns);
                        }
                out[k0 + n[0] * (k1 + n[1] * k2)] = sum;
            }
    return out;
}

}  // namespace

TEST(SpectralFftw, SameKeyReturnsSamePlan) {
    FftDesc d;
    d.kind = FftKind::Forward;
    d.precision = Precision::Float;
    d.dims = {12, 10, 1};
    d.axes = 3;
    const auto a = getPlan(d), b = getPlan(d);
    EXPECT_EQ(a.get(), b.get());
    FftDesc e = d;
    e.inPlace = true;
    EXPECT_NE(getPlan(e).get(), a.get());
    e = d;
    e.precision = Precision::Double;
    EXPECT_NE(getPlan(e).get(), a.get());
    e = d;
    e.dims[2] = 3;  // a batch of 3 is a different plan
    EXPECT_NE(getPlan(e).get(), a.get());
    EXPECT_GE(planCacheSize(), 4u);
    // Plans made concurrently for one key are one plan.
    FftDesc c = d;
    c.dims = {9, 11, 2};
    std::vector<const FftPlan*> got(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { got[t] = getPlan(c).get(); });
    for (auto& t : threads) t.join();
    for (int t = 1; t < 4; ++t) EXPECT_EQ(got[t], got[0]);
}

TEST(SpectralFftw, MatchesDirectDft) {
    const Dims3 n{3, 4, 5};
    const int64_t count = n[0] * n[1] * n[2];
    const auto z = randomComplex<double>(count, 3);
    const std::vector<cd> zv(z.begin(), z.end());
    for (int sign : {-1, 1}) {
        FftDesc d;
        d.kind = sign < 0 ? FftKind::Forward : FftKind::Backward;
        d.dims = n;
        AlignedVector<cd> in(z), out(z.size());
        getPlan(d)->execute(in.data(), out.data());
        const auto want = directDft(zv, n, sign);
        EXPECT_LT(relativeMaxError(out.data(), want.data(), count), 1e-14) << sign;
        EXPECT_EQ(in, z);  // out-of-place C2C keeps its input
    }
    // R2C halves axis 0 and agrees with the C2C bins 0..n0/2; float too.
    for (const Dims3 m : {Dims3{6, 4, 5}, Dims3{7, 4, 3}}) {
        const int64_t c = m[0] * m[1] * m[2];
        const auto x = randomField<double>(m, 9);
        const auto want = directDft(std::vector<cd>(x.begin(), x.end()), m, -1);
        const Spectrum<double> H = forwardHalf(x.data(), m);
        const int64_t h0 = m[0] / 2 + 1;
        std::vector<cd> restricted;
        for (int64_t i = 0; i < c; ++i)
            if (i % m[0] < h0) restricted.push_back(want[i]);
        EXPECT_LT(relativeMaxError(H.ptr(), restricted.data(), H.shape.storedSize()), 1e-14);
        const std::vector<float> xf(x.begin(), x.end());
        const Spectrum<float> Hf = forwardHalf(xf.data(), m);
        std::vector<std::complex<float>> rf(restricted.begin(), restricted.end());
        EXPECT_LT(relativeMaxError(Hf.ptr(), rf.data(), Hf.shape.storedSize()), 1e-6);
        // Round trip: inverse(forward(x)) / N == x.
        const auto back = inverseHalf(H);
        for (int64_t i = 0; i < c; ++i) EXPECT_NEAR(back[i] / double(c), x[i], 1e-14);
    }
}

template <typename T>
void batchedEqualsPerSlice() {
    const Dims3 n{12, 10, 5};
    const int64_t plane = n[0] * n[1], h = (n[0] / 2 + 1) * n[1];
    const auto x = randomField<T>(n, 4);
    // C2C forward, batched over axis 2.
    FftDesc d;
    d.precision = precisionOf<T>();
    d.dims = n;
    d.axes = 3;
    AlignedVector<std::complex<T>> z(x.begin(), x.end()), batched(z.size());
    getPlan(d)->execute(z.data(), batched.data());
    FftDesc one = d;
    one.dims[2] = 1;
    // R2C batched.
    FftDesc r = d;
    r.kind = FftKind::R2C;
    AlignedVector<T> xr(x);
    AlignedVector<std::complex<T>> half(std::size_t(h * n[2]));
    getPlan(r)->execute(xr.data(), half.data());
    FftDesc rOne = r;
    rOne.dims[2] = 1;
    // C2R batched (on a copy: C2R overwrites its input).
    FftDesc b = r;
    b.kind = FftKind::C2R;
    AlignedVector<std::complex<T>> halfCopy(half);
    AlignedVector<T> real(x.size());
    getPlan(b)->execute(halfCopy.data(), real.data());
    FftDesc bOne = b;
    bOne.dims[2] = 1;
    for (int64_t k = 0; k < n[2]; ++k) {
        AlignedVector<std::complex<T>> zi(z.begin() + plane * k, z.begin() + plane * (k + 1)),
            zo(zi.size());
        getPlan(one)->execute(zi.data(), zo.data());
        EXPECT_LT(relativeMaxError(batched.data() + plane * k, zo.data(), plane), 1e-15) << k;
        AlignedVector<T> ri(x.begin() + plane * k, x.begin() + plane * (k + 1));
        AlignedVector<std::complex<T>> ho(static_cast<std::size_t>(h));
        getPlan(rOne)->execute(ri.data(), ho.data());
        EXPECT_LT(relativeMaxError(half.data() + h * k, ho.data(), h), 1e-15) << k;
        AlignedVector<std::complex<T>> hi(half.begin() + h * k, half.begin() + h * (k + 1));
        AlignedVector<T> ro(static_cast<std::size_t>(plane));
        getPlan(bOne)->execute(hi.data(), ro.data());
        EXPECT_LT(relativeMaxError(real.data() + plane * k, ro.data(), plane), 1e-15) << k;
        for (int64_t i = 0; i < plane; ++i)
            EXPECT_NEAR(double(ro[i]) / double(plane), double(x[plane * k + i]),
                        (std::is_same_v<T, float> ? 1e-6 : 1e-14));
    }
}

TEST(SpectralFftw, BatchedSlicesEqualPerSlice) {
    batchedEqualsPerSlice<double>();
    batchedEqualsPerSlice<float>();
}

TEST(SpectralFftw, AxisSubsetEqualsLines) {
    const Dims3 n{5, 6, 7};
    const auto z = randomComplex<double>(n[0] * n[1] * n[2], 5);
    for (int axis = 0; axis < 3; ++axis) {
        FftDesc d;
        d.dims = n;
        d.axes = 1u << axis;
        AlignedVector<cd> in(z), out(z.size());
        getPlan(d)->execute(in.data(), out.data());
        FftDesc line;
        line.dims = {n[axis], 1, 1};
        line.axes = 1;
        const auto plan = getPlan(line);
        const int64_t stride = axis == 0 ? 1 : axis == 1 ? n[0] : n[0] * n[1];
        double err = 0;
        for (int64_t i2 = 0; i2 < (axis == 2 ? 1 : n[2]); ++i2)
            for (int64_t i1 = 0; i1 < (axis == 1 ? 1 : n[1]); ++i1)
                for (int64_t i0 = 0; i0 < (axis == 0 ? 1 : n[0]); ++i0) {
                    const int64_t base = i0 + n[0] * (i1 + n[1] * i2);
                    AlignedVector<cd> li(static_cast<std::size_t>(n[axis])), lo(li.size());
                    for (int64_t q = 0; q < n[axis]; ++q) li[q] = z[base + stride * q];
                    plan->execute(li.data(), lo.data());
                    for (int64_t q = 0; q < n[axis]; ++q)
                        err = std::max(err, std::abs(lo[q] - out[base + stride * q]));
                }
        EXPECT_LT(err, 1e-14) << axis;
    }
}

TEST(SpectralFftw, InPlaceEqualsOutOfPlace) {
    const Dims3 n{9, 8, 3};
    const int64_t h0 = n[0] / 2 + 1, rest = n[1] * n[2];
    const auto x = randomField<double>(n, 6);
    FftDesc r;
    r.kind = FftKind::R2C;
    r.dims = n;
    const Spectrum<double> ref = forwardHalf(x.data(), n);
    r.inPlace = true;
    EXPECT_EQ(r.inputElements(), 2 * h0 * rest);
    // In place: the real rows are padded to 2 (n0/2+1).
    AlignedVector<cd> buf(std::size_t(h0 * rest));
    double* real = reinterpret_cast<double*>(buf.data());
    for (int64_t row = 0; row < rest; ++row)
        for (int64_t i = 0; i < n[0]; ++i) real[2 * h0 * row + i] = x[n[0] * row + i];
    getPlan(r)->execute(real, buf.data());
    EXPECT_LT(relativeMaxError(buf.data(), ref.ptr(), h0 * rest), 1e-15);
    FftDesc b = r;
    b.kind = FftKind::C2R;
    getPlan(b)->execute(buf.data(), real);
    for (int64_t row = 0; row < rest; ++row)
        for (int64_t i = 0; i < n[0]; ++i)
            EXPECT_NEAR(real[2 * h0 * row + i] / double(n[0] * rest), x[n[0] * row + i], 1e-14);
}

TEST(SpectralFftw, ThreadsAndMeasure) {
    const Dims3 n{64, 48, 4};
    const auto z = randomComplex<float>(n[0] * n[1] * n[2], 8);
    FftDesc d;
    d.precision = Precision::Float;
    d.dims = n;
    d.axes = 3;
    AlignedVector<std::complex<float>> in(z), one(z.size()), two(z.size()), measured(z.size());
    getPlan(d)->execute(in.data(), one.data());
    FftDesc t = d;
    t.threads = 2;
    const auto plan = getPlan(t);
    EXPECT_EQ(plan->threads(), fftwThreadsAvailable(Precision::Float) ? 2 : 1);
    std::printf("[ spectral ] FFTW threads available: double %d, float %d\n",
                int(fftwThreadsAvailable(Precision::Double)),
                int(fftwThreadsAvailable(Precision::Float)));
    plan->execute(in.data(), two.data());
    EXPECT_LT(relativeMaxError(two.data(), one.data(), int64_t(one.size())), 1e-6);
    FftDesc m = d;
    m.rigor = PlanRigor::Measure;
    getPlan(m)->execute(in.data(), measured.data());
    EXPECT_EQ(in, z);
    EXPECT_LT(relativeMaxError(measured.data(), one.data(), int64_t(one.size())), 1e-6);
}

TEST(SpectralFftw, RejectsMisuse) {
    FftDesc d;
    d.dims = {16, 1, 1};
    d.axes = 1;
    const auto plan = getPlan(d);
    AlignedVector<cd> a(17), b(17);
    FftDesc df = d;
    df.precision = Precision::Float;
    AlignedVector<std::complex<float>> af(17), bf(17);
    EXPECT_NO_THROW(getPlan(df)->execute(af.data(), bf.data()));
    EXPECT_THROW(getPlan(df)->execute(af.data() + 1, bf.data()),
                 std::invalid_argument);                                     // misaligned
    EXPECT_THROW(plan->execute(a.data(), a.data()), std::invalid_argument);  // not in place
    AlignedVector<double> r(16);
    EXPECT_THROW(plan->execute(r.data(), b.data()), std::invalid_argument);  // not R2C
    AlignedVector<std::complex<float>> f(16);
    EXPECT_THROW(plan->execute(f.data(), f.data() + 8), std::invalid_argument);  // not float
    FftDesc bad = d;
    bad.axes = 0;
    EXPECT_THROW(getPlan(bad), std::invalid_argument);
    bad = d;
    bad.kind = FftKind::R2C;
    bad.dims = {1, 8, 1};
    bad.axes = 2;  // R2C must transform axis 0
    EXPECT_THROW(getPlan(bad), std::invalid_argument);
    bad = d;
    bad.dims = {0, 1, 1};
    EXPECT_THROW(getPlan(bad), std::invalid_argument);
}

// Step 4 of the pipeline: pad the half spectrum along k, inverse along k only (mixed domain),
// then a batched 2D C2R per slice equals the 3D C2R of the padded spectrum.
TEST(SpectralFftw, MixedDomainSliceInverse) {
    const Dims3 n{8, 7, 6};
    const auto x = randomField<double>(n, 12);
    const Spectrum<double> padded = zeroPad(forwardHalf(x.data(), n), 2, 15);
    const auto ref = inverseHalf(padded);
    Spectrum<double> mixed = padded;
    transformAxes(mixed, 4u, FftKind::Backward);
    SliceInverseFftProblem<double> p{padded.shape.n};
    const auto slices = p.runCpu(mixed);
    EXPECT_LT(relativeMaxError(slices.data(), ref.data(), int64_t(ref.size())), 1e-14);
    EXPECT_THROW(transformAxes(mixed, 1u, FftKind::Backward), std::invalid_argument);
}
