// FFT-friendly lengths: numbers whose prime factors are all small (FFTW is fastest on
// 2^a 3^b 5^c 7^d; clFFT supports only 13-smooth lengths).
#pragma once
#include <cstdint>

namespace fsw::spectral {

// Whether every prime factor of n (n >= 1) is <= maxPrime.
constexpr bool isSmooth(int64_t n, int64_t maxPrime = 7) {
    if (n < 1) return false;
    for (int64_t p = 2; p <= maxPrime && n > 1; ++p)
        while (n % p == 0) n /= p;
    return n == 1;
}

// The smallest maxPrime-smooth length >= n (n >= 1).
constexpr int64_t nextSmooth(int64_t n, int64_t maxPrime = 7) {
    if (n < 1) n = 1;
    while (!isSmooth(n, maxPrime)) ++n;
    return n;
}

// The FFT length the pipelines use for at least n samples: the smallest even 5-smooth
// length >= n (odd or 7-smooth lengths such as 525 = 3 5^2 7 cost FFTW 3-4x more than the
// nearby 540 = 2^2 3^3 5 on this kind of machine; 5-smooth lengths are also fine for clFFT).
// Below 8 any 5-smooth length.
constexpr int64_t fftLength(int64_t n) {
    if (n < 1) n = 1;
    while (!isSmooth(n, 5) || (n >= 8 && n % 2 != 0)) ++n;
    return n;
}

}  // namespace fsw::spectral
