// zoo::nn::linear (core/src/nn/linear.cpp) against torch's Linear: the
// same outputs and gradients of x, W and b on oneDNN's products (large
// fp32 products), with and without a bias, through leading dimensions; and
// exactly torch's result where it does not take them (tiny, autocast,
// ZOO_KERNELS=torch).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/linear.h>
#include <zoo/precision.h>

#include <zoo/cpu.h>
#include "ops_run.h"

namespace {

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

// On one thread and on two.
TEST(Linear, EqualsTorchsLinearAndItsGradientsOnLargeProducts) {
  torch::manual_seed(31);
  const int threads = at::get_num_threads();
  const bool onednn = zoo::cpu::features().zoo_kernels;
  for (int t : {1, 2})
    for (bool bias : {true, false}) {
      SCOPED_TRACE(std::to_string(t) + " threads");
      at::set_num_threads(t);
      torch::nn::Linear layer(torch::nn::LinearOptions(64, 130).bias(bias));
      auto x = torch::randn({3, 201, 64});  // 603 rows x 64 x 130: oneDNN's size
      auto up = torch::randn({3, 201, 130});
      auto x1 = x.clone().requires_grad_(), x2 = x.clone().requires_grad_();
      auto ours = zoo::nn::linear(*layer, x1);
      ASSERT_EQ(ours.sizes(), (std::vector<int64_t>{3, 201, 130}));
      if (onednn) {  // the view of oneDNN's product
        const auto& edge = ours.grad_fn()->next_edges().at(0);
        EXPECT_NE(edge.function->name().find("OneDnnLinear"), std::string::npos)
            << edge.function->name();
      }
      const auto ops = zoo::testing::ops_run([&] { (ours.relu() * up).sum().backward(); });
      EXPECT_EQ(ops.count("zoo::onednn_mm"), onednn ? 1u : 0u);  // dx and dW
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
  at::set_num_threads(threads);
}

// Without autograd: a tiny product is torch's own; a few rows (< 16) of a
// large weight or 16 rows and more run on oneDNN; under autocast torch's
// again. With autograd, 100 rows stay torch's (OneDnnLinear from 256).
TEST(Linear, PicksItsKernelBySizeAndIsTorchsUnderAutocast) {
  torch::manual_seed(32);
  const bool onednn = zoo::cpu::features().zoo_kernels;
  torch::nn::Linear layer(64, 130), tiny(8, 4);
  struct Case {
    torch::nn::Linear layer;
    int64_t rows;
    const char* op;  // the zoo op that ran, or none
  };
  for (Case c : {Case{tiny, 10, ""}, Case{layer, 10, "zoo::onednn_mm"},
                 Case{layer, 3, "zoo::onednn_mm"}, Case{layer, 100, "zoo::onednn_mm"}}) {
    SCOPED_TRACE(std::to_string(c.rows) + " rows, " + c.op);
    torch::NoGradGuard no_grad;
    auto x = torch::randn({c.rows, c.layer->weight.size(1)});
    torch::Tensor ours;
    const auto ops = zoo::testing::ops_run([&] { ours = zoo::nn::linear(*c.layer, x); });
    const auto theirs = c.layer->forward(x);
    if (std::string(c.op).empty() || !onednn) {
      EXPECT_TRUE(ours.equal(theirs));
      continue;
    }
    EXPECT_EQ(ops.count(c.op), 1u);
    EXPECT_LT(max_diff(ours, theirs), 1e-5);
  }
  {
    auto x = torch::randn({100, 64});
    torch::Tensor ours;
    const auto ops = zoo::testing::ops_run([&] { ours = zoo::nn::linear(*layer, x); });
    EXPECT_EQ(ops.count("zoo::onednn_mm"), 0u);
    EXPECT_TRUE(ours.equal(layer(x)));
  }
  {  // a bias that broadcasts ([1]) is torch's to add, not read as [130] values
    torch::NoGradGuard no_grad;
    auto x = torch::randn({100, 64}), one = torch::randn({1});
    torch::Tensor ours;
    const auto ops = zoo::testing::ops_run([&] { ours = zoo::nn::linear(x, layer->weight, one); });
    EXPECT_EQ(ops.count("zoo::onednn_mm"), 0u);
    EXPECT_TRUE(ours.equal(torch::linear(x, layer->weight, one)));
  }
  torch::NoGradGuard no_grad;
  auto large = torch::randn({600, 64});
  zoo::PrecisionScope bf16(zoo::Precision::kBFloat16);
  auto ours = zoo::nn::linear(*layer, large);
  EXPECT_EQ(ours.scalar_type(), layer(large).scalar_type());
  EXPECT_TRUE(ours.equal(layer(large)));
}

}  // namespace

namespace {

// linear_relu_linear against torch's layers: the fused pass without
// autograd (a narrow and a wide second layer, with and without biases,
// rows that leave a block's remainder, both threads), the composition with
// autograd (gradients reach every weight), and under autocast.
TEST(LinearReluLinear, EqualsTorchsLayersFusedOrNot) {
  torch::manual_seed(33);
  for (int64_t out : {5, 40})
    for (bool bias : {true, false}) {
      SCOPED_TRACE("out " + std::to_string(out) + " bias " + std::to_string(bias));
      torch::nn::Linear first(torch::nn::LinearOptions(64, 128).bias(bias));
      torch::nn::Linear second(torch::nn::LinearOptions(128, out).bias(bias));
      auto x = torch::randn({3, 1000, 64});  // 3000 rows: a block of 2048 and 952 rows
      auto expected = second(torch::relu(first(x)));
      torch::Tensor fused;
      const auto ops = zoo::testing::ops_run([&] {
        torch::NoGradGuard no_grad;
        fused = zoo::nn::linear_relu_linear(*first, *second, x);
      });
      EXPECT_EQ(ops.count("zoo::onednn_mm"), zoo::cpu::features().zoo_kernels ? 1u : 0u);
      ASSERT_EQ(fused.sizes(), expected.sizes());
      EXPECT_LT(max_diff(fused, expected), 1e-4);
      auto trained = zoo::nn::linear_relu_linear(*first, *second, x);
      ASSERT_TRUE(trained.requires_grad());
      trained.sum().backward();
      EXPECT_GT(first->weight.grad().abs().sum().item<double>(), 0.0);
      EXPECT_GT(second->weight.grad().abs().sum().item<double>(), 0.0);
      EXPECT_LT(max_diff(trained, expected), 1e-4);
    }
  torch::nn::Linear first(64, 128), second(128, 5);
  auto x = torch::randn({400, 64});
  torch::NoGradGuard no_grad;
  zoo::PrecisionScope scope(
      zoo::Precision::kBFloat16);  // torch's layers, in bf16 where the CPU has it
  EXPECT_TRUE(zoo::nn::linear_relu_linear(*first, *second, x).equal(second(torch::relu(first(x)))));
}

// A [A, B, in] view of a dense [B, A, in] (ProjectedGru's time-major
// states) is read in place: the values of its contiguous copy, row for row,
// returned as the same kind of view.
TEST(LinearReluLinear, ReadsATimeMajorViewInPlace) {
  torch::manual_seed(34);
  torch::nn::Linear first(64, 128), second(128, 5);
  torch::NoGradGuard no_grad;
  auto storage = torch::randn({9, 113, 64});  // [B, A, in]
  auto view = storage.transpose(0, 1);        // [A, B, in]
  ASSERT_FALSE(view.is_contiguous());
  auto in_place = zoo::nn::linear_relu_linear(*first, *second, view);
  auto copied = zoo::nn::linear_relu_linear(*first, *second, view.contiguous());
  ASSERT_EQ(in_place.sizes(), copied.sizes());
  EXPECT_TRUE(in_place.equal(copied));
  EXPECT_TRUE(in_place.transpose(0, 1).is_contiguous());
  zoo::PrecisionScope bf16(
      zoo::Precision::kBFloat16);  // torch's layers, in bf16 where the CPU has it
  EXPECT_TRUE(zoo::nn::linear_relu_linear(*first, *second, view)
                  .equal(zoo::nn::linear_relu_linear(*first, *second, view.contiguous())));
}

}  // namespace

namespace {

// linear(x, w, b) with a weight computed from a parameter (RHINO's folded
// curve head): torch's values, and the gradient reaches the parameter.
TEST(Linear, TakesAComputedWeightAndItsGradientFlowsBack) {
  torch::manual_seed(34);
  auto base = torch::randn({10, 64}).requires_grad_();
  auto mix = torch::randn({100, 10});
  auto b = torch::randn({100}).requires_grad_();
  auto x = torch::randn({700, 64});
  auto ours = zoo::nn::linear(x, torch::mm(mix, base), b);
  ours.sum().backward();
  auto ours_base = base.grad().clone(), ours_b = b.grad().clone();
  base.mutable_grad() = torch::Tensor(), b.mutable_grad() = torch::Tensor();
  auto theirs = torch::linear(x, torch::mm(mix, base), b);
  theirs.sum().backward();
  EXPECT_LT(max_diff(ours, theirs), 1e-4);
  EXPECT_LT(max_diff(ours_base, base.grad()), 1e-2);  // sums of 700 rows
  EXPECT_LT(max_diff(ours_b, b.grad()), 1e-3);
  if (zoo::cpu::features().zoo_kernels) {
    EXPECT_NE(ours.grad_fn()->next_edges().at(0).function->name().find("OneDnnLinear"),
              std::string::npos);
  }
}

}  // namespace
