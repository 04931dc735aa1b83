// The GRU step's backward (gru_cell_kernel.h, GruRowsGrad) in one pass over
// memory, vectorised by the compiler with one variant per instruction set
// as the forward is (gru_cell_kernel.cpp, isa_variants.h).
#include "gru_cell_kernel.h"
#include "isa_variants.h"

namespace zoo::nn::kernel {
namespace {

// Three gates' values of a row, each its own restrict pointer (so that the
// vectoriser needs no check that they do not overlap).
template <class T>
struct Gates {
  T* __restrict r;
  T* __restrict z;
  T* __restrict n;
};
template <class T>
Gates<T> gates(T* row, int64_t H) {
  return {row, row + H, row + 2 * H};
}

// Sums: add the row's bias gradients to sums (r, z, n of dgi, then dgh's
// n) instead of writing dgh_n.
template <bool Out, bool Carry, bool Sums>
__attribute__((always_inline)) inline void row(const float* __restrict g_out,
                                               const float* __restrict g_carry,
                                               Gates<const float> s, const float* __restrict ghn,
                                               const float* __restrict h, Gates<float> dgi,
                                               Gates<float> dgh, float* __restrict dgh_n,
                                               float* __restrict dh_direct, Gates<float> sums,
                                               float* __restrict sum_ghn, int64_t H) {
  // The streams never overlap (the caller's buffers are distinct): without
  // this, the float loads and stores need more run-time alias checks than
  // GCC versions a loop for, and the loop stays scalar.
#pragma GCC ivdep
  for (int64_t j = 0; j < H; ++j) {
    float dh = 0.0f;
    if constexpr (Out) dh += g_out[j];
    if constexpr (Carry) dh += g_carry[j];
    const float r = s.r[j], z = s.z[j], n = s.n[j];
    const float da_n = dh * (1.0f - z) * (1.0f - n * n);  // through n = tanh(a_n)
    const float da_z = dh * (h[j] - n) * z * (1.0f - z);  // through z = sigmoid(a_z)
    const float da_r = da_n * ghn[j] * r * (1.0f - r);    // a_n = gi_n + r gh_n
    dgi.r[j] = da_r, dgi.z[j] = da_z, dgi.n[j] = da_n;
    dgh.r[j] = da_r, dgh.z[j] = da_z, dgh.n[j] = r * da_n;
    if constexpr (Sums) {
      sums.r[j] += da_r, sums.z[j] += da_z, sums.n[j] += da_n, sum_ghn[j] += r * da_n;
    } else {
      dgh_n[j] = r * da_n;
    }
    dh_direct[j] = dh * z;  // h' = n + z (h - n)
  }
}

template <bool Out, bool Carry, bool Sums>
__attribute__((always_inline)) inline void rows(const GruRowsGrad& g, int64_t begin, int64_t end) {
  const int64_t H = g.hidden;
  const Gates<float> sums = Sums ? gates(g.bias_sums, H) : Gates<float>{nullptr, nullptr, nullptr};
  for (int64_t i = begin; i < end; ++i) {
    const float* s = g.saved + i * g.saved_stride;
    row<Out, Carry, Sums>(Out ? g.g_out + i * g.g_out_stride : nullptr,  // no offset of null
                          Carry ? g.g_carry + i * H : nullptr, gates(s, H), s + 3 * H,
                          g.h + i * g.h_stride, gates(g.dgi + i * g.dgi_stride, H),
                          gates(g.dgh + i * 3 * H, H), Sums ? nullptr : g.dgh_n + i * H,
                          g.dh_direct + i * H, sums, Sums ? g.bias_sums + 3 * H : nullptr, H);
  }
}

template <bool Sums>
__attribute__((always_inline)) inline void rows_of(const GruRowsGrad& g, int64_t begin,
                                                   int64_t end) {
  if (g.g_out && g.g_carry)
    rows<true, true, Sums>(g, begin, end);
  else if (g.g_out)
    rows<true, false, Sums>(g, begin, end);
  else if (g.g_carry)
    rows<false, true, Sums>(g, begin, end);
  else
    rows<false, false, Sums>(g, begin, end);
}

__attribute__((always_inline)) inline void rows_any(const GruRowsGrad& g, int64_t begin,
                                                    int64_t end) {
  if (g.bias_sums)
    rows_of<true>(g, begin, end);
  else
    rows_of<false>(g, begin, end);
}
// One variant per instruction set (isa_variants.h).
ZOO_ISA_VARIANTS(backward_rows, (const GruRowsGrad& g, int64_t begin, int64_t end),
                 rows_any(g, begin, end))

}  // namespace

void gru_rows_backward(const GruRowsGrad& g, int64_t begin, int64_t end) {
  ZOO_ISA_CALL(backward_rows, (g, begin, end));
}

}  // namespace zoo::nn::kernel
