// clFFT, linked privately into fsw (the FFT plans of the Fourier pipeline build on it).
#pragma once
#include <string>

namespace fsw::opencl {

// "2.12.2": the version of the clFFT library fsw is linked against.
std::string clfftVersion();

}  // namespace fsw::opencl
