#pragma once
// Internal to libzoo_core's GRU (gru.cpp, gru_sequence.cpp, gru_projected.cpp,
// packed_step.cpp).
#include <cstdint>

#include <optional>
#include <vector>

#include <omp.h>
#include <torch/types.h>

#include "packed_gemm.h"
#include "records_grad.h"

namespace zoo::nn::internal {

// CPU rows with contiguous values ([R, n], stride 1 along a row).
inline bool cpu_rows(const torch::Tensor& t) {
  return t.device().is_cpu() && t.dim() == 2 && t.stride(1) == 1;
}
// A bias the fused kernels read: undefined, or a contiguous float CPU
// vector that records no gradient.
inline bool kernel_bias(const torch::Tensor& b) {
  return !b.defined() || (b.device().is_cpu() && b.scalar_type() == torch::kFloat &&
                          b.is_contiguous() && !records_grad(b));
}

// One thread for the products and gate passes of a recurrent loop whose
// steps are small (batch 1): waking the other threads for a [27, 128] x
// [128, 384] product costs more than it saves (GIRAFFE at batch 1: 6.3 ms
// with two threads, 4.7 ms with one). OpenBLAS and ATen's OpenMP loops read
// the calling thread's OpenMP thread count. Not for loops of packed steps
// (`applies` false): packed_step shares small steps out itself.
class SerialWhenSmall {
 public:
  explicit SerialWhenSmall(int64_t values_per_step, bool applies = true)
      : previous_(omp_get_max_threads()),
        active_(applies && values_per_step < 32768 && previous_ > 1) {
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

// W_hh [3H, H] packed for the fused step (packed_gemm.h), in bf16 inside a
// zoo::PrecisionScope of bf16 or bf16-recurrent (recurrent_products_bf16)
// and fp32 otherwise; nullopt
// where the kernels do not apply (no AVX-512, not a float CPU weight, H not
// a multiple of 16): the caller multiplies with LibTorch then.
std::optional<kernel::PackedMatrix> packed_recurrent_weight(const torch::Tensor& w_hh);
bool packed_recurrent_fits(const torch::Tensor& w_hh);  // whether the above packs it

// Whether packed_step takes these: CPU rows with contiguous values, gi
// float or bf16, h float, biases float and contiguous (or undefined), and
// none of them recording a gradient.
bool packed_step_fits(const torch::Tensor& gi, const torch::Tensor& h, const torch::Tensor& b_ih,
                      const torch::Tensor& b_hh);

// One GRU step, h' = cell(gi + b_ih, h W_hh^T + b_hh, h), with the product
// from the packed weight fused with the gates, its rows over the threads:
// into out [R, H] (rows out_stride apart), and r, z, n, gh_n + b_hh_n into
// saved [R, 4H] when given (for gru_sequence's backward). zero_state: h is
// known to be zeros (a sequence's first step), its product is skipped.
void packed_step(const torch::Tensor& gi, const torch::Tensor& h, const kernel::PackedMatrix& w,
                 const torch::Tensor& b_ih, const torch::Tensor& b_hh, float* out,
                 int64_t out_stride, float* saved = nullptr, bool zero_state = false);

// The last hidden state [R, H] of a GRU over x [R, T, I] from a zero
// state, for training: one autograd node that projects each step's input
// itself and sums every weight gradient step by step (gru_projected.cpp),
// so that no [T, R, 3H] input products or gradients are kept. w = w_ih,
// w_hh, b_ih, b_hh (torch's GRU); projected_fits says whether it applies
// (float CPU tensors, the packed kernels, H a multiple of 16).
bool projected_fits(const torch::Tensor& x, const std::vector<torch::Tensor>& w);
torch::Tensor gru_projected_last(const torch::Tensor& x, const std::vector<torch::Tensor>& w);
// The same state without autograd (w and x recording no gradient): each
// step's input projected a block of rows at a time inside the step, so
// that no [T, R, 3H] products are written to memory (named
// zoo::gru_projected in op profiles too). Where projected_fits.
torch::Tensor gru_projected_inference(const torch::Tensor& x, const std::vector<torch::Tensor>& w);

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
