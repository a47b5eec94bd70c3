// color.threshold's vector kernel at AVX2 width (threshold_kernel.hpp), 32 pixels a step. Built
// with -mavx2 on x86-64 (CMakeLists.txt) and used only where cv::checkHardwareSupport finds AVX2.
#define FOVEA_THRESHOLD_WIDTH 256
#include "operators/color/threshold_kernel.hpp"

namespace fovea::ops {

// Built for another processor family, the unit says so and is never called.
bool threshold_avx2_compiled() { return CV_SIMD256 != 0; }

int threshold_vectors_avx2(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count, uint8_t* const* out) {
  return threshold_kernel(bgr, n, tests, count, out);
}

}  // namespace fovea::ops
