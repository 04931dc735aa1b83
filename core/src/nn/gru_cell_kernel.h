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
  const float* h = nullptr;
  int64_t h_stride = 0;
  float* out = nullptr;  // [rows, hidden], contiguous
};
// Rows [begin, end) of `g`.
void gru_rows(const GruRows& g, int64_t begin, int64_t end);

}  // namespace zoo::nn::kernel
