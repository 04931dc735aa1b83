#pragma once
// The GRU cell's gate arithmetic in one pass over memory (internal to
// libzoo_core; gru.cpp calls it for inference). Torch-free: rows of raw
// floats or bf16 bit patterns.
#include <cstdint>

namespace zoo::nn::kernel {

// For each of `rows` rows, from the gate pre-activations gi = x W_ih^T + b_ih
// and gh = h W_hh^T + b_hh (3H values per row, torch's order r, z, n) and the
// hidden state h (H values); b_ih and b_hh, when given, are added here
// (then gi and gh are the products alone):
//   r = sigmoid(gi_r + gh_r), z = sigmoid(gi_z + gh_z),
//   n = tanh(gi_n + r gh_n),  out = n + z (h - n)      (= (1 - z) n + z h)
// Strides are per row, in elements; the 3H / H values of a row are contiguous.
struct GruRows {
  int64_t rows = 0, hidden = 0;
  const void* gi = nullptr;
  const void* gh = nullptr;
  int64_t gi_stride = 0, gh_stride = 0;
  bool bf16 = false;            // gi and gh hold bf16 bit patterns (uint16), else float
  const float* b_ih = nullptr;  // [3H] or null
  const float* b_hh = nullptr;  // [3H] or null
  const float* h = nullptr;     // gru_rows_packed: null for a zero state (its product skipped)
  int64_t h_stride = 0;
  float* out = nullptr;  // [rows, hidden], a row every out_stride values
  int64_t out_stride = 0;
  // For training (gru_sequence, gru_projected): when set, r, z, n and gh_n + b_hh_n of each
  // row are kept here, 4H values a row, a row every saved_stride values.
  float* saved = nullptr;
  int64_t saved_stride = 0;
  // gru_rows_packed only: a narrow fp32 input read in place instead of gi.
  // When x is set, gi = x W_ih^T is formed in the gate pass from the row's
  // `inputs` values (a row every x_stride) and w_ih_t = W_ih^T [inputs, 3H]
  // (rows contiguous), in the order of packed_gemm's tile (the same sums).
  const float* x = nullptr;
  int64_t x_stride = 0, inputs = 0;
  const float* w_ih_t = nullptr;
};
// Rows [begin, end) of `g` (gi given; x unset).
void gru_rows(const GruRows& g, int64_t begin, int64_t end);

// The GRU step's backward for rows [begin, end), from the values gru_rows
// saved (s = r, z, n, gh_n + b_hh_n) and the state h the step read:
//   dh = g_out + g_carry (either may be null: zeros)
//   da_n = dh (1 - z) (1 - n^2), da_z = dh (h - n) z (1 - z),
//   da_r = da_n (gh_n + b_hh_n) r (1 - r)
//   dgi = [da_r, da_z, da_n], dgh = [da_r, da_z, r da_n], dh_direct = dh z,
// and dgh's n part once more in dgh_n (the r and z parts equal dgi's: the
// caller keeps dgi and dgh_n for the weight gradient, dgh for one step).
// The gradient reaching h is dh_direct + dgh W_hh (a product, left to the
// caller). All float; strides per row in elements.
struct GruRowsGrad {
  int64_t rows = 0, hidden = 0;
  const float* g_out = nullptr;  // [rows, H] or null
  int64_t g_out_stride = 0;
  const float* g_carry = nullptr;  // [rows, H] contiguous, or null
  const float* saved = nullptr;    // [rows, 4H]
  int64_t saved_stride = 0;
  const float* h = nullptr;  // [rows, H]
  int64_t h_stride = 0;
  float* dgi = nullptr;  // [rows, 3H], a row every dgi_stride values
  int64_t dgi_stride = 0;
  float* dgh = nullptr;    // [rows, 3H] contiguous
  float* dgh_n = nullptr;  // [rows, H] contiguous; not written when bias_sums is set
  // When set, the biases' gradients summed over the rows instead of dgh_n:
  // bias_sums[0, 3H) += sum of dgi (b_ih's), [3H, 4H) += sum of dgh's n
  // part (b_hh's n; its r and z parts are b_ih's). Float [4H].
  float* bias_sums = nullptr;
  float* dh_direct = nullptr;  // [rows, H] contiguous
};
void gru_rows_backward(const GruRowsGrad& g, int64_t begin, int64_t end);

}  // namespace zoo::nn::kernel
