// zoo::PrecisionScope: bf16 matrix products while alive, fp32 restored after;
// the names and their bad values; to_float.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/error.h>
#include <zoo/precision.h>

namespace {

TEST(Precision, NamesAndBadNames) {
  EXPECT_EQ(zoo::precision_from_name("fp32", "k"), zoo::Precision::kFloat32);
  EXPECT_EQ(zoo::precision_from_name("bf16", "k"), zoo::Precision::kBFloat16);
  EXPECT_EQ(zoo::precision_name(zoo::Precision::kBFloat16), "bf16");
  EXPECT_EQ(zoo::precision_from_name("bf16-recurrent", "k"),
            zoo::cpu_has_bf16() ? zoo::Precision::kRecurrentBFloat16 : zoo::Precision::kFloat32);
  EXPECT_EQ(zoo::precision_name(zoo::Precision::kRecurrentBFloat16), "bf16-recurrent");
  EXPECT_EQ(zoo::precision_from_name("auto", "k"),
            zoo::cpu_has_bf16() ? zoo::Precision::kBFloat16 : zoo::Precision::kFloat32);
  try {
    zoo::precision_from_name("fp16", "--precision");
    FAIL() << "fp16 accepted";
  } catch (const zoo::Error& e) {
    EXPECT_STREQ(e.what(),
                 "--precision: expected \"fp32\", \"bf16\", \"bf16-recurrent\" or \"auto\", got "
                 "\"fp16\"");
  }
}

TEST(Precision, Bf16ScopeRunsProductsInBf16AndRestoresFp32) {
  auto a = torch::randn({8, 16}), b = torch::randn({16, 4});
  {
    zoo::PrecisionScope fp32(zoo::Precision::kFloat32);
    EXPECT_EQ(torch::mm(a, b).scalar_type(), torch::kFloat);
  }
  {
    zoo::PrecisionScope bf16(zoo::Precision::kBFloat16);
    auto c = torch::mm(a, b);
    EXPECT_EQ(c.scalar_type(), torch::kBFloat16);
    // bf16 keeps 8 bits of mantissa: close to the fp32 product, not equal.
    auto exact = torch::mm(a.to(torch::kDouble), b.to(torch::kDouble));
    auto error = (c.to(torch::kDouble) - exact).abs().max().item<double>();
    EXPECT_GT(error, 0.0);
    EXPECT_LT(error, 0.05 * exact.abs().max().item<double>());
    EXPECT_EQ(torch::relu(a).scalar_type(), torch::kFloat);  // not a product: fp32
    {
      zoo::PrecisionScope nested(zoo::Precision::kBFloat16);
      EXPECT_EQ(torch::mm(a, b).scalar_type(), torch::kBFloat16);
    }
    EXPECT_EQ(torch::mm(a, b).scalar_type(), torch::kBFloat16);  // still in the outer scope
  }
  EXPECT_EQ(torch::mm(a, b).scalar_type(), torch::kFloat);
}

// bf16-recurrent leaves autocast off and says so to the recurrent kernels
// (gru_test.cpp runs them); bf16 says so too. Nested scopes restore.
TEST(Precision, RecurrentScopeLeavesOtherProductsInFp32) {
  auto a = torch::randn({8, 16}), b = torch::randn({16, 4});
  EXPECT_FALSE(zoo::recurrent_products_bf16());
  {
    zoo::PrecisionScope recurrent(zoo::Precision::kRecurrentBFloat16);
    EXPECT_TRUE(zoo::recurrent_products_bf16());
    EXPECT_EQ(torch::mm(a, b).scalar_type(), torch::kFloat);
    {
      zoo::PrecisionScope nested(zoo::Precision::kRecurrentBFloat16);
      EXPECT_TRUE(zoo::recurrent_products_bf16());
    }
    EXPECT_TRUE(zoo::recurrent_products_bf16());
  }
  EXPECT_FALSE(zoo::recurrent_products_bf16());
  {
    zoo::PrecisionScope bf16(zoo::Precision::kBFloat16);
    EXPECT_TRUE(zoo::recurrent_products_bf16());
  }
  EXPECT_FALSE(zoo::recurrent_products_bf16());
}

TEST(Precision, ToFloatConvertsEveryFloatingTensor) {
  zoo::Prediction p;
  p.point = torch::ones({1, 9, 5, 2}, torch::kBFloat16);
  p.mode_prob = torch::ones({1, 9, 3});
  p.extras["index"] = torch::zeros({1, 9}, torch::kLong);
  p.extras["features"] = torch::zeros({1, 9, 4}, torch::kBFloat16);
  zoo::Prediction f = zoo::to_float(p);
  EXPECT_EQ(f.point.scalar_type(), torch::kFloat);
  EXPECT_EQ(f.mode_prob.scalar_type(), torch::kFloat);
  EXPECT_EQ(f.extras.at("features").scalar_type(), torch::kFloat);
  EXPECT_EQ(f.extras.at("index").scalar_type(), torch::kLong);  // not floating: kept
  EXPECT_FALSE(f.samples.defined());
}

}  // namespace
