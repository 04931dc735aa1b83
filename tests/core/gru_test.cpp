// ProjectedGru against torch's own GRU with the same weights.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/gru.h>

namespace {

// A torch GRU and a ProjectedGru sharing one set of weights.
struct Pair {
  Pair(int64_t in, int64_t hidden)
      : reference(torch::nn::GRUOptions(in, hidden).batch_first(true)), ours(in, hidden) {
    torch::NoGradGuard no_grad;
    ours->weight_ih.copy_(reference->named_parameters()["weight_ih_l0"]);
    ours->weight_hh.copy_(reference->named_parameters()["weight_hh_l0"]);
    ours->bias_ih.copy_(reference->named_parameters()["bias_ih_l0"]);
    ours->bias_hh.copy_(reference->named_parameters()["bias_hh_l0"]);
  }
  torch::nn::GRU reference;
  zoo::nn::ProjectedGru ours;
};

TEST(ProjectedGru, MatchesTorchGruStepByStep) {
  torch::manual_seed(3);
  Pair p(5, 7);
  auto x = torch::randn({4, 6, 5});
  auto h0 = torch::randn({4, 7});
  auto [ref_out, ref_last] = p.reference(x, h0.unsqueeze(0));
  auto ours = p.ours(x, h0);
  EXPECT_EQ(ours.outputs.sizes(), (std::vector<int64_t>{4, 6, 7}));
  EXPECT_TRUE(torch::allclose(ours.outputs, ref_out, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(ours.last, ref_last[0], 1e-5, 1e-6));
}

TEST(ProjectedGru, UnrollEqualsTheSameInputAtEveryStep) {
  torch::manual_seed(4);
  Pair p(3, 8);
  auto x = torch::randn({5, 3});
  auto ref = std::get<0>(p.reference(x.unsqueeze(1).expand({5, 9, 3}).contiguous()));
  auto ours = p.ours->unroll(x, 9);
  EXPECT_TRUE(torch::allclose(ours.outputs, ref, 1e-5, 1e-6));
  // Gradients reach every parameter.
  ours.outputs.sum().backward();
  for (const auto& param : p.ours->parameters())
    EXPECT_GT(param.grad().abs().sum().item<double>(), 0.0);
}

}  // namespace
