// zoo::nn::small_bmm (core/src/nn/small_bmm.cpp) against torch::bmm: the
// same products and gradients for contiguous, transposed and expanded
// operands (the hypergraph's views), empty batches, fp32 under bf16
// autocast, and torch's own for bf16 tensors.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/small_bmm.h>
#include <zoo/precision.h>

#include "ops_run.h"

namespace {

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

TEST(SmallBmm, EqualsTorchsBmmAndItsGradientsOnViews) {
  torch::manual_seed(41);
  struct Case {
    const char* name;
    torch::Tensor a, b;
  };
  auto a = torch::randn({37, 9, 11}), b = torch::randn({37, 11, 130});
  std::vector<Case> cases = {
      {"contiguous", a, b},
      {"a transposed", torch::randn({37, 11, 9}).transpose(1, 2), b},
      {"b transposed", a, torch::randn({37, 130, 11}).transpose(1, 2)},
      {"b expanded over the batch", a, torch::randn({1, 11, 130}).expand({37, 11, 130})},
      {"a permuted", torch::randn({9, 37, 11}).permute({1, 0, 2}), b}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    auto a1 = c.a.detach().clone().requires_grad_(), b1 = c.b.detach().clone().requires_grad_();
    auto a2 = c.a.detach().clone().requires_grad_(), b2 = c.b.detach().clone().requires_grad_();
    torch::Tensor ours;
    const auto ops = zoo::testing::ops_run([&] { ours = zoo::nn::small_bmm(a1, b1); });
    EXPECT_EQ(ops.count("zoo::small_bmm"), 1u);
    auto theirs = torch::bmm(a2, b2);
    EXPECT_LT(max_diff(ours, theirs), 1e-5);
    auto up = torch::randn_like(theirs);
    (ours * up).sum().backward();
    (theirs * up).sum().backward();
    EXPECT_LT(max_diff(a1.grad(), a2.grad()), 1e-4);
    EXPECT_LT(max_diff(b1.grad(), b2.grad()), 1e-4);
    torch::NoGradGuard no_grad;
    EXPECT_TRUE(zoo::nn::small_bmm(c.a, c.b).equal(ours.detach()));  // no node: the same values
  }
}

TEST(SmallBmm, EmptyBatchesAutocastAndBf16Tensors) {
  auto none = zoo::nn::small_bmm(torch::randn({0, 3, 4}), torch::randn({0, 4, 5}));
  EXPECT_EQ(none.sizes(), (std::vector<int64_t>{0, 3, 5}));
  auto inner = zoo::nn::small_bmm(torch::randn({2, 3, 0}), torch::randn({2, 0, 5}));
  EXPECT_TRUE(inner.equal(torch::zeros({2, 3, 5})));
  auto a = torch::randn({4, 6, 7}), b = torch::randn({4, 7, 8});
  const auto fp32 = torch::bmm(a, b);
  zoo::PrecisionScope scope(zoo::Precision::kBFloat16);  // still fp32 products
  const auto ours = zoo::nn::small_bmm(a, b);
  EXPECT_EQ(ours.scalar_type(), torch::kFloat);
  EXPECT_LT(max_diff(ours, fp32), 1e-5);
  // bf16 tensors: torch's bmm
  EXPECT_EQ(zoo::nn::small_bmm(a.to(torch::kBFloat16), b.to(torch::kBFloat16)).scalar_type(),
            torch::kBFloat16);
}

}  // namespace
