// ProjectedGru against torch's own GRU with the same weights; the fused
// inference cell (gru_cell without autograd) and gru_last_hidden against the
// GRU equations and torch's GRU.
#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/gru.h>
#include <zoo/precision.h>

#include "../../core/src/nn/packed_gemm.h"
#include "ops_run.h"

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

// The GRU equations written out (torch's gate order r, z, n), in double.
torch::Tensor reference_cell(torch::Tensor gi, torch::Tensor gh, torch::Tensor h) {
  gi = gi.to(torch::kDouble), gh = gh.to(torch::kDouble), h = h.to(torch::kDouble);
  const int64_t H = h.size(1);
  auto r = torch::sigmoid(gi.narrow(1, 0, H) + gh.narrow(1, 0, H));
  auto z = torch::sigmoid(gi.narrow(1, H, H) + gh.narrow(1, H, H));
  auto n = torch::tanh(gi.narrow(1, 2 * H, H) + r * gh.narrow(1, 2 * H, H));
  return (1 - z) * n + z * h;
}

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

TEST(FusedGruCell, MatchesTheEquationsAtWidthsThatLeaveVectorTails) {
  torch::manual_seed(5);
  torch::NoGradGuard no_grad;  // the fused path
  for (int64_t H : {1, 7, 16, 37, 64}) {
    auto gi = torch::randn({9, 3 * H}) * 3, gh = torch::randn({9, 3 * H}) * 3;
    auto h = torch::randn({9, H});
    auto out = zoo::nn::gru_cell(gi, gh, h);
    EXPECT_EQ(out.sizes(), h.sizes());
    EXPECT_LT(max_diff(out, reference_cell(gi, gh, h)), 2e-6) << "H = " << H;
  }
}

TEST(FusedGruCell, AddsTheBiasesItIsGivenAndReadsStridedRows) {
  torch::manual_seed(6);
  torch::NoGradGuard no_grad;
  const int64_t H = 19;
  auto all = torch::randn({6, 4, 3 * H});  // [R, T, 3H]: a step's rows are 4 * 3H apart
  auto gi = all.select(1, 2), gh = torch::randn({6, 3 * H});
  auto b_ih = torch::randn({3 * H}), b_hh = torch::randn({3 * H});
  auto h = torch::randn({6, H});
  ASSERT_FALSE(gi.is_contiguous());
  auto out = zoo::nn::gru_cell(gi, gh, h, b_ih, b_hh);
  EXPECT_LT(max_diff(out, reference_cell(gi + b_ih, gh + b_hh, h)), 2e-6);
  // One bias only: the other is zero.
  EXPECT_LT(max_diff(zoo::nn::gru_cell(gi, gh, h, {}, b_hh), reference_cell(gi, gh + b_hh, h)),
            2e-6);
}

TEST(FusedGruCell, TakesBf16GatesAndSaturatesWithoutNans) {
  torch::manual_seed(7);
  torch::NoGradGuard no_grad;
  const int64_t H = 33;
  auto gi = (torch::randn({5, 3 * H}) * 4).to(torch::kBFloat16);
  auto gh = (torch::randn({5, 3 * H}) * 4).to(torch::kBFloat16);
  auto h = torch::randn({5, H});
  EXPECT_LT(max_diff(zoo::nn::gru_cell(gi, gh, h), reference_cell(gi, gh, h)), 2e-6);
  // Pre-activations far beyond the range of exp: gates at exactly 0 or 1.
  auto big = torch::full({2, 3}, 500.0f), small = torch::full({2, 3}, -500.0f);
  auto h1 = torch::full({2, 1}, 0.25f);
  auto out = zoo::nn::gru_cell(big, big, h1);  // r = z = 1: h' = h
  EXPECT_TRUE(torch::isfinite(out).all().item<bool>());
  EXPECT_NEAR(out[0][0].item<double>(), 0.25, 1e-6);
  out = zoo::nn::gru_cell(small, small, h1);  // r = z = 0, n = tanh(-500) = -1
  EXPECT_NEAR(out[0][0].item<double>(), -1.0, 1e-6);
}

TEST(FusedGruCell, AgreesWithTheDifferentiablePath) {
  torch::manual_seed(8);
  const int64_t H = 24;
  auto gi = torch::randn({7, 3 * H}).requires_grad_(), gh = torch::randn({7, 3 * H});
  auto h = torch::randn({7, H});
  auto with_grad = zoo::nn::gru_cell(gi, gh, h);  // torch ops, for autograd
  ASSERT_TRUE(with_grad.requires_grad());
  torch::Tensor fused;
  {
    torch::NoGradGuard no_grad;
    fused = zoo::nn::gru_cell(gi, gh, h);
  }
  EXPECT_LT(max_diff(fused, with_grad.detach()), 2e-6);
}

using zoo::testing::ops_run;

// gru_last_hidden without autograd against torch's GRU, for inputs whose
// projection fits the 16 MB of all steps at once (a wide input: one product
// first) and for ones whose products do not (2800 rows x 30 steps x 192
// gates) or are narrow (3 inputs): each step's input projected inside the
// packed step where the CPU has AVX-512, over both threads, else step by
// step with LibTorch's product; under bf16 autocast and bf16-recurrent.
TEST(GruLastHidden, MatchesTorchGruBothWaysOfProjecting) {
  torch::manual_seed(9);
  const bool packed = zoo::nn::kernel::packed_products_supported(false);
  struct Case {
    int64_t rows, inputs;
  };
  for (Case c : {Case{12, 3}, Case{12, 32}, Case{2800, 3}}) {
    SCOPED_TRACE(std::to_string(c.rows) + " rows of " + std::to_string(c.inputs));
    torch::nn::GRU gru(torch::nn::GRUOptions(c.inputs, 64).batch_first(true));
    auto x = torch::randn({c.rows, 30, c.inputs});
    torch::NoGradGuard no_grad;
    auto expected = std::get<1>(gru(x))[-1];
    torch::Tensor ours;
    const auto ops = ops_run([&] { ours = zoo::nn::gru_last_hidden(*gru, x); });
    EXPECT_EQ(ours.sizes(), expected.sizes());
    EXPECT_LT(max_diff(ours, expected), 1e-5);
    // Projected inside the step: more than 16 MB of products, or a narrow input.
    const bool projected = packed && (c.rows == 2800 || c.inputs <= 16);
    EXPECT_EQ(ops.count("zoo::gru_projected"), projected ? 1u : 0u);
    // bf16-recurrent: the packed steps' products in bf16, the rest fp32.
    torch::Tensor recurrent;
    {
      zoo::PrecisionScope scope(zoo::Precision::kRecurrentBFloat16);
      EXPECT_EQ(torch::mm(x[0], x[0].t()).scalar_type(), torch::kFloat);  // no autocast
      recurrent = zoo::nn::gru_last_hidden(*gru, x);
    }
    EXPECT_EQ(recurrent.scalar_type(), torch::kFloat);
    EXPECT_LT(max_diff(recurrent, expected), 0.05);
    if (zoo::cpu_has_bf16() && packed) {
      EXPECT_GT(max_diff(recurrent, expected), 0.0);  // bf16 products ran
    }
    if (c.rows != 2800) continue;
    torch::Tensor bf16;
    {
      zoo::PrecisionScope scope(zoo::Precision::kBFloat16);
      bf16 = zoo::nn::gru_last_hidden(*gru, x);
    }
    EXPECT_LT(max_diff(bf16, expected), 0.05);  // the state is within (-1, 1)
    if (zoo::cpu_has_bf16()) {
      EXPECT_GT(max_diff(bf16, expected), 0.0);  // bf16 products ran
      // The projected steps are the GRU's only products: the same values.
      EXPECT_TRUE(bf16.equal(recurrent));
    }
  }
  // With autograd (gru_sequence_test.cpp compares the gradients): they reach the weights.
  torch::nn::GRU gru(torch::nn::GRUOptions(4, 8).batch_first(true));
  zoo::nn::gru_last_hidden(*gru, torch::randn({3, 5, 4})).sum().backward();
  EXPECT_GT(gru->all_weights()[1].grad().abs().sum().item<double>(), 0.0);
}

// H 40 runs the fused cell after LibTorch's product, H 48 the packed step
// (packed_gemm.h) where the CPU has AVX-512, H 128 on 11 rows that step
// with its hidden units shared by the threads (packed_step.cpp).
TEST(ProjectedGru, InferenceEqualsTheTrainingPath) {
  torch::manual_seed(10);
  const int threads = at::get_num_threads();
  at::set_num_threads(2);  // the shared step needs a second thread
  for (int64_t H : {40, 48, 128}) {
    Pair p(6, H);
    auto x = torch::randn({11, 8, 6});
    auto trained = p.ours(x).outputs;
    ASSERT_TRUE(trained.requires_grad());
    torch::NoGradGuard no_grad;
    auto inferred = p.ours(x);
    EXPECT_LT(max_diff(inferred.outputs, trained.detach()), 2e-6) << H;
    EXPECT_LT(max_diff(inferred.outputs, std::get<0>(p.reference(x))), 1e-5) << H;  // torch's GRU
    EXPECT_TRUE(inferred.last.equal(inferred.outputs.select(1, 7))) << H;
    if (H != 40 && zoo::nn::kernel::packed_products_supported(false)) {  // time-major storage
      EXPECT_TRUE(inferred.outputs.transpose(0, 1).is_contiguous()) << H;
    }
    EXPECT_LT(max_diff(p.ours->unroll(x.select(1, 0), 5).outputs,
                       std::get<0>(p.reference(x.select(1, 0).unsqueeze(1).expand({11, 5, 6})))),
              1e-5)
        << H;
  }
  at::set_num_threads(threads);
}

}  // namespace
