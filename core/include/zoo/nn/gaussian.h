#pragma once
// The bivariate Gaussian pieces that several models share. This header
// includes torch; the SDK's other headers do not.
#include <torch/types.h>

namespace zoo::nn {

// Negative log likelihood of `error` (truth - mean) [..., 2] under a
// bivariate Gaussian with standard deviations `sigma` [..., 2] (> 0, same
// units as error) and correlation `rho` [...] (|rho| < 1); one value per
// leading index [...]:
//   log 2 pi + log sx + log sy + 1/2 log(1 - rho^2)
//   + (zx^2 + zy^2 - 2 rho zx zy) / (2 (1 - rho^2)),  z = error / sigma.
torch::Tensor bivariate_nll(const torch::Tensor& error, const torch::Tensor& sigma,
                            const torch::Tensor& rho);

// A network's raw 5 outputs [..., 5] in `scale` units -> the Gaussian
// [..., 5] = mu_x, mu_y (scale units), sigma_x, sigma_y = exp(clamped to
// [-10, 10]), rho = 0.999 tanh: the activation of Graves (2013) as Deo &
// Trivedi use it, with bounds that keep the NLL finite.
torch::Tensor bivariate_activation(const torch::Tensor& raw);

}  // namespace zoo::nn
