// zeroPad and crop along one axis of a dense 3D spectrum.
#include "spectral/resize.hpp"

#include <algorithm>
#include <string>

namespace fsw::spectral {

namespace {

// A stored array seen as lines along `axis`: element (i, q, o) at i + inner (q + len o).
struct Lines {
    int64_t inner = 1, outer = 1;
};

Lines linesOf(const Dims3& stored, int axis) {
    Lines l;
    for (int a = 0; a < axis; ++a) l.inner *= stored[a];
    for (int a = axis + 1; a < 3; ++a) l.outer *= stored[a];
    return l;
}

void checkResize(const void* in, const void* out, const SpectrumShape& shape, int axis, int64_t m,
                 bool pad) {
    checkShape(shape, axis);
    const int64_t n = shape.n[axis];
    if (pad ? m < n : (m > n || m < 1))
        throw std::invalid_argument(std::string(pad ? "zeroPad" : "crop") + ": length " +
                                    std::to_string(n) + " -> " + std::to_string(m));
    if (in == out) throw std::invalid_argument("zeroPad/crop: cannot work in place");
}

}  // namespace

template <typename T>
void zeroPad(const std::complex<T>* in, const SpectrumShape& shape, int axis, int64_t m,
             std::complex<T>* out) {
    checkResize(in, out, shape, axis, m, true);
    const int64_t n = shape.n[axis];
    const Layout layout = shape.axisLayout(axis);
    const Dims3 sin = shape.stored(), sout = shape.withLength(axis, m).stored();
    const Lines l = linesOf(sin, axis);
    const int64_t lenIn = sin[axis], lenOut = sout[axis];
    if (m == n) {
        std::copy(in, in + shape.storedSize(), out);
        return;
    }
    const double scale = double(m) / double(n);
    for (int64_t o = 0; o < l.outer; ++o)
        for (int64_t q = 0; q < lenOut; ++q) {
            const PadSource s = padSource(q, n, m, layout);
            std::complex<T>* dst = out + l.inner * (q + lenOut * o);
            if (s.bin < 0) {
                std::fill(dst, dst + l.inner, std::complex<T>(0));
                continue;
            }
            const T w = T(s.weight * scale);
            const std::complex<T>* src = in + l.inner * (s.bin + lenIn * o);
            for (int64_t i = 0; i < l.inner; ++i) dst[i] = w * src[i];
        }
}

template <typename T>
void crop(const std::complex<T>* in, const SpectrumShape& shape, int axis, int64_t m,
          std::complex<T>* out) {
    checkResize(in, out, shape, axis, m, false);
    const int64_t n = shape.n[axis];
    const Layout layout = shape.axisLayout(axis);
    const Dims3 sin = shape.stored(), sout = shape.withLength(axis, m).stored();
    const Lines l = linesOf(sin, axis);
    const int64_t lenIn = sin[axis], lenOut = sout[axis];
    if (m == n) {
        std::copy(in, in + shape.storedSize(), out);
        return;
    }
    const T scale = T(double(m) / double(n));
    for (int64_t o = 0; o < l.outer; ++o)
        for (int64_t q = 0; q < lenOut; ++q) {
            const CropSource s = cropSource(q, n, m, layout);
            std::complex<T>* dst = out + l.inner * (q + lenOut * o);
            const std::complex<T>* src = in + l.inner * (s.bin + lenIn * o);
            if (s.foldBin < 0) {
                for (int64_t i = 0; i < l.inner; ++i) dst[i] = scale * src[i];
            } else if (!s.foldMirrored) {
                const std::complex<T>* partner = in + l.inner * (s.foldBin + lenIn * o);
                for (int64_t i = 0; i < l.inner; ++i) dst[i] = scale * (src[i] + partner[i]);
            } else {
                // Halved axis 0 (inner == 1): the partner of (m/2, k1, k2) is the conjugate of
                // (m/2, -k1, -k2).
                const int64_t n1 = shape.n[1], n2 = shape.n[2];
                const int64_t k1 = o % n1, k2 = o / n1;
                const int64_t mirror = binIndex(-k1, n1) + n1 * binIndex(-k2, n2);
                dst[0] = scale * (src[0] + std::conj(in[s.foldBin + lenIn * mirror]));
            }
        }
}

template <typename T>
Spectrum<T> zeroPad(const Spectrum<T>& in, int axis, int64_t m) {
    checkShape(in.shape, axis);
    Spectrum<T> out(in.shape.withLength(axis, m));
    zeroPad(in.ptr(), in.shape, axis, m, out.ptr());
    return out;
}

template <typename T>
Spectrum<T> crop(const Spectrum<T>& in, int axis, int64_t m) {
    checkShape(in.shape, axis);
    Spectrum<T> out(in.shape.withLength(axis, m));
    crop(in.ptr(), in.shape, axis, m, out.ptr());
    return out;
}

template <typename T>
Spectrum<T> resize(const Spectrum<T>& in, const Dims3& m) {
    Spectrum<T> cur = in;
    for (int a = 0; a < 3; ++a) {
        if (m[a] > cur.shape.n[a])
            cur = zeroPad(cur, a, m[a]);
        else if (m[a] < cur.shape.n[a])
            cur = crop(cur, a, m[a]);
    }
    return cur;
}

#define FSW_SPECTRAL_INSTANTIATE(T)                                                      \
    template void zeroPad<T>(const std::complex<T>*, const SpectrumShape&, int, int64_t, \
                             std::complex<T>*);                                          \
    template void crop<T>(const std::complex<T>*, const SpectrumShape&, int, int64_t,    \
                          std::complex<T>*);                                             \
    template Spectrum<T> zeroPad<T>(const Spectrum<T>&, int, int64_t);                   \
    template Spectrum<T> crop<T>(const Spectrum<T>&, int, int64_t);                      \
    template Spectrum<T> resize<T>(const Spectrum<T>&, const Dims3&);
FSW_SPECTRAL_INSTANTIATE(float)
FSW_SPECTRAL_INSTANTIATE(double)
#undef FSW_SPECTRAL_INSTANTIATE

}  // namespace fsw::spectral
