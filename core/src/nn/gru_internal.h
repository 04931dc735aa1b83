#pragma once
// Internal to libzoo_core's GRU (gru.cpp, gru_sequence.cpp).
#include <cstdint>

#include <omp.h>
#include <torch/types.h>

namespace zoo::nn::internal {

// One thread for the products and gate passes of a recurrent loop whose
// steps are small (batch 1): waking the other threads for a [27, 128] x
// [128, 384] product costs more than it saves (GIRAFFE at batch 1: 6.3 ms
// with two threads, 4.7 ms with one). OpenBLAS and ATen's OpenMP loops read
// the calling thread's OpenMP thread count.
class SerialWhenSmall {
 public:
  explicit SerialWhenSmall(int64_t values_per_step)
      : previous_(omp_get_max_threads()), active_(values_per_step < 32768 && previous_ > 1) {
    if (active_) omp_set_num_threads(1);
  }
  ~SerialWhenSmall() {
    if (active_) omp_set_num_threads(previous_);
  }
  SerialWhenSmall(const SerialWhenSmall&) = delete;
  SerialWhenSmall& operator=(const SerialWhenSmall&) = delete;

 private:
  int previous_;
  bool active_;
};

// Whether gru_sequence takes these: CPU tensors, gi [T, R, 3H] float or
// bf16 with contiguous gate values, float h0 [R, H], w_hh [3H, H], b_hh [3H].
bool sequence_fits(const torch::Tensor& gi, const torch::Tensor& h0, const torch::Tensor& w_hh,
                   const torch::Tensor& b_hh);

// The hidden states all = hs [T, R, H] of the GRU recurrence
//   h_t = cell(gi[t], h_{t-1} W_hh^T + b_hh, h_{t-1}),  h_{-1} = h0,
// with gi the input products (b_ih included). Time-major, so that each
// step reads and writes blocks of memory rather than rows T apart (which
// cost a TLB miss each: 2-4x slower at RHINO's 11520 rows). Differentiable in gi, h0,
// w_hh and b_hh through one autograd node: the forward keeps r, z, n and
// gh_n per step (fused, gru_cell_kernel.h), the backward runs through time
// with one fused pass and one [R, 3H] x [3H, H] product a step, and the
// weight gradient is one product over all steps (torch's GRU makes one a
// step). Products in the forward follow autocast; the backward is float.
// and last = hs[T - 1] [R, H] (read only one of the two where that is all
// a caller needs: the other then costs no gradient).
struct SequenceOutput {
  torch::Tensor all, last;
};
SequenceOutput gru_sequence(const torch::Tensor& gi, const torch::Tensor& h0,
                            const torch::Tensor& w_hh, const torch::Tensor& b_hh);

}  // namespace zoo::nn::internal
