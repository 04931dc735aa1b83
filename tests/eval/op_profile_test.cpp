// zoo bench --profile-ops: the FLOPs of each matrix product from its shapes,
// and the profile's calls, self times and FLOPs of real ops.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <zoo/nn/gru.h>

#include <algorithm>

#include "../../core/src/nn/packed_gemm.h"
#include "op_profile.h"

namespace {

using zoo::cli::matmul_flops;
using zoo::cli::OpProfile;
using zoo::cli::OpStat;

const OpStat* find(const std::vector<OpStat>& ops, const std::string& name) {
  auto it = std::find_if(ops.begin(), ops.end(), [&](const OpStat& s) { return s.name == name; });
  return it == ops.end() ? nullptr : &*it;
}

TEST(OpProfile, CountsTwoMknPerProduct) {
  EXPECT_EQ(matmul_flops("aten::mm", {{4, 5}, {5, 6}}), 2.0 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("aten::addmm", {{6}, {4, 5}, {5, 6}}), 2.0 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("aten::addmm_", {{4, 6}, {4, 5}, {5, 6}}), 2.0 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("aten::bmm", {{3, 4, 5}, {3, 5, 6}}), 2.0 * 3 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("aten::baddbmm", {{3, 4, 6}, {3, 4, 5}, {3, 5, 6}}), 2.0 * 3 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("aten::mv", {{4, 5}, {5}}), 2.0 * 4 * 5);
  EXPECT_EQ(matmul_flops("aten::addmv", {{4}, {4, 5}, {5}}), 2.0 * 4 * 5);
  // zoo's own: a layer's product on oneDNN, the GRU step (h [R, H] x [H, 3H]).
  EXPECT_EQ(matmul_flops("zoo::onednn_mm", {{4, 5}, {5, 6}}), 2.0 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("zoo::packed_mm", {{4, 5}, {5, 6}}), 2.0 * 4 * 5 * 6);
  EXPECT_EQ(matmul_flops("zoo::gru_packed_step", {{4, 16}, {4, 48}}), 2.0 * 4 * 16 * 48);
  // The training GRU node (x [R, T, I], w_hh [3H, H]): per step 2 R I 3H + 2 R H 3H; backward
  // twice.
  EXPECT_EQ(matmul_flops("zoo::gru_projected", {{5, 7, 3}, {48, 16}}), 7 * 6.0 * 5 * 16 * (3 + 16));
  EXPECT_EQ(matmul_flops("zoo::gru_projected_backward", {{5, 7, 3}, {48, 16}}),
            2 * 7 * 6.0 * 5 * 16 * (3 + 16));
  // Not a product, or too few inputs: nothing.
  EXPECT_EQ(matmul_flops("aten::add", {{4, 5}, {4, 5}}), 0.0);
  EXPECT_EQ(matmul_flops("aten::mm", {{4, 5}}), 0.0);
}

TEST(OpProfile, RecordsCallsSelfTimeAndTheFlopsOfTheInnermostProduct) {
  torch::NoGradGuard no_grad;
  auto x = torch::randn({64, 32}), w = torch::randn({16, 32}), b = torch::randn({16});
  std::vector<OpStat> ops;
  {
    OpProfile profile;
    for (int i = 0; i < 3; ++i)
      torch::linear(x, w, b);  // aten::linear -> aten::addmm
    torch::relu(x);
    ops = profile.stop();
  }
  const OpStat* addmm = find(ops, "aten::addmm");
  const OpStat* linear = find(ops, "aten::linear");
  ASSERT_NE(addmm, nullptr);
  ASSERT_NE(linear, nullptr);
  EXPECT_EQ(addmm->calls, 3);
  EXPECT_EQ(linear->calls, 3);
  EXPECT_EQ(addmm->flops, 3 * 2.0 * 64 * 32 * 16);
  EXPECT_EQ(linear->flops, 0.0);  // counted once, in the product it calls
  EXPECT_GT(addmm->self_ms, 0.0);
  ASSERT_NE(find(ops, "aten::relu"), nullptr);
  // Sorted by self time, largest first.
  for (std::size_t i = 1; i < ops.size(); ++i)
    EXPECT_GE(ops[i - 1].self_ms, ops[i].self_ms);
  // Stopped: nothing more is recorded, and another profile may start.
  OpProfile again;
  torch::mm(x, w.t());
  auto second = again.stop();
  ASSERT_NE(find(second, "aten::mm"), nullptr);
  EXPECT_EQ(find(second, "aten::addmm"), nullptr);
}

TEST(OpProfile, ListsOneOpPerInputShapes) {
  torch::NoGradGuard no_grad;
  OpProfile profile("aten::mm");
  torch::mm(torch::randn({4, 5}), torch::randn({5, 6}));
  torch::mm(torch::randn({2, 3}), torch::randn({3, 1}));
  auto ops = profile.stop();
  ASSERT_NE(find(ops, "aten::mm [4, 5] x [5, 6]"), nullptr);
  ASSERT_NE(find(ops, "aten::mm [2, 3] x [3, 1]"), nullptr);
  EXPECT_EQ(find(ops, "aten::mm [2, 3] x [3, 1]")->flops, 2.0 * 2 * 3 * 1);
}

// zoo's GRU steps on a packed weight (core/src/nn/packed_step.cpp) are
// products too: counted as one op a step with the FLOPs of h W_hh^T (a
// wide input, projected first), or as one op for the sequence with the
// FLOPs of both products (a narrow input, projected inside the steps).
TEST(OpProfile, CountsTheFlopsOfZoosPackedGruSteps) {
  torch::NoGradGuard no_grad;
  torch::nn::GRU wide(torch::nn::GRUOptions(20, 32).batch_first(true));
  torch::nn::GRU narrow(torch::nn::GRUOptions(3, 32).batch_first(true));
  OpProfile profile;
  zoo::nn::gru_last_hidden(*wide, torch::randn({5, 7, 20}));
  zoo::nn::gru_last_hidden(*narrow, torch::randn({5, 7, 3}));
  auto ops = profile.stop();
  if (!zoo::nn::kernel::packed_products_supported(false))
    GTEST_SKIP() << "this CPU multiplies with LibTorch (no AVX-512)";
  const OpStat* step = find(ops, "zoo::gru_packed_step");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->calls, 7);
  EXPECT_EQ(step->flops, 7 * 2.0 * 5 * 32 * 96);
  const OpStat* projected = find(ops, "zoo::gru_projected");
  ASSERT_NE(projected, nullptr);
  EXPECT_EQ(projected->calls, 1);
  EXPECT_EQ(projected->flops, 7 * 2.0 * 5 * 96 * (3 + 32));
}

TEST(OpProfile, OnlyOneAtATime) {
  OpProfile first;
  EXPECT_THROW(OpProfile second, std::exception);
}

}  // namespace
