// color.threshold's vector kernel at AVX-512 width (threshold_kernel.hpp), 64 pixels a step.
// Built with -mavx512bw and the rest of OpenCV's AVX512_SKX set (F, CD, DQ, VL) on x86-64
// (CMakeLists.txt) and used only where cv::checkHardwareSupport(CV_CPU_AVX512_SKX) holds.
#define FOVEA_THRESHOLD_WIDTH 512
#include "operators/color/threshold_kernel.hpp"

namespace fovea::ops {

// Built for another processor family, the unit says so and is never called.
bool threshold_avx512_compiled() { return CV_SIMD512 != 0; }

int threshold_vectors_avx512(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count, uint8_t* const* out) {
  return threshold_kernel(bgr, n, tests, count, out);
}

}  // namespace fovea::ops
