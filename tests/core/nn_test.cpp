// zoo/nn/lstm.h against torch's own LSTM, and zoo/nn/gaussian.h against
// numbers worked out by hand.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include <zoo/nn/gaussian.h>
#include <zoo/nn/lstm.h>

TEST(LstmUnroll, EqualsTorchLstmFedTheSameInputAtEveryStep) {
  torch::manual_seed(5);
  torch::nn::LSTM lstm(torch::nn::LSTMOptions(4, 6).batch_first(true));
  auto x = torch::randn({3, 4});
  auto reference = std::get<0>(lstm(x.unsqueeze(1).expand({3, 7, 4}).contiguous()));  // [3, 7, 6]
  auto ours = zoo::nn::lstm_unroll(lstm, zoo::nn::lstm_input_gates(lstm, x), 7);
  EXPECT_EQ(ours.sizes(), (std::vector<int64_t>{3, 7, 6}));
  EXPECT_TRUE(torch::allclose(ours, reference, 1e-5, 1e-6));

  // Gradients reach the LSTM's own parameters.
  ours.sum().backward();
  for (const auto& p : lstm->parameters()) {
    ASSERT_TRUE(p.grad().defined());
    EXPECT_GT(p.grad().abs().sum().item<float>(), 0.0f);
  }
}

TEST(BivariateGaussian, NllMatchesHandComputedValues) {
  // Unit Gaussian at its mean: log 2 pi.
  auto zero = zoo::nn::bivariate_nll(torch::zeros({1, 2}), torch::ones({1, 2}), torch::zeros({1}));
  EXPECT_NEAR(zero.item<float>(), std::log(2.0 * M_PI), 1e-6);
  // error (1, 2), sigma (2, 1), rho 0.5: zx 0.5, zy 2, q = 0.25 + 4 - 1 = 3.25,
  // log 2pi + log 2 + 0.5 log 0.75 + 3.25 / 1.5.
  auto value = zoo::nn::bivariate_nll(torch::tensor({{1.0f, 2.0f}}), torch::tensor({{2.0f, 1.0f}}),
                                      torch::tensor({0.5f}));
  EXPECT_NEAR(value.item<float>(),
              std::log(2.0 * M_PI) + std::log(2.0) + 0.5 * std::log(0.75) + 3.25 / 1.5, 1e-5);
}

TEST(BivariateGaussian, ActivationBoundsSigmaAndRho) {
  auto raw = torch::tensor({{1.0f, -2.0f, 0.0f, 50.0f, 100.0f}, {0.0f, 0.0f, -50.0f, 1.0f, -3.0f}});
  auto g = zoo::nn::bivariate_activation(raw);
  EXPECT_TRUE(torch::equal(g.slice(-1, 0, 2), raw.slice(-1, 0, 2)));
  EXPECT_FLOAT_EQ(g[0][2].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(g[0][3].item<float>(), std::exp(10.0f));  // clamped
  EXPECT_FLOAT_EQ(g[1][2].item<float>(), std::exp(-10.0f));
  EXPECT_NEAR(g[0][4].item<float>(), 0.999f, 1e-6);
  EXPECT_NEAR(g[1][4].item<float>(), 0.999f * std::tanh(-3.0f), 1e-6);
}
