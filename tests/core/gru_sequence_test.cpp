// The GRU's training path (one autograd node over all steps, its backward
// through time written out; core/src/nn/gru_sequence.cpp) against torch's
// own GRU: the same outputs and the same gradients for every input and
// weight, at widths that leave vector tails, for one step and several, for
// a constant (unrolled) input, and under bf16 autocast.
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/gru.h>
#include <zoo/precision.h>

#include "../../core/src/nn/packed_gemm.h"

namespace {

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

// Whether the autograd graph behind `t` has a node whose name contains `name`.
bool graph_has(const torch::Tensor& t, const std::string& name) {
  std::vector<torch::autograd::Node*> todo{t.grad_fn().get()};
  std::set<torch::autograd::Node*> seen;
  while (!todo.empty()) {
    auto* node = todo.back();
    todo.pop_back();
    if (!node || !seen.insert(node).second) continue;
    if (node->name().find(name) != std::string::npos) return true;
    for (const auto& edge : node->next_edges())
      todo.push_back(edge.function.get());
  }
  return false;
}

// A torch GRU and a ProjectedGru with one set of weights.
struct Twins {
  Twins(int64_t in, int64_t hidden)
      : reference(torch::nn::GRUOptions(in, hidden).batch_first(true)), ours(in, hidden) {
    torch::NoGradGuard no_grad;
    auto p = reference->named_parameters();
    ours->weight_ih.copy_(p["weight_ih_l0"]), ours->weight_hh.copy_(p["weight_hh_l0"]);
    ours->bias_ih.copy_(p["bias_ih_l0"]), ours->bias_hh.copy_(p["bias_hh_l0"]);
  }
  // Each of ours' gradients against the reference's, the largest difference.
  double parameter_grad_diff() const {
    auto p = reference->named_parameters();
    return std::max({max_diff(ours->weight_ih.grad(), p["weight_ih_l0"].grad()),
                     max_diff(ours->weight_hh.grad(), p["weight_hh_l0"].grad()),
                     max_diff(ours->bias_ih.grad(), p["bias_ih_l0"].grad()),
                     max_diff(ours->bias_hh.grad(), p["bias_hh_l0"].grad())});
  }
  torch::nn::GRU reference;
  zoo::nn::ProjectedGru ours;
};

TEST(GruSequence, GradientsEqualTorchGrusForEveryInputAndWeight) {
  torch::manual_seed(21);
  // 32: a multiple of 16, the packed kernels' step (packed_gemm.h) where the CPU has them.
  for (int64_t H : {1, 7, 37, 32}) {
    for (int64_t T : {1, 6}) {
      Twins twins(5, H);
      auto x = torch::randn({9, T, 5});
      auto h0 = torch::randn({9, H});
      auto up_all = torch::randn({9, T, H}), up_last = torch::randn({9, H});
      // Ours: one node (its name shows it is not the per-step ops).
      auto x1 = x.clone().requires_grad_(), h1 = h0.clone().requires_grad_();
      auto ours = twins.ours(x1, h1);
      EXPECT_TRUE(graph_has(ours.outputs, "GruSequence"));
      EXPECT_FALSE(graph_has(ours.outputs, "SigmoidBackward"));
      ((ours.outputs * up_all).sum() + (ours.last * up_last).sum()).backward();
      // torch's GRU.
      auto x2 = x.clone().requires_grad_(), h2 = h0.clone().requires_grad_();
      auto [out, last] = twins.reference(x2, h2.unsqueeze(0));
      ((out * up_all).sum() + (last[0] * up_last).sum()).backward();
      const std::string at = "H " + std::to_string(H) + ", T " + std::to_string(T);
      EXPECT_LT(max_diff(ours.outputs, out), 2e-6) << at;
      EXPECT_LT(max_diff(x1.grad(), x2.grad()), 2e-5) << at;
      EXPECT_LT(max_diff(h1.grad(), h2.grad()), 2e-5) << at;
      EXPECT_LT(twins.parameter_grad_diff(), 5e-5) << at;
    }
  }
}

TEST(GruSequence, UnrolledInputGetsTheSumOfItsStepsGradients) {
  torch::manual_seed(22);
  Twins twins(3, 16);
  auto x = torch::randn({4, 3});
  auto x1 = x.clone().requires_grad_(), x2 = x.clone().requires_grad_();
  auto up = torch::randn({4, 7, 16});
  (twins.ours->unroll(x1, 7).outputs * up).sum().backward();
  auto out = std::get<0>(twins.reference(x2.unsqueeze(1).expand({4, 7, 3})));
  (out * up).sum().backward();
  EXPECT_LT(max_diff(x1.grad(), x2.grad()), 2e-5);
  EXPECT_LT(twins.parameter_grad_diff(), 5e-5);
  // No h0 given: the zero state, no gradient asked of it.
  EXPECT_GT(twins.ours->weight_hh.grad().abs().sum().item<double>(), 0.0);
}

// H 24: the input products of all steps, then the sequence node; H 32 and
// 48 (multiples of 16, where the CPU has AVX-512): the node that projects
// each step itself (gru_projected.cpp), at input widths 3 (RHINO's second
// stage) and 32 (the history encoders' embedding), on 10 rows (one block,
// one thread) and on 400 (9 blocks of 48 over the threads, each summing
// its own gradients).
TEST(GruSequence, LastHiddenOfATorchGruTrainsItsOwnWeights) {
  torch::manual_seed(23);
  struct Case {
    int64_t I, H, R;
  };
  for (auto [I, H, R] : {Case{4, 24, 10}, Case{3, 32, 10}, Case{32, 48, 10}, Case{3, 32, 400}}) {
    torch::nn::GRU gru(torch::nn::GRUOptions(I, H).batch_first(true));
    torch::nn::GRU copy(torch::nn::GRUOptions(I, H).batch_first(true));
    {
      torch::NoGradGuard no_grad;
      for (size_t i = 0; i < 4; ++i)
        copy->all_weights()[i].copy_(gru->all_weights()[i]);
    }
    auto x = torch::randn({R, 8, I});
    auto x1 = x.clone().requires_grad_(), x2 = x.clone().requires_grad_();
    auto up = torch::randn({R, H});
    auto ours = zoo::nn::gru_last_hidden(*gru, x1);
    const bool packed = H % 16 == 0 && zoo::nn::kernel::packed_products_supported(false);
    EXPECT_TRUE(graph_has(ours, packed ? "GruProjected" : "GruSequence"));
    (ours * up).sum().backward();
    (std::get<1>(copy(x2))[-1] * up).sum().backward();
    const std::string at =
        "I " + std::to_string(I) + ", H " + std::to_string(H) + ", R " + std::to_string(R);
    EXPECT_LT(max_diff(ours, std::get<1>(copy(x2))[-1]), 2e-6) << at;
    EXPECT_LT(max_diff(x1.grad(), x2.grad()), 2e-5) << at;
    // Weight gradients sum R x 8 terms: 5e-5 at 10 rows, in proportion beyond.
    const double tolerance = 5e-5 * std::max(1.0, static_cast<double>(R) / 10.0);
    auto weight_diff = [&](std::size_t i) {
      return max_diff(gru->all_weights()[i].grad(), copy->all_weights()[i].grad());
    };
    for (size_t i = 0; i < 4; ++i)
      EXPECT_LT(weight_diff(i), tolerance) << at << " weight " << i;
    // Without a gradient for x (an input that is data): the weights' still match.
    for (auto& m : {gru, copy})
      for (auto& p : m->parameters())
        p.mutable_grad() = torch::Tensor();
    (zoo::nn::gru_last_hidden(*gru, x) * up).sum().backward();
    (std::get<1>(copy(x))[-1] * up).sum().backward();
    for (size_t i = 0; i < 4; ++i)
      EXPECT_LT(weight_diff(i), tolerance) << at << " weight " << i << " (x without gradient)";
  }
}

// Under bf16 autocast the forward's products are bf16 (as every other
// product of the model); the gradients still reach every input and stay
// within bf16's rounding of the float ones.
TEST(GruSequence, RunsUnderBf16Autocast) {
  torch::manual_seed(24);
  Twins twins(6, 32);
  auto x = torch::randn({16, 5, 6}), h0 = torch::randn({16, 32});
  auto up = torch::randn({16, 5, 32});
  auto run = [&](zoo::Precision precision) {
    for (auto& p : twins.ours->parameters())
      p.mutable_grad() = torch::Tensor();
    auto x1 = x.clone().requires_grad_(), h1 = h0.clone().requires_grad_();
    torch::Tensor out;
    {
      zoo::PrecisionScope scope(precision);
      out = twins.ours(x1, h1).outputs;
      (out * up).sum().backward();
    }
    return std::vector<torch::Tensor>{out.detach(), x1.grad(), h1.grad(),
                                      twins.ours->weight_hh.grad().clone()};
  };
  auto f32 = run(zoo::Precision::kFloat32), bf16 = run(zoo::Precision::kBFloat16);
  for (size_t i = 0; i < f32.size(); ++i) {
    ASSERT_TRUE(bf16[i].defined()) << i;
    EXPECT_EQ(bf16[i].scalar_type(), torch::kFloat) << i;
    EXPECT_TRUE(torch::isfinite(bf16[i]).all().item<bool>()) << i;
    const double scale = f32[i].abs().max().item<double>();
    EXPECT_LT(max_diff(bf16[i], f32[i]), 0.05 * scale) << i;
    EXPECT_GT(max_diff(bf16[i], f32[i]), 0.0) << i << ": bf16 products ran";
  }
}

// gru_last_hidden's training node under bf16 autocast (its products bf16,
// its backward fp32): finite, within bf16's rounding of fp32, different from
// it (so bf16 ran), and its gradients within bf16's rounding of fp32's.
TEST(GruSequence, LastHiddenTrainsUnderBf16Autocast) {
  torch::manual_seed(25);
  torch::nn::GRU gru(torch::nn::GRUOptions(3, 32).batch_first(true));
  auto x = torch::randn({40, 6, 3});
  auto up = torch::randn({40, 32});
  auto run = [&](zoo::Precision precision) {
    for (auto& p : gru->parameters())
      p.mutable_grad() = torch::Tensor();
    auto x1 = x.clone().requires_grad_();
    torch::Tensor out;
    {
      zoo::PrecisionScope scope(precision);
      out = zoo::nn::gru_last_hidden(*gru, x1);
      (out * up).sum().backward();
    }
    EXPECT_TRUE(
        !zoo::nn::kernel::packed_products_supported(precision == zoo::Precision::kBFloat16) ||
        graph_has(out, "GruProjected"));
    return std::vector<torch::Tensor>{out.detach(), x1.grad(),
                                      gru->all_weights()[1].grad().clone()};
  };
  auto fp32 = run(zoo::Precision::kFloat32);
  auto bf16 = run(zoo::Precision::kBFloat16);
  for (std::size_t i = 0; i < fp32.size(); ++i) {
    EXPECT_TRUE(torch::isfinite(bf16[i]).all().item<bool>()) << i;
    const double scale = fp32[i].abs().max().item<double>();
    EXPECT_LT(max_diff(bf16[i], fp32[i]), 0.05 * scale) << i;
  }
  if (zoo::cpu_has_bf16()) {
    EXPECT_GT(max_diff(bf16[0], fp32[0]), 0.0);
  }
}

}  // namespace
