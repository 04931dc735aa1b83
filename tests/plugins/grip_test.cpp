// GRIP of plugins/baselines (loaded as a plugin), its hop operators, and
// the FrameStride helper the 5 Hz baselines share.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <iostream>

#include "batch_builder.h"
#include "frame_stride.h"
#include "grip.h"
#include "model_state.h"
#include "plugin_models.h"
#include "test_util.h"

using zoo::test::error_of;
using zoo::test::put_vehicle;

namespace {

// B windows of T = 10, F = 8 frames: the target, a preceding vehicle 20 m
// ahead, a right-following one 15 m behind and a far preceding-left one
// 80 m ahead; other slots empty.
zoo::Batch small_batch(int64_t B = 4, int64_t T = 10, int64_t F = 8) {
  zoo::Batch batch = zoo::Batch::empty(B, T, F);
  for (int64_t b = 0; b < B; ++b) {
    const float k = static_cast<float>(b);
    put_vehicle(batch, b, 0, 0.0f, 0.0f, 20.0f + k, 0.0f, 0.3f * (k - 1.5f));
    put_vehicle(batch, b, 1, 20.0f, 0.2f, 18.0f, 0.0f);
    put_vehicle(batch, b, 8, -15.0f, -3.6f, 23.0f - k, 0.1f);
    put_vehicle(batch, b, 3, 80.0f, 3.6f, 25.0f, 0.0f);
  }
  return batch;
}

// grip with dropout off (deterministic training steps for the tests).
std::shared_ptr<zoo::Model> grip(zoo::test::PluginModels& p, const std::string& keys = "",
                                 uint64_t seed = 0) {
  return p.build("grip", "dropout = 0.0\n" + keys, seed);
}

}  // namespace

TEST(FrameStride, ReadsEverySecondFrameAndInterpolatesBack) {
  zoo::baselines::FrameStride s{2};
  EXPECT_TRUE(
      torch::equal(s.history_frames(7, torch::kCPU), torch::tensor({0, 2, 4, 6}, torch::kLong)));
  EXPECT_TRUE(
      torch::equal(s.history_frames(6, torch::kCPU), torch::tensor({1, 3, 5}, torch::kLong)));
  EXPECT_EQ(s.future_steps(5), 3);
  EXPECT_TRUE(torch::equal(s.future_frames(5, torch::kCPU), torch::tensor({1, 3}, torch::kLong)));
  // A quantity linear in time, given at steps 1..3 (frames 2, 4, 6 after t),
  // comes back exact at frames 1..5; the value at t itself is 0.
  auto coarse = torch::tensor({2.0f, 4.0f, 6.0f}).view({1, 3, 1});
  auto fine = s.upsample(coarse, 5);
  EXPECT_TRUE(torch::allclose(fine.flatten(), torch::tensor({1.0f, 2.0f, 3.0f, 4.0f, 5.0f})));
  // Gradients flow back through the interpolation: each step collects its
  // weights over the frames (0.5 + 1 + 0.5 for steps 1 and 2; 0.5 for 3).
  auto leaf = coarse.clone().requires_grad_(true);
  s.upsample(leaf, 5).sum().backward();
  EXPECT_TRUE(torch::allclose(leaf.grad().flatten(), torch::tensor({2.0f, 2.0f, 0.5f})));
  zoo::baselines::FrameStride one{1};
  EXPECT_TRUE(torch::equal(one.upsample(coarse, 2), coarse.slice(1, 0, 2)));
}

TEST(Grip, HopOperatorsFollowTheLinksOfNearVehicles) {
  // Three vehicles in a row 20 m apart, and one far away: with links under
  // 25 m, 0-1 and 1-2 are one hop, 0-2 two hops, slot 3 alone.
  zoo::Batch batch = zoo::Batch::empty(1, 3, 2);
  put_vehicle(batch, 0, 0, 0.0f, 0.0f, 20.0f, 0.0f);
  put_vehicle(batch, 0, 1, 20.0f, 0.0f, 20.0f, 0.0f);
  put_vehicle(batch, 0, 2, 40.0f, 0.0f, 20.0f, 0.0f);
  put_vehicle(batch, 0, 3, 200.0f, 0.0f, 20.0f, 0.0f);
  auto A = zoo::baselines::GripModel::hop_operators(batch, 25.0, 2)[0];  // [3, N, N]
  ASSERT_EQ(A.sizes(), (std::vector<int64_t>{3, 9, 9}));
  // Within two hops every pair of 0, 1, 2 is reachable: degree 3 each
  // (self included), so each nonzero entry is 1 / sqrt(3 * 3).
  const float w = 1.0f / 3.0f;
  EXPECT_FLOAT_EQ(A[0][0][0].item<float>(), w);
  EXPECT_FLOAT_EQ(A[1][0][1].item<float>(), w);
  EXPECT_FLOAT_EQ(A[1][1][2].item<float>(), w);
  EXPECT_FLOAT_EQ(A[1][0][2].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(A[2][0][2].item<float>(), w);
  EXPECT_FLOAT_EQ(A[2][0][1].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(A[0][3][3].item<float>(), 1.0f);  // alone: degree 1
  EXPECT_EQ(A.select(1, 3).slice(1, 0, 3).abs().sum().item<float>(), 0.0f);
  EXPECT_EQ(A.select(1, 5).abs().sum().item<float>(), 0.0f);  // an empty slot
  // One hop only: 0-2 is not reachable, and degrees are 2, 3, 2.
  auto B1 = zoo::baselines::GripModel::hop_operators(batch, 25.0, 1)[0];
  EXPECT_EQ(B1.size(0), 2);
  EXPECT_FLOAT_EQ(B1[1][0][1].item<float>(), 1.0f / std::sqrt(6.0f));
  EXPECT_FLOAT_EQ(B1[1][0][2].item<float>(), 0.0f);
}

TEST(Grip, PredictsEveryPresentAgentAndNothingForEmptySlots) {
  zoo::test::PluginModels p;
  auto model = p.build("grip");
  EXPECT_EQ(model->name(), "grip");
  EXPECT_TRUE(model->trainable());
  zoo::Batch batch = small_batch(2);
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  EXPECT_EQ(out.point.sizes(), (std::vector<int64_t>{2, 9, 8, 2}));
  EXPECT_FALSE(out.modes.defined());
  EXPECT_FALSE(out.point.requires_grad());
  for (int64_t n = 0; n < 9; ++n) {
    const bool present = n == 0 || n == 1 || n == 3 || n == 8;
    const float size = out.point.select(1, n).abs().sum().item<float>();
    if (present)
      EXPECT_GT(size, 0.0f) << "slot " << n;
    else
      EXPECT_EQ(size, 0.0f) << "slot " << n;
  }
  // Anchored at each agent's last position (an untrained step is small).
  EXPECT_NEAR(out.point[0][1][0][0].item<float>(), 20.0f, 3.0f);
  EXPECT_NEAR(out.point[0][8][0][1].item<float>(), -3.6f, 3.0f);
  // Dropout (0.5 by default) is off in predict.
  EXPECT_TRUE(torch::equal(out.point, model->predict(batch, {}).point));
}

TEST(Grip, NeighboursReachTheTargetOnlyThroughTheGraph) {
  zoo::test::PluginModels p;
  auto model = grip(p, "max_hop = 1\n");
  zoo::Batch batch = small_batch(2);
  zoo::test::train_steps(*model, batch, 3);
  auto target = [&](const zoo::Batch& b) { return model->predict(b, {}).point.select(1, 0); };
  const auto before = target(batch);
  // BatchNorm uses running statistics in predict, so windows do not mix.
  zoo::Batch far = small_batch(2);  // the far vehicle (80 m, no link) changes speed
  put_vehicle(far, 0, 3, 70.0f, 3.6f, 35.0f, 0.0f);
  EXPECT_TRUE(torch::equal(before, target(far)));
  zoo::Batch near = small_batch(2);  // the linked preceding vehicle brakes
  put_vehicle(near, 0, 1, 20.0f, 0.2f, 10.0f, 0.0f);
  auto changed = target(near);
  EXPECT_FALSE(torch::equal(before[0], changed[0]));
  EXPECT_TRUE(torch::equal(before[1], changed[1]));
}

TEST(Grip, LossCoversTheConfiguredAgents) {
  zoo::test::PluginModels p;
  zoo::Batch batch = small_batch(2), other = small_batch(2);
  other.future[0][1] += 3.0f;  // the preceding vehicle's future only
  auto all = grip(p);
  EXPECT_GT(all->loss(other)["total"].item<float>(), all->loss(batch)["total"].item<float>());
  auto on_target = grip(p, "loss_agents = 'target'\n");
  EXPECT_TRUE(torch::equal(on_target->loss(batch)["total"], on_target->loss(other)["total"]));
  zoo::Batch masked = small_batch(2), garbage = small_batch(2);
  masked.future_mask[1][0].slice(0, 3, 8) = false;
  garbage.future_mask[1][0].slice(0, 3, 8) = false;
  garbage.future[1][0].slice(0, 3, 8) = 1.0e4f;
  EXPECT_TRUE(torch::equal(all->loss(masked)["mse"], all->loss(garbage)["mse"]));
}

TEST(Grip, OverfitsOneSmallBatch) {
  zoo::test::PluginModels p;
  auto model = grip(p);
  zoo::Batch batch = small_batch();
  torch::optim::Adam adam(model->module()->parameters(), torch::optim::AdamOptions(5e-3));
  const auto fit = zoo::test::fit_steps(*model, batch, adam, 200);
  std::cout << "grip overfit: " << fit.first << " -> " << fit.last << " (x" << fit.first / fit.last
            << ") in 200 steps\n";
  EXPECT_GE(fit.first / fit.last, 10.0f);
}

TEST(Grip, SaveLoadAndSeedGiveIdenticalPredictions) {
  zoo::test::PluginModels p;
  zoo::Batch batch = small_batch();
  auto trained = grip(p, "", 1);
  zoo::test::train_steps(*trained, batch, 5);
  const std::string bytes = zoo::test::save_state(*trained);  // BatchNorm statistics included
  auto fresh = grip(p, "", 2);
  ASSERT_FALSE(torch::equal(trained->predict(batch, {}).point, fresh->predict(batch, {}).point));
  zoo::test::load_state(*fresh, bytes);
  EXPECT_TRUE(torch::equal(trained->predict(batch, {}).point, fresh->predict(batch, {}).point));

  auto a = p.build("grip", "", 7), b = p.build("grip", "", 7), c = p.build("grip", "", 8);
  EXPECT_EQ(zoo::test::save_state(*a), zoo::test::save_state(*b));
  EXPECT_TRUE(torch::equal(a->predict(batch, {}).point, b->predict(batch, {}).point));
  EXPECT_FALSE(torch::equal(a->predict(batch, {}).point, c->predict(batch, {}).point));
  // With dropout and a seed, training losses repeat too.
  torch::manual_seed(3);
  const float la = a->loss(batch)["total"].item<float>();
  torch::manual_seed(3);
  EXPECT_EQ(la, b->loss(batch)["total"].item<float>());
}

TEST(Grip, BadConfigValuesAreOneLineErrors) {
  zoo::test::PluginModels p;
  auto error = [&](const std::string& keys) { return error_of([&] { p.build("grip", keys); }); };
  EXPECT_EQ(error("channels = []\n"),
            "grip.toml: model.channels: expected a non-empty list of integers >= 1");
  EXPECT_EQ(error("channels = [64, 0]\n"),
            "grip.toml: model.channels: expected each integer from 1 to 4096, got 0");
  EXPECT_EQ(error("channels = 64\n"),
            "grip.toml: model.channels: expected an array of integers, got an integer");
  EXPECT_EQ(error("temporal_kernel = 4\n"),
            "grip.toml: model.temporal_kernel: expected an odd integer (same length out), got 4");
  EXPECT_EQ(error("temporal_kernel = 0\n"),
            "grip.toml: model.temporal_kernel: expected an integer >= 1, got 0");
  EXPECT_EQ(error("max_hop = -1\n"), "grip.toml: model.max_hop: expected an integer >= 0, got -1");
  EXPECT_EQ(error("neighbor_distance = 0\n"),
            "grip.toml: model.neighbor_distance: expected a number > 0, got 0");
  EXPECT_EQ(error("dropout = 1\n"), "grip.toml: model.dropout: expected a number in [0, 1), got 1");
  EXPECT_EQ(error("hidden = 0\n"), "grip.toml: model.hidden: expected an integer >= 1, got 0");
  EXPECT_EQ(error("layers = 0\n"), "grip.toml: model.layers: expected an integer >= 1, got 0");
  EXPECT_EQ(error("loss_agents = 'some'\n"),
            "grip.toml: model.loss_agents: expected 'all' or 'target', got 'some'");
  EXPECT_EQ(error("position_scale = 0\n"),
            "grip.toml: model.position_scale: expected a number > 0, got 0");
  EXPECT_EQ(error("frame_stride = 0\n"),
            "grip.toml: model.frame_stride: expected an integer >= 1, got 0");
}

TEST(Grip, ShippedConfigBuildsTheModel) {
  zoo::test::PluginModels p;
  for (const char* profile : {"", "quick"}) {
    zoo::Config c = zoo::Config::load(ZOO_TEST_SOURCE_DIR "/configs/models/grip.toml");
    if (*profile) c.apply_profile(profile);
    auto model = p.registries.create_model(c, zoo::WindowSpec{});
    c.mark_used("train"), c.mark_used("eval");
    c.check_unused();
    EXPECT_EQ(model->name(), "grip");
    zoo::Batch batch = small_batch(2);
    model->predict(batch, {}).validate(batch);
  }
}
