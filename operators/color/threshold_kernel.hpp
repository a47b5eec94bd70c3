#pragma once
// The vector kernel of color.threshold (threshold.hpp), written once in OpenCV's universal
// intrinsics at the widest width of the translation unit that includes it: threshold.cpp (the
// baseline: SSE2 on x86-64, 16 pixels a step), threshold_avx2.cpp (-mavx2, 32),
// threshold_avx512.cpp (-mavx512bw, 64) and threshold_avx512_vbmi.cpp (the same with VBMI's byte
// permutes for loading, 64). The wide units are chosen at run time (cv::checkHardwareSupport), so
// the baseline build still runs on robots without AVX.
//
// Per pixel the shared terms are computed once: S = R+G+B, S−R, S−G (16 bit). Each bound then
// costs a saturating subtraction that is zero exactly when the pixel passes it, or-ed into the
// colour's "fail" word (plus a high multiply for an NCC bound); RGB channel bounds are tested the
// same way in 8 bit. One compare with zero per 8-bit vector makes the 0/255 mask. Absent NCC
// bounds (0, 65536) cost nothing: the kernel is instantiated per combination of bounds present.

#include <cstddef>
#include <cstdint>

// A wide unit sets FOVEA_THRESHOLD_WIDTH (256 or 512) before including this header. OpenCV's
// public headers enable their 256/512-bit intrinsics only inside OpenCV's own build, so where the
// compiler targets the instruction set the macros OpenCV's dispatcher would define are defined
// here; CV_CPU_DISPATCH_MODE puts those intrinsics in a namespace of their own (cv::hal_AVX2,
// cv::hal_AVX512_SKX), apart from the baseline unit's.
#if defined(FOVEA_THRESHOLD_WIDTH) && defined(__AVX2__)
#include <immintrin.h>
// GCC 12's own intrinsic headers trip -Wmaybe-uninitialized (their `__Y = __Y` placeholders).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#define CV_SSE3 1
#define CV_SSSE3 1
#define CV_SSE4_1 1
#define CV_SSE4_2 1
#define CV_AVX 1
#define CV_AVX2 1
#if FOVEA_THRESHOLD_WIDTH == 512 && defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__) && \
    defined(__AVX512DQ__) && defined(__AVX512CD__)
// The VBMI unit keeps OpenCV's intrinsics at the SKX level (OpenCV 4.6's VBMI-only three-channel
// v_load_deinterleave returns wrong bytes) but in a namespace of its own.
#if defined(FOVEA_THRESHOLD_VBMI) && defined(__AVX512VBMI__)
#define FOVEA_THRESHOLD_BYTE_PERMUTE 1
#define CV_CPU_DISPATCH_MODE AVX512_ICL
#else
#define CV_CPU_DISPATCH_MODE AVX512_SKX
#endif
#define CV_AVX_512F 1
#define CV_AVX512_COMMON 1
#define CV_AVX_512CD 1
#define CV_AVX512_SKX 1
#define CV_AVX_512VL 1
#define CV_AVX_512BW 1
#define CV_AVX_512DQ 1
#else
#define CV_CPU_DISPATCH_MODE AVX2
#endif
#endif

#include <opencv2/core/hal/intrin.hpp>

namespace fovea::ops {

// A colour test in the vector path's form; `present` flags say which bounds to evaluate.
struct VectorBounds {
  bool ncc = true;
  bool s_lo = false, s_hi = false, r_lo = false, r_hi = false, g_lo = false, g_hi = false;
  bool ch_lo[3] = {false, false, false}, ch_hi[3] = {false, false, false};  // R, G, B (rgb tests)
  uint16_t slo = 0, shi = 765;
  uint16_t c_rlo = 0, k_rhi = 0, c_glo = 0, k_ghi = 0;  // 65536 − lower bound, upper bound (≤ 65535)
  uint8_t lo[3] = {0, 0, 0}, hi[3] = {255, 255, 255};
};

// The kernels of each unit: pixels [0, n) of a BGR run in whole vectors, one mask row per test;
// each returns where it stopped (the caller finishes with a narrower kernel and the scalar
// reference). A unit built without its instruction set says so (…_compiled() = false).
int threshold_vectors_baseline(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count, uint8_t* const* out);
int threshold_vectors_avx2(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count, uint8_t* const* out);
int threshold_vectors_avx512(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count, uint8_t* const* out);
int threshold_vectors_avx512_vbmi(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count,
                                  uint8_t* const* out);
bool threshold_avx2_compiled();
bool threshold_avx512_compiled();
bool threshold_avx512_vbmi_compiled();

// Internal linkage on purpose: every unit gets its own copy, compiled for its instruction set, and
// the linker can never hand one unit's AVX code to another.
namespace {

#if CV_SIMD
// One step's pixels: the channels (8 bit) and, in two 16-bit halves, R, G, S = R+G+B, S−R, S−G.
struct StepPixels {
  cv::v_uint8 ch[3];  // R, G, B
  cv::v_uint16 r[2], g[2], s[2], sr[2], sg[2];
};

// A test's bounds broadcast to the unit's vector width. `shape` = the NCC bounds present (bit 0
// r ≥ lo, 1 r ≤ hi, 2 g ≥ lo, 3 g ≤ hi), or 16 for an rgb test.
struct WideBounds {
  const VectorBounds* t = nullptr;
  int shape = 0;
  cv::v_uint16 slo, shi, c_rlo, k_rhi, c_glo, k_ghi;
  cv::v_uint8 lo[3], hi[3];
  void set(const VectorBounds& b) {
    using namespace cv;
    t = &b;
    shape = b.ncc ? int{b.r_lo} | int{b.r_hi} << 1 | int{b.g_lo} << 2 | int{b.g_hi} << 3 : 16;
    // An absent lower intensity bound is 0, which no pixel fails: evaluated without a branch.
    slo = vx_setall_u16(b.s_lo ? b.slo : 0), shi = vx_setall_u16(b.shi);
    c_rlo = vx_setall_u16(b.c_rlo), k_rhi = vx_setall_u16(b.k_rhi);
    c_glo = vx_setall_u16(b.c_glo), k_ghi = vx_setall_u16(b.k_ghi);
    for (int i = 0; i < 3; ++i) lo[i] = vx_setall_u8(b.lo[i]), hi[i] = vx_setall_u8(b.hi[i]);
  }
};

// Non-zero in the lanes of half h that fail the 16-bit bounds. The subtractions saturate at 0:
// a − b is zero exactly when a ≤ b. NCC: r ≥ lo ⇔ S − R ≤ ⌊(65536 − k)·S / 65536⌋, r ≤ hi ⇔
// R ≤ ⌊k·S / 65536⌋ (threshold.hpp). kShape is known at compile time, so an absent bound costs
// nothing.
template <int kShape>
cv::v_uint16 fails(const WideBounds& w, const StepPixels& p, int h) {
  using namespace cv;
  const v_uint16& S = p.s[h];
  v_uint16 f = w.slo - S;
  if (w.t->s_hi) f = f | (S - w.shi);
  if constexpr ((kShape & 1) != 0) f = f | (p.sr[h] - v_mul_hi(S, w.c_rlo));
  if constexpr ((kShape & 2) != 0) f = f | (p.r[h] - v_mul_hi(S, w.k_rhi));
  if constexpr ((kShape & 4) != 0) f = f | (p.sg[h] - v_mul_hi(S, w.c_glo));
  if constexpr ((kShape & 8) != 0) f = f | (p.g[h] - v_mul_hi(S, w.k_ghi));
  return f;
}

// 0xFF where the pixel has the colour. The unsigned pack saturates: a non-zero fail word stays
// non-zero.
template <int kShape>
cv::v_uint8 ncc_mask(const WideBounds& w, const StepPixels& p) {
  return cv::v_pack(fails<kShape>(w, p, 0), fails<kShape>(w, p, 1)) == cv::vx_setzero_u8();
}

// The same for an rgb test: intensity in 16 bit, the channel bounds in 8 bit.
cv::v_uint8 rgb_mask(const WideBounds& w, const StepPixels& p) {
  using namespace cv;
  v_uint8 f = v_pack(fails<0>(w, p, 0), fails<0>(w, p, 1));
  for (int i = 0; i < 3; ++i) {
    if (w.t->ch_lo[i]) f = f | (w.lo[i] - p.ch[i]);
    if (w.t->ch_hi[i]) f = f | (p.ch[i] - w.hi[i]);
  }
  return f == vx_setzero_u8();
}

cv::v_uint8 color_mask(const WideBounds& w, const StepPixels& p) {
  switch (w.shape) {
    case 0: return ncc_mask<0>(w, p);
    case 1: return ncc_mask<1>(w, p);
    case 2: return ncc_mask<2>(w, p);
    case 3: return ncc_mask<3>(w, p);
    case 4: return ncc_mask<4>(w, p);
    case 5: return ncc_mask<5>(w, p);
    case 6: return ncc_mask<6>(w, p);
    case 7: return ncc_mask<7>(w, p);
    case 8: return ncc_mask<8>(w, p);
    case 9: return ncc_mask<9>(w, p);
    case 10: return ncc_mask<10>(w, p);
    case 11: return ncc_mask<11>(w, p);
    case 12: return ncc_mask<12>(w, p);
    case 13: return ncc_mask<13>(w, p);
    case 14: return ncc_mask<14>(w, p);
    case 15: return ncc_mask<15>(w, p);
    default: return rgb_mask(w, p);
  }
}

// Loads one step's pixels. The 8-bit channels are needed by rgb tests only.
struct StepLoader {
#if defined(FOVEA_THRESHOLD_BYTE_PERMUTE)
  // With VBMI a byte permute over two registers picks one channel of 32 pixels straight into the
  // low bytes of 16-bit lanes (the high bytes zeroed by the mask): six permutes give R, G, B in
  // 16 bit, where deinterleaving to 8 bit and widening took about twenty instructions. That is
  // the fixed cost of every step, so it is most of the cost of a graph asking for one colour.
  __m512i index[3][2];  // [B, G, R][half]: byte 2j = byte 3j + channel (+ 32 for the second half)
  explicit StepLoader(bool channels8) : channels8_(channels8) {
    for (int c = 0; c < 3; ++c)
      for (int h = 0; h < 2; ++h) {
        alignas(64) uint8_t bytes[64] = {};
        for (int j = 0; j < 32; ++j) bytes[2 * j] = static_cast<uint8_t>(3 * j + c + 32 * h);
        index[c][h] = _mm512_load_si512(bytes);
      }
  }
  void load(const uint8_t* bgr, StepPixels& p, cv::v_uint16 (&b)[2]) const {
    using namespace cv;
    constexpr __mmask64 kLowBytes = 0x5555555555555555ULL;
    const __m512i v0 = _mm512_loadu_si512(bgr), v1 = _mm512_loadu_si512(bgr + 64), v2 = _mm512_loadu_si512(bgr + 128);
    b[0] = v_uint16(_mm512_maskz_permutex2var_epi8(kLowBytes, v0, index[0][0], v1));
    b[1] = v_uint16(_mm512_maskz_permutex2var_epi8(kLowBytes, v1, index[0][1], v2));
    p.g[0] = v_uint16(_mm512_maskz_permutex2var_epi8(kLowBytes, v0, index[1][0], v1));
    p.g[1] = v_uint16(_mm512_maskz_permutex2var_epi8(kLowBytes, v1, index[1][1], v2));
    p.r[0] = v_uint16(_mm512_maskz_permutex2var_epi8(kLowBytes, v0, index[2][0], v1));
    p.r[1] = v_uint16(_mm512_maskz_permutex2var_epi8(kLowBytes, v1, index[2][1], v2));
    if (channels8_) p.ch[0] = v_pack(p.r[0], p.r[1]), p.ch[1] = v_pack(p.g[0], p.g[1]), p.ch[2] = v_pack(b[0], b[1]);
  }

 private:
  bool channels8_;
#else
  explicit StepLoader(bool) {}
  void load(const uint8_t* bgr, StepPixels& p, cv::v_uint16 (&b)[2]) const {
    using namespace cv;
    v_load_deinterleave(bgr, p.ch[2], p.ch[1], p.ch[0]);
    v_expand(p.ch[0], p.r[0], p.r[1]);
    v_expand(p.ch[1], p.g[0], p.g[1]);
    v_expand(p.ch[2], b[0], b[1]);
  }
#endif
};
#endif

[[maybe_unused]] int threshold_kernel(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count,
                                      uint8_t* const* out) {
#if CV_SIMD
  using namespace cv;
  constexpr int kLanes = v_uint8::nlanes;
  if (n < kLanes || count == 0) return 0;
  constexpr size_t kChunk = 16;  // tests per pass over the run (a table has 13 colours)
  int done = 0;
  for (size_t c0 = 0; c0 < count; c0 += kChunk) {
    const size_t m = count - c0 < kChunk ? count - c0 : kChunk;
    WideBounds w[kChunk];
    bool rgb = false;
    for (size_t c = 0; c < m; ++c) w[c].set(tests[c0 + c]), rgb = rgb || !tests[c0 + c].ncc;
    const StepLoader loader(rgb);
    int x = 0;
    for (; x + kLanes <= n; x += kLanes) {
      StepPixels p;
      v_uint16 b[2];
      loader.load(bgr + 3 * x, p, b);
      for (int h = 0; h < 2; ++h) p.s[h] = p.r[h] + p.g[h] + b[h], p.sr[h] = p.s[h] - p.r[h], p.sg[h] = p.s[h] - p.g[h];
      for (size_t c = 0; c < m; ++c) v_store(out[c0 + c] + x, color_mask(w[c], p));
    }
    done = x;
  }
  vx_cleanup();
  return done;
#else
  (void)bgr, (void)n, (void)tests, (void)count, (void)out;
  return 0;
#endif
}

}  // namespace
}  // namespace fovea::ops
