#include "zoo/nn/lstm.h"

#include <vector>

#include <torch/torch.h>

#include "step_weight.h"

namespace zoo::nn {

torch::Tensor lstm_input_gates(const torch::nn::LSTM& lstm, const torch::Tensor& x) {
  const auto& p = lstm->named_parameters();
  return torch::addmm(p["bias_ih_l0"] + p["bias_hh_l0"], x, p["weight_ih_l0"].t());  // [R, 4H]
}

torch::Tensor lstm_unroll(const torch::nn::LSTM& lstm, const torch::Tensor& gates, int64_t steps) {
  const int64_t R = gates.size(0), H = lstm->options.hidden_size();
  auto w_hh = internal::step_weight(lstm->named_parameters()["weight_hh_l0"]);  // [H, 4H]
  auto h = torch::zeros({R, H}, gates.options());
  auto c = torch::zeros({R, H}, gates.options());
  std::vector<torch::Tensor> outputs;
  outputs.reserve(static_cast<std::size_t>(steps));
  for (int64_t t = 0; t < steps; ++t) {
    auto g = torch::addmm(gates, h, w_hh).chunk(4, -1);  // i, f, g, o: [R, H] each
    c = torch::sigmoid(g[1]) * c + torch::sigmoid(g[0]) * torch::tanh(g[2]);
    h = torch::sigmoid(g[3]) * torch::tanh(c);
    outputs.push_back(h);
  }
  return torch::stack(outputs, 1);  // [R, steps, H]
}

}  // namespace zoo::nn
