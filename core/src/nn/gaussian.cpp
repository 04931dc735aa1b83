#include "zoo/nn/gaussian.h"

#include <cmath>

#include <torch/torch.h>

namespace zoo::nn {

torch::Tensor bivariate_nll(const torch::Tensor& error, const torch::Tensor& sigma,
                            const torch::Tensor& rho) {
  auto one_minus_rho2 = 1.0 - rho.pow(2);  // [...]
  auto zx = error.select(-1, 0) / sigma.select(-1, 0);
  auto zy = error.select(-1, 1) / sigma.select(-1, 1);
  auto q = zx.pow(2) + zy.pow(2) - 2.0 * rho * zx * zy;  // [...]
  return std::log(2.0 * M_PI) + sigma.log().sum(-1) + 0.5 * one_minus_rho2.log() +
         q / (2.0 * one_minus_rho2);
}

torch::Tensor bivariate_activation(const torch::Tensor& raw) {
  return torch::cat({raw.slice(-1, 0, 2), raw.slice(-1, 2, 4).clamp(-10.0, 10.0).exp(),
                     0.999 * torch::tanh(raw.slice(-1, 4, 5))},
                    -1);  // [..., 5]
}

}  // namespace zoo::nn
