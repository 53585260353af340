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

}  // namespace fsw::spectral
