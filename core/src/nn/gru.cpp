#include "zoo/nn/gru.h"

#include <cmath>
#include <vector>

#include <torch/torch.h>

namespace zoo::nn {

ProjectedGruImpl::ProjectedGruImpl(int64_t input_size, int64_t hidden) : hidden_size(hidden) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(hidden));  // torch's default init
  auto uniform = [&](std::vector<int64_t> shape) {
    return torch::empty(shape).uniform_(-bound, bound);
  };
  weight_ih = register_parameter("weight_ih", uniform({3 * hidden, input_size}));
  weight_hh = register_parameter("weight_hh", uniform({3 * hidden, hidden}));
  bias_ih = register_parameter("bias_ih", uniform({3 * hidden}));
  bias_hh = register_parameter("bias_hh", uniform({3 * hidden}));
}

template <class InputAt>
ProjectedGruImpl::Output ProjectedGruImpl::run(int64_t rows, int64_t steps, const torch::Tensor& h0,
                                               InputAt input_at) {
  const int64_t H = hidden_size;
  torch::Tensor h = h0.defined() ? h0 : torch::zeros({rows, H}, weight_hh.options());
  std::vector<torch::Tensor> outputs;
  outputs.reserve(static_cast<std::size_t>(steps));
  auto w_hh = weight_hh.t();
  for (int64_t t = 0; t < steps; ++t) {
    const torch::Tensor& gi = input_at(t);     // [R, 3H]
    auto gh = torch::addmm(bias_hh, h, w_hh);  // [R, 3H]
    auto rz = torch::sigmoid(gi.narrow(1, 0, 2 * H) + gh.narrow(1, 0, 2 * H));
    auto r = rz.narrow(1, 0, H), z = rz.narrow(1, H, H);
    auto n = torch::tanh(gi.narrow(1, 2 * H, H) + r * gh.narrow(1, 2 * H, H));
    h = n + z * (h - n);  // (1 - z) n + z h
    outputs.push_back(h);
  }
  return {torch::stack(outputs, 1), h};  // [R, T, H], [R, H]
}

ProjectedGruImpl::Output ProjectedGruImpl::forward(const torch::Tensor& x,
                                                   const torch::Tensor& h0) {
  const int64_t R = x.size(0), T = x.size(1);
  auto gi = torch::addmm(bias_ih, x.reshape({R * T, x.size(2)}), weight_ih.t())
                .view({R, T, 3 * hidden_size});  // [R, T, 3H], one product for all steps
  std::vector<torch::Tensor> per_step = gi.unbind(1);
  return run(R, T, h0, [&](int64_t t) -> const torch::Tensor& { return per_step[t]; });
}

ProjectedGruImpl::Output ProjectedGruImpl::unroll(const torch::Tensor& x, int64_t steps,
                                                  const torch::Tensor& h0) {
  auto gi = torch::addmm(bias_ih, x, weight_ih.t());  // [R, 3H], once
  return run(x.size(0), steps, h0, [&](int64_t) -> const torch::Tensor& { return gi; });
}

}  // namespace zoo::nn
