// Whether the renderers take their AVX2 loops: the CPU must have AVX2, and FSW_SIMD=0 in the
// environment turns them off. The portable loops compute the same values operation for
// operation (no FMA), so the switch changes speed, not images; tests compare both.
#pragma once

namespace fsw {

bool avx2Enabled();
// For tests: `on` takes effect only where the CPU has AVX2.
void setAvx2Enabled(bool on);

}  // namespace fsw
