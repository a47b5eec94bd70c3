// color.threshold's vector kernel at AVX-512 width with VBMI (threshold_kernel.hpp): the AVX-512
// kernel, but each step's pixels are loaded by byte permutes straight into 16-bit lanes (Ice Lake,
// Zen 4 and later). Built with -mavx512vbmi on top of the AVX512_SKX set (CMakeLists.txt) and used
// only where the processor has both.
#define FOVEA_THRESHOLD_WIDTH 512
#define FOVEA_THRESHOLD_VBMI 1
#include "operators/color/threshold_kernel.hpp"

namespace fovea::ops {

// Built for another processor family, the unit says so and is never called.
bool threshold_avx512_vbmi_compiled() {
#if defined(FOVEA_THRESHOLD_BYTE_PERMUTE)
  return true;
#else
  return false;
#endif
}

int threshold_vectors_avx512_vbmi(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count,
                                  uint8_t* const* out) {
  return threshold_kernel(bgr, n, tests, count, out);
}

}  // namespace fovea::ops
