// The AVX2 switch (util/simd.hpp) in tests: restored at the end of a scope.
#pragma once
#include "util/simd.hpp"

namespace fsw::test {

struct Avx2Switch {
    bool saved = avx2Enabled();
    ~Avx2Switch() { setAvx2Enabled(saved); }
};

// Whether this CPU has AVX2 (FSW_SIMD aside).
inline bool cpuHasAvx2() {
    Avx2Switch keep;
    setAvx2Enabled(true);
    return avx2Enabled();
}

}  // namespace fsw::test
