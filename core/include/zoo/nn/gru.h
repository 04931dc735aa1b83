#pragma once
// ProjectedGru: a single-layer GRU (torch's gate equations and gate order
// r, z, n) that projects the inputs of all time steps in one matrix product
// and loops only over the hidden-state product. With a constant input (a
// decoder fed the same code at every step) the input is projected once.
// This header includes torch; the SDK's other headers do not.
#include <cstdint>

#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>

namespace zoo::nn {

struct ProjectedGruImpl : torch::nn::Module {
  ProjectedGruImpl(int64_t input_size, int64_t hidden_size);

  struct Output {
    torch::Tensor outputs;  // [R, T, H] hidden state after each step
    torch::Tensor last;     // [R, H]    hidden state after the last step
  };
  // x [R, T, input_size], h0 [R, H] (zeros when undefined)
  Output forward(const torch::Tensor& x, const torch::Tensor& h0 = {});
  // The same input x [R, input_size] at each of `steps` steps -> [R, steps, H].
  Output unroll(const torch::Tensor& x, int64_t steps, const torch::Tensor& h0 = {});

  int64_t hidden_size;
  torch::Tensor weight_ih, weight_hh;  // [3H, input_size], [3H, H]
  torch::Tensor bias_ih, bias_hh;      // [3H]

 private:
  // gi(t) [R, 3H] for step t; the loop over the hidden-state product.
  template <class InputAt>
  Output run(int64_t rows, int64_t steps, const torch::Tensor& h0, InputAt input_at);
};
TORCH_MODULE(ProjectedGru);

}  // namespace zoo::nn
