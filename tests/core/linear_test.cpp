// zoo::nn::linear (core/src/nn/linear.cpp) against torch's Linear: the
// same outputs and gradients of x, W and b on the packed kernels (large
// fp32 products), with and without a bias, through leading dimensions; and
// exactly torch's result where it does not take them (small, autocast).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/linear.h>
#include <zoo/precision.h>

#include "../../core/src/nn/packed_gemm.h"

namespace {

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

TEST(Linear, EqualsTorchsLinearAndItsGradientsOnLargeProducts) {
  torch::manual_seed(31);
  for (bool bias : {true, false}) {
    torch::nn::Linear layer(torch::nn::LinearOptions(64, 130).bias(bias));
    auto x = torch::randn({3, 200, 64});  // 600 rows x 64 x 130: the packed kernels' size
    auto up = torch::randn({3, 200, 130});
    auto x1 = x.clone().requires_grad_(), x2 = x.clone().requires_grad_();
    auto ours = zoo::nn::linear(*layer, x1);
    ASSERT_EQ(ours.sizes(), (std::vector<int64_t>{3, 200, 130}));
    if (zoo::nn::kernel::packed_products_supported(false)) {  // the view of the packed product
      const auto& edge = ours.grad_fn()->next_edges().at(0);
      EXPECT_NE(edge.function->name().find("PackedLinear"), std::string::npos)
          << edge.function->name();
    }
    (ours.relu() * up).sum().backward();
    auto grads = [&] {
      std::vector<torch::Tensor> g{layer->weight.grad().clone()};
      if (bias) g.push_back(layer->bias.grad().clone());
      for (auto& p : layer->parameters())
        p.mutable_grad() = torch::Tensor();
      return g;
    };
    auto ours_grads = grads();
    auto theirs = layer(x2);
    (theirs.relu() * up).sum().backward();
    auto their_grads = grads();
    EXPECT_LT(max_diff(ours, theirs), 1e-5) << bias;
    EXPECT_LT(max_diff(x1.grad(), x2.grad()), 1e-4) << bias;
    for (std::size_t i = 0; i < ours_grads.size(); ++i)
      EXPECT_LT(max_diff(ours_grads[i], their_grads[i]), 1e-3) << bias << " " << i;
    // Without autograd: the same values as with it.
    torch::NoGradGuard no_grad;
    EXPECT_LT(max_diff(zoo::nn::linear(*layer, x), ours.detach()), 1e-6) << bias;
  }
}

TEST(Linear, IsTorchsLinearForSmallProductsAndUnderAutocast) {
  torch::manual_seed(32);
  torch::nn::Linear layer(64, 130);
  torch::NoGradGuard no_grad;
  auto small = torch::randn({10, 64});
  EXPECT_TRUE(zoo::nn::linear(*layer, small).equal(layer(small)));
  auto large = torch::randn({600, 64});
  zoo::PrecisionScope bf16(zoo::Precision::kBFloat16);
  auto ours = zoo::nn::linear(*layer, large);
  EXPECT_EQ(ours.scalar_type(), layer(large).scalar_type());
  EXPECT_TRUE(ours.equal(layer(large)));
}

}  // namespace
