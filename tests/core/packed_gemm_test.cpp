// The packed products of the GRU's recurrence (core/src/nn/packed_gemm.h)
// against LibTorch's: every remainder of the 6 x 4-panel tiles (rows, odd
// depths, widths that are not multiples of 16), a weight read in either
// orientation, accumulation, a range of rows leaving the others untouched,
// and the GRU step fused with its gates against the cell written in torch
// ops, float and bf16 gates, with and without the values kept for training;
// a narrow input projected in the gate pass and a zero state left out of
// the product, each against the step given those operands in memory.
// Skipped on CPUs without AVX-512 (the kernels are not called there).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "../../core/src/nn/packed_gemm.h"

namespace {

using zoo::nn::kernel::packed_products_supported;

double max_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

// The values the kernels multiply: bf16-rounded where the product is bf16.
torch::Tensor operand(const torch::Tensor& t, bool bf16) {
  return bf16 ? t.to(torch::kBFloat16).to(torch::kFloat) : t;
}

TEST(PackedGemm, EqualsTorchsProductAtEveryTileRemainder) {
  if (!packed_products_supported(false)) GTEST_SKIP() << "no AVX-512";
  torch::manual_seed(3);
  for (bool bf16 : {false, true}) {
    if (!packed_products_supported(bf16)) continue;
    for (int64_t M : {1, 5, 6, 7, 13, 50})
      for (int64_t K : {1, 3, 16, 37, 64})
        for (int64_t N : {1, 15, 16, 17, 70}) {
          SCOPED_TRACE("bf16 " + std::to_string(bf16) + " M " + std::to_string(M) + " K " +
                       std::to_string(K) + " N " + std::to_string(N));
          auto a = torch::randn({M, K});
          auto w = torch::randn({N, K});  // a torch weight: C = A W^T
          auto packed = zoo::nn::kernel::pack_matrix(w.data_ptr<float>(), K, N, 1, K, bf16);
          auto c = torch::empty({M, N});
          zoo::nn::kernel::packed_gemm(a.data_ptr<float>(), K, packed, c.data_ptr<float>(), N,
                                       false, 0, M);
          auto ref = torch::mm(operand(a, bf16).to(torch::kDouble),
                               operand(w, bf16).to(torch::kDouble).t());
          EXPECT_LT(max_diff(c, ref), 1e-5 * K);

          // B [K, N] as stored (C = A B), accumulated onto D.
          auto b = torch::randn({K, N});
          auto d = torch::randn({M, N});
          auto packed_b = zoo::nn::kernel::pack_matrix(b.data_ptr<float>(), K, N, N, 1, bf16);
          auto c2 = d.clone();
          zoo::nn::kernel::packed_gemm(a.data_ptr<float>(), K, packed_b, c2.data_ptr<float>(), N,
                                       true, 0, M);
          auto ref2 = d.to(torch::kDouble) + torch::mm(operand(a, bf16).to(torch::kDouble),
                                                       operand(b, bf16).to(torch::kDouble));
          EXPECT_LT(max_diff(c2, ref2), 1e-5 * K);

          // Not accumulating: C's old values are not read.
          auto c3 = torch::full({M, N}, std::nanf(""));
          zoo::nn::kernel::packed_gemm(a.data_ptr<float>(), K, packed, c3.data_ptr<float>(), N,
                                       false, 0, M);
          EXPECT_LT(max_diff(c3, ref), 1e-5 * K);
        }
  }
}

TEST(PackedGemm, SumsOuterProductsOverRows) {
  if (!packed_products_supported(false)) GTEST_SKIP() << "no AVX-512";
  torch::manual_seed(6);
  for (int64_t rows : {1, 300, 700})  // blocks of 256 rows
    for (int64_t m : {1, 7, 192})
      for (int64_t n : {3, 16, 50, 64, 70}) {
        SCOPED_TRACE("rows " + std::to_string(rows) + " m " + std::to_string(m) + " n " +
                     std::to_string(n));
        auto a = torch::randn({rows, m + 2}), b = torch::randn({rows, n + 5});  // strided rows
        auto c = torch::randn({m, n + 1});
        auto expected = c.to(torch::kDouble);
        expected.slice(1, 0, n) +=
            torch::mm(a.slice(1, 0, m).t().to(torch::kDouble), b.slice(1, 0, n).to(torch::kDouble));
        zoo::nn::kernel::sum_outer_products(a.data_ptr<float>(), m + 2, b.data_ptr<float>(), n + 5,
                                            rows, m, n, c.data_ptr<float>(), n + 1);
        EXPECT_LT(max_diff(c, expected), 1e-5 * rows);  // the column past n untouched too
      }
}

// Rows [2, 2 + rows) of C: every remainder of the 3 x 8 blocks, with and
// without a bias; the other rows and columns of C untouched.
TEST(PackedGemm, DotProductsAreAWTransposed) {
  if (!packed_products_supported(false)) GTEST_SKIP() << "no AVX-512";
  torch::manual_seed(7);
  for (int64_t k : {5, 16, 37, 192})
    for (int64_t n : {1, 3, 8, 16, 21})
      for (int64_t rows : {1, 2, 3, 7})
        for (bool with_bias : {false, true}) {
          SCOPED_TRACE("k " + std::to_string(k) + " n " + std::to_string(n) + " rows " +
                       std::to_string(rows) + (with_bias ? " bias" : ""));
          auto a = torch::randn({9 + 2, k}), w = torch::randn({n, k}), bias = torch::randn({n});
          auto c = torch::full({9 + 2, n + 2}, std::numeric_limits<float>::quiet_NaN());
          zoo::nn::kernel::dot_products(a.data_ptr<float>(), k, w.data_ptr<float>(), k,
                                        with_bias ? bias.data_ptr<float>() : nullptr, k, n,
                                        c.data_ptr<float>(), n + 2, 2, 2 + rows);
          auto ref = torch::mm(a.to(torch::kDouble), w.to(torch::kDouble).t());
          if (with_bias) ref = ref + bias.to(torch::kDouble);
          EXPECT_LT(max_diff(c.slice(0, 2, 2 + rows).slice(1, 0, n), ref.slice(0, 2, 2 + rows)),
                    1e-5 * k);
          EXPECT_TRUE(c.slice(0, 0, 2).isnan().all().item<bool>());
          EXPECT_TRUE(c.slice(0, 2 + rows).isnan().all().item<bool>());
          EXPECT_TRUE(c.slice(1, n).isnan().all().item<bool>());
        }
}

TEST(PackedGemm, WritesOnlyItsRowsAndColumns) {
  if (!packed_products_supported(false)) GTEST_SKIP() << "no AVX-512";
  torch::manual_seed(4);
  const int64_t M = 20, K = 9, N = 21, ldc = 40;  // C rows wider than N
  auto a = torch::randn({M, K});
  auto w = torch::randn({N, K});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (bool bf16 : {false, true}) {
    if (!packed_products_supported(bf16)) continue;
    auto packed = zoo::nn::kernel::pack_matrix(w.data_ptr<float>(), K, N, 1, K, bf16);
    auto c = torch::full({M, ldc}, nan);
    zoo::nn::kernel::packed_gemm(a.data_ptr<float>(), K, packed, c.data_ptr<float>(), ldc, false, 7,
                                 15);
    auto ref = torch::mm(operand(a, bf16), operand(w, bf16).t());
    EXPECT_LT(max_diff(c.slice(0, 7, 15).slice(1, 0, N), ref.slice(0, 7, 15)), 1e-4);
    EXPECT_TRUE(c.slice(0, 0, 7).isnan().all().item<bool>());
    EXPECT_TRUE(c.slice(0, 15).isnan().all().item<bool>());
    EXPECT_TRUE(c.slice(1, N).isnan().all().item<bool>());
  }
}

TEST(PackedGemm, GruStepEqualsTheCellInTorchOps) {
  if (!packed_products_supported(false)) GTEST_SKIP() << "no AVX-512";
  torch::manual_seed(5);
  for (bool bf16 : {false, true}) {
    if (!packed_products_supported(bf16)) continue;
    for (int64_t H : {16, 48, 128})
      for (int64_t R : {1, 9, 50})
        for (bool gi_bf16 : {false, true})
          for (bool save : {false, true}) {
            SCOPED_TRACE("bf16 " + std::to_string(bf16) + " H " + std::to_string(H) + " R " +
                         std::to_string(R) + " gi bf16 " + std::to_string(gi_bf16));
            auto w_hh = torch::randn({3 * H, H}) / std::sqrt(static_cast<double>(H));
            auto b_ih = torch::randn({3 * H}), b_hh = torch::randn({3 * H});
            auto h = torch::randn({R, H});
            auto gi = torch::randn({R, 3 * H}).to(gi_bf16 ? torch::kBFloat16 : torch::kFloat);
            auto out = torch::empty({R, H});
            // At H 48 the saved rows start off a 64-byte line (the kernel's
            // unaligned stores; elsewhere it streams them past the cache).
            auto saved =
                H == 48 ? torch::empty({R * 4 * H + 1}).narrow(0, 1, R * 4 * H).view({R, 4 * H})
                        : torch::empty({R, 4 * H});
            auto packed = zoo::nn::kernel::pack_gru_weight(w_hh.data_ptr<float>(), H, bf16);
            zoo::nn::kernel::GruRows g;
            g.rows = R, g.hidden = H, g.bf16 = gi_bf16;
            g.gi = gi.data_ptr(), g.gi_stride = 3 * H;
            g.b_ih = b_ih.data_ptr<float>(), g.b_hh = b_hh.data_ptr<float>();
            g.h = h.data_ptr<float>(), g.h_stride = H;
            g.out = out.data_ptr<float>(), g.out_stride = H;
            if (save) g.saved = saved.data_ptr<float>(), g.saved_stride = 4 * H;
            // Two calls over the rows, as two threads make them (at H 128:
            // over the hidden units, groups [0, 3) and [3, 8) of 16); no
            // b_ih at H 48 (the caller's products then hold it: gi + 0).
            if (H == 48) g.b_ih = nullptr, b_ih.zero_();
            out.fill_(std::nanf("")), saved.fill_(std::nanf(""));  // every value written
            if (H == 128) {
              zoo::nn::kernel::gru_rows_packed(g, packed, 0, R, 0, 3);
              zoo::nn::kernel::gru_rows_packed(g, packed, 0, R, 3, 8);
            } else {
              zoo::nn::kernel::gru_rows_packed(g, packed, 0, R / 2);
              zoo::nn::kernel::gru_rows_packed(g, packed, R / 2, R);
            }

            auto gif = gi.to(torch::kFloat) + b_ih;
            auto gh = torch::mm(operand(h, bf16), operand(w_hh, bf16).t()) + b_hh;
            auto r = torch::sigmoid(gif.narrow(1, 0, H) + gh.narrow(1, 0, H));
            auto z = torch::sigmoid(gif.narrow(1, H, H) + gh.narrow(1, H, H));
            auto n = torch::tanh(gif.narrow(1, 2 * H, H) + r * gh.narrow(1, 2 * H, H));
            EXPECT_LT(max_diff(out, (1 - z) * n + z * h), 2e-5);
            if (save) {
              EXPECT_LT(max_diff(saved, torch::cat({r, z, n, gh.narrow(1, 2 * H, H)}, 1)), 2e-5);
            }
          }
  }
}

// The step's two shortcuts change no value: a narrow input's x W_ih^T formed
// in the gate pass (GruRows::x) against gi from packed_gemm, and a zero
// state (h null, its product skipped) against a state of zeros in memory.
TEST(PackedGemm, GruStepShortcutsGiveTheSameValues) {
  if (!packed_products_supported(false)) GTEST_SKIP() << "no AVX-512";
  torch::manual_seed(6);
  for (int64_t H : {16, 64})
    for (int64_t R : {7, 50})
      for (int64_t I : {1, 3, 8}) {
        SCOPED_TRACE("H " + std::to_string(H) + " R " + std::to_string(R) + " I " +
                     std::to_string(I));
        auto w_hh = torch::randn({3 * H, H}) / std::sqrt(static_cast<double>(H));
        auto w_ih = torch::randn({3 * H, I});
        auto b_ih = torch::randn({3 * H}), b_hh = torch::randn({3 * H});
        auto x = torch::randn({R, I + 2});  // rows I + 2 apart, as a step's inputs are T I apart
        auto h = torch::randn({R, H});
        auto packed = zoo::nn::kernel::pack_gru_weight(w_hh.data_ptr<float>(), H, false);
        auto packed_ih =
            zoo::nn::kernel::pack_matrix(w_ih.data_ptr<float>(), I, 3 * H, 1, I, false);
        auto w_ih_t = w_ih.t().contiguous();
        auto gi = torch::empty({R, 3 * H});
        zoo::nn::kernel::packed_gemm(x.data_ptr<float>(), I + 2, packed_ih, gi.data_ptr<float>(),
                                     3 * H, false, 0, R);
        // One step into out and saved: from gi in memory or the input in place,
        // from h, zeros in memory or no state.
        auto step = [&](bool fused, const float* state) {
          auto out = torch::full({R, H}, std::nanf("")), saved = torch::full({R, 4 * H}, 0.5f);
          zoo::nn::kernel::GruRows g;
          g.rows = R, g.hidden = H;
          if (fused)
            g.x = x.data_ptr<float>(), g.x_stride = I + 2, g.inputs = I,
            g.w_ih_t = w_ih_t.data_ptr<float>();
          else
            g.gi = gi.data_ptr(), g.gi_stride = 3 * H;
          g.b_ih = b_ih.data_ptr<float>(), g.b_hh = b_hh.data_ptr<float>();
          g.h = state, g.h_stride = H;
          g.out = out.data_ptr<float>(), g.out_stride = H;
          g.saved = saved.data_ptr<float>(), g.saved_stride = 4 * H;
          zoo::nn::kernel::gru_rows_packed(g, packed, 0, R / 2);
          zoo::nn::kernel::gru_rows_packed(g, packed, R / 2, R);
          return torch::cat({out, saved}, 1);
        };
        auto zeros = torch::zeros({R, H});
        EXPECT_TRUE(
            torch::equal(step(true, h.data_ptr<float>()), step(false, h.data_ptr<float>())));
        EXPECT_TRUE(torch::equal(step(false, nullptr), step(false, zeros.data_ptr<float>())));
        EXPECT_TRUE(torch::equal(step(true, nullptr), step(false, zeros.data_ptr<float>())));
        // And the step is the GRU's (x W_ih^T from torch's product): the
        // shortcuts are not both wrong the same way.
        auto gif = torch::mm(x.narrow(1, 0, I), w_ih.t()) + b_ih;
        auto gh = torch::mm(h, w_hh.t()) + b_hh;
        auto r = torch::sigmoid(gif.narrow(1, 0, H) + gh.narrow(1, 0, H));
        auto z = torch::sigmoid(gif.narrow(1, H, H) + gh.narrow(1, H, H));
        auto n = torch::tanh(gif.narrow(1, 2 * H, H) + r * gh.narrow(1, 2 * H, H));
        EXPECT_LT(max_diff(step(true, h.data_ptr<float>()).narrow(1, 0, H), (1 - z) * n + z * h),
                  2e-5);
      }
}

}  // namespace
