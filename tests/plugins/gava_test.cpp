// GaVa's visual-sector attention (plugins/baselines/src/gava.cpp): which
// neighbours the target's speed makes it watch, and the attention those
// weights bias, against hand-computed values.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <string>

#include <zoo/nn/attention.h>
#include "batch_builder.h"
#include "gava.h"
#include "plugin_models.h"
#include "social_grid.h"
#include "test_util.h"

using zoo::baselines::GavaModel;
using zoo::test::error_of;
using zoo::test::put_vehicle;

namespace {

// Three windows, the target at 5, 15 and 25 m/s (below near_speed, between,
// above far_speed); neighbours 20 m ahead (grid row 10: 4 rows from the
// target's 6), 1 m ahead on the left (row 6: 0 rows) and 10 m ahead on the
// left (row 8: 2 rows).
zoo::Batch sector_scene() {
  zoo::Batch batch = zoo::Batch::empty(3, 12, 10);
  const float speeds[] = {5.0f, 15.0f, 25.0f};
  for (int64_t b = 0; b < 3; ++b) {
    put_vehicle(batch, b, 0, 0.0f, 0.0f, speeds[b], 0.0f);
    put_vehicle(batch, b, 1, 20.0f, 0.0f, speeds[b], 0.0f);  // preceding
    put_vehicle(batch, b, 4, 1.0f, 3.6f, speeds[b], 0.0f);   // left-alongside
    put_vehicle(batch, b, 3, 10.0f, 3.6f, speeds[b], 0.0f);  // left-preceding
  }
  return batch;
}

}  // namespace

TEST(Gava, TheTargetsSpeedChoosesTheWatchedBand) {
  zoo::Batch batch = sector_scene();
  auto cells = zoo::baselines::social_grid_cells(batch);
  auto w = GavaModel::sector_weights(batch, cells, zoo::baselines::VisualSector{}, 13);  // [3, 9]
  // Slots 1 (4 rows), 3 (2 rows), 4 (0 rows); bands near 0-2, middle 2-4, far 4-6.
  auto expected = torch::zeros({3, 9});
  expected[0][1] = 0.2f, expected[0][3] = 1.0f, expected[0][4] = 1.0f;  // 5 m/s: near
  expected[1][1] = 1.0f, expected[1][3] = 1.0f, expected[1][4] = 0.2f;  // 15 m/s: middle
  expected[2][1] = 1.0f, expected[2][3] = 0.2f, expected[2][4] = 0.2f;  // 25 m/s: far
  EXPECT_TRUE(torch::allclose(w, expected)) << w;
  // Outside weight 0: neighbours outside the band are not attended.
  zoo::baselines::VisualSector strict;
  strict.outside_weight = 0.0;
  auto s = GavaModel::sector_weights(batch, cells, strict, 13);
  EXPECT_EQ(s[0][1].item<float>(), 0.0f);
  EXPECT_EQ(s[0][3].item<float>(), 1.0f);
}

// The attention GaVa runs: softmax(q.k / sqrt(d) + log w) = w e^s / sum w e^s.
TEST(Gava, SectorWeightsScaleTheAttention) {
  zoo::nn::AttentionInputs in;
  in.query = torch::tensor({1.0f, 0.0f}).view({1, 1, 1, 2});
  in.key = torch::tensor({0.0f, 0.0f, 0.0f, 0.0f, std::sqrt(2.0f) * std::log(3.0f), 0.0f})
               .view({1, 3, 1, 2});  // logits 0, 0, ln 3
  in.value = torch::eye(3).narrow(1, 0, 2).contiguous().view({1, 3, 1, 2});
  auto w = torch::tensor({1.0f, 0.2f, 1.0f}).view({1, 3});
  in.mask = w > 0;
  in.bias = torch::log(w);
  auto weights = zoo::nn::masked_attention(in).weights.view({3});
  const float total = 1.0f + 0.2f + 3.0f;
  EXPECT_NEAR(weights[0].item<float>(), 1.0f / total, 1e-6);
  EXPECT_NEAR(weights[1].item<float>(), 0.2f / total, 1e-6);
  EXPECT_NEAR(weights[2].item<float>(), 3.0f / total, 1e-6);
}

// In the model, a neighbour outside the band counts less: with outside
// weight 0 moving it changes nothing, with 0.2 it does.
TEST(Gava, OutsideWeightZeroIgnoresNeighboursOutsideTheBand) {
  zoo::test::PluginModels p;
  zoo::Batch batch = sector_scene(), moved = sector_scene();
  put_vehicle(moved, 0, 1, 22.0f, 0.3f, 4.0f, 0.0f);  // 5 m/s target: row 10 or 11, outside 0-2
  for (double outside : {0.0, 0.2}) {
    auto model = p.build("gava", "outside_weight = " + std::to_string(outside) + "\n");
    auto a = model->predict(batch, {}).point[0][0], b = model->predict(moved, {}).point[0][0];
    EXPECT_EQ(torch::equal(a, b), outside == 0.0) << outside;
  }
}

TEST(Gava, BadConfigValuesAreOneLineErrors) {
  zoo::test::PluginModels p;
  auto error = [&](const std::string& keys) { return error_of([&] { p.build("gava", keys); }); };
  EXPECT_EQ(error("sector_bands = [0, 2, 2, 4]\n"),
            "gava.toml: model.sector_bands: expected 6 integers (3 bands: lo, hi), got 4");
  EXPECT_EQ(error("sector_bands = [0, 2, 4, 2, 4, 6]\n"),
            "gava.toml: model.sector_bands: expected 0 <= lo <= hi in each band, got 4, 2");
  EXPECT_EQ(error("sector_bands = [-1, 2, 2, 4, 4, 6]\n"),
            "gava.toml: model.sector_bands: expected each integer from 0 to 64, got -1");
  EXPECT_EQ(error("near_speed = 0\n"), "gava.toml: model.near_speed: expected a number > 0, got 0");
  EXPECT_EQ(error("far_speed = 5\n"),
            "gava.toml: model.far_speed: expected a number >= near_speed (9.144), got 5");
  EXPECT_EQ(error("outside_weight = -0.5\n"),
            "gava.toml: model.outside_weight: expected a number >= 0, got -0.5");
  EXPECT_EQ(error("relative_state = 2\n"),
            "gava.toml: model.relative_state: expected a boolean, got an integer");
  EXPECT_EQ(error("heads = 0\n"), "gava.toml: model.heads: expected an integer >= 1, got 0");
}
