// Vectorised by the compiler: one variant of each loop per instruction set
// (x86-64-v4 = AVX-512 F/BW/DQ/VL, AVX2, baseline), picked at run time by
// zoo::cpu::features() (isa_variants.h; a plain "avx512f" variant read bf16
// gates at a third of the speed). exp is a range reduction and a degree-6 polynomial
// (relative error about 2e-7), so that the loops need no library call.
#include "gru_cell_kernel.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "isa_variants.h"

namespace zoo::nn::kernel {
namespace {

inline float exp_approx(float x) {
  x = x < -87.0f ? -87.0f : (x > 88.0f ? 88.0f : x);
  // x / ln 2 rounded to the nearest integer: adding 1.5 * 2^23 leaves no
  // fraction bits (round-to-nearest, as the FPU is by default).
  const float n = (x * 1.44269504f + 12582912.0f) - 12582912.0f;
  const float f = (x - n * 0.693145752f) - n * 1.42860677e-6f;  // x - n ln 2, |f| <= ln2 / 2
  float p = 1.0f / 720.0f;
  p = p * f + 1.0f / 120.0f;
  p = p * f + 1.0f / 24.0f;
  p = p * f + 1.0f / 6.0f;
  p = p * f + 0.5f;
  p = p * f + 1.0f;
  p = p * f + 1.0f;  // e^f
  // 2^n
  const int32_t bits = (static_cast<int32_t>(n) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}
inline float sigmoid(float x) {
  return 1.0f / (1.0f + exp_approx(-x));
}
inline float tanh_approx(float x) {
  return 2.0f / (1.0f + exp_approx(-2.0f * x)) - 1.0f;
}
inline float load(const float* p, int64_t i) {
  return p[i];
}
inline float load(const uint16_t* p, int64_t i) {  // bf16: the high half of a float
  const uint32_t bits = static_cast<uint32_t>(p[i]) << 16;
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// Save: keep r, z, n and gh_n + b_hh_n for the backward (four restrict
// pointers, so that the vectoriser needs no check that they do not overlap).
template <bool Save, class T>
__attribute__((always_inline)) inline void row(const T* __restrict gi, const T* __restrict gh,
                                               const float* __restrict bi,
                                               const float* __restrict bh,
                                               const float* __restrict h, float* __restrict out,
                                               float* __restrict s_r, float* __restrict s_z,
                                               float* __restrict s_n, float* __restrict s_ghn,
                                               int64_t H) {
  // The streams never overlap (the caller's buffers are distinct): without
  // this, the float loads and stores need more run-time alias checks than
  // GCC versions a loop for, and the loop stays scalar.
#pragma GCC ivdep
  for (int64_t j = 0; j < H; ++j) {
    const float r = sigmoid((load(gi, j) + bi[j]) + (load(gh, j) + bh[j]));
    const float z = sigmoid((load(gi, H + j) + bi[H + j]) + (load(gh, H + j) + bh[H + j]));
    const float ghn = load(gh, 2 * H + j) + bh[2 * H + j];
    const float n = tanh_approx((load(gi, 2 * H + j) + bi[2 * H + j]) + r * ghn);
    out[j] = n + z * (h[j] - n);
    if constexpr (Save) {
      s_r[j] = r, s_z[j] = z, s_n[j] = n, s_ghn[j] = ghn;
    }
  }
}

// Inlined into each clone below, so that it is compiled for its instruction
// set (a call would run the baseline code). Both biases are set (gru_rows).
template <class T>
__attribute__((always_inline)) inline void rows(const GruRows& g, int64_t begin, int64_t end) {
  const T* gi = static_cast<const T*>(g.gi);
  const T* gh = static_cast<const T*>(g.gh);
  const int64_t H = g.hidden;
  if (g.saved) {
    for (int64_t r = begin; r < end; ++r) {
      float* s = g.saved + r * g.saved_stride;
      row<true>(gi + r * g.gi_stride, gh + r * g.gh_stride, g.b_ih, g.b_hh, g.h + r * g.h_stride,
                g.out + r * g.out_stride, s, s + H, s + 2 * H, s + 3 * H, H);
    }
  } else {
    for (int64_t r = begin; r < end; ++r)
      row<false>(gi + r * g.gi_stride, gh + r * g.gh_stride, g.b_ih, g.b_hh, g.h + r * g.h_stride,
                 g.out + r * g.out_stride, nullptr, nullptr, nullptr, nullptr, H);
  }
}

// One variant per instruction set (isa_variants.h).
ZOO_ISA_VARIANTS(rows_f32, (const GruRows& g, int64_t begin, int64_t end),
                 rows<float>(g, begin, end))
ZOO_ISA_VARIANTS(rows_bf16, (const GruRows& g, int64_t begin, int64_t end),
                 rows<uint16_t>(g, begin, end))

}  // namespace

void gru_rows(const GruRows& in, int64_t begin, int64_t end) {
  // Absent biases are zeros (adding 0 changes no value).
  std::vector<float> zeros(in.b_ih && in.b_hh ? 0 : static_cast<std::size_t>(3 * in.hidden), 0.0f);
  GruRows g = in;
  if (g.out_stride == 0) g.out_stride = g.hidden;
  if (!g.b_ih) g.b_ih = zeros.data();
  if (!g.b_hh) g.b_hh = zeros.data();
  if (g.bf16)
    ZOO_ISA_CALL(rows_bf16, (g, begin, end));
  else
    ZOO_ISA_CALL(rows_f32, (g, begin, end));
}

}  // namespace zoo::nn::kernel
