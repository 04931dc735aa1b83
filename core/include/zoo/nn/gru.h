#pragma once
// ProjectedGru: a single-layer GRU (torch's gate equations and gate order
// r, z, n) that projects the inputs of all time steps in one matrix product
// and loops only over the hidden-state product. With a constant input (a
// decoder fed the same code at every step) the input is projected once.
// This header includes torch; the SDK's other headers do not.
#include <cstdint>

#include <torch/nn/module.h>
#include <torch/nn/modules/rnn.h>
#include <torch/nn/pimpl.h>

namespace zoo::nn {

// One GRU step from the gate pre-activations gi = x W_ih^T + b_ih and
// gh = h W_hh^T + b_hh ([R, 3H] each, gates r, z, n) and h [R, H]:
// r = s(gi_r + gh_r), z = s(gi_z + gh_z), n = tanh(gi_n + r gh_n),
// h' = (1 - z) n + z h -> [R, H]. b_ih, b_hh [3H], when given, are added to
// gi and gh here (gi, gh then the products alone: no bias copied into every
// row first, as addmm does). When no gradient is recorded (inference) the
// gate arithmetic is one fused pass over memory (float or bf16 gates);
// otherwise, for autograd, the same equations as torch ops. The two agree
// to about 1e-6.
torch::Tensor gru_cell(const torch::Tensor& gi, const torch::Tensor& gh, const torch::Tensor& h,
                       const torch::Tensor& b_ih = {}, const torch::Tensor& b_hh = {});

// The last hidden state [R, H] of a one-layer, one-direction, batch-first
// torch GRU over x [R, T, I] from a zero state: std::get<1>(gru(x))[-1].
// Without autograd: the inputs projected in one product (step by step when
// that is over 16 MB), then one fused step a step (the packed AVX-512 step
// of core/src/nn/packed_step.cpp where the CPU has it, else gru_cell); with
// autograd one node over all steps (core/src/nn/gru_projected.cpp, or
// gru_sequence.cpp). The parameters and checkpoints are the GRU's own.
torch::Tensor gru_last_hidden(torch::nn::GRUImpl& gru, const torch::Tensor& x);

struct ProjectedGruImpl : torch::nn::Module {
  ProjectedGruImpl(int64_t input_size, int64_t hidden_size);

  struct Output {
    // [R, T, H] hidden state after each step. Without autograd (the packed
    // steps) a view of time-major storage: outputs.transpose(0, 1) is a
    // contiguous [T, R, H], each step's rows side by side (rows T H apart
    // alias in the caches). zoo::nn::linear_relu_linear reads it in place.
    torch::Tensor outputs;
    torch::Tensor last;  // [R, H]    hidden state after the last step
  };
  // x [R, T, input_size], h0 [R, H] (zeros when undefined)
  Output forward(const torch::Tensor& x, const torch::Tensor& h0 = {});
  // The same input x [R, input_size] at each of `steps` steps -> [R, steps, H].
  Output unroll(const torch::Tensor& x, int64_t steps, const torch::Tensor& h0 = {});

  int64_t hidden_size;
  torch::Tensor weight_ih, weight_hh;  // [3H, input_size], [3H, H]
  torch::Tensor bias_ih, bias_hh;      // [3H]

 private:
  // The loop over the hidden-state product from the input products
  // gi [T, R, 3H] (time-major, b_ih included; expanded for unroll).
  Output run(const torch::Tensor& gi, const torch::Tensor& h0);
};
TORCH_MODULE(ProjectedGru);

}  // namespace zoo::nn
