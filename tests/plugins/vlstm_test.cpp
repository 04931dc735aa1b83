// The V-LSTM model of plugins/baselines, loaded as a plugin.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "batch_builder.h"
#include "model_state.h"
#include "plugin_models.h"
#include "test_util.h"

using zoo::test::error_of;

namespace {

// vlstm built from `keys` (TOML lines of [model]) after torch::manual_seed(seed).
struct Baselines : zoo::test::PluginModels {
  std::shared_ptr<zoo::Model> vlstm(const std::string& keys = "", uint64_t seed = 0) {
    return build("vlstm", keys, seed);
  }
};

using zoo::test::put_vehicle;

// B windows: a target with a gentle lateral curve per window, a preceding
// vehicle (slot 1) and a left-alongside one (slot 4); other slots empty.
zoo::Batch small_batch(int64_t B = 4, int64_t T = 8, int64_t F = 6) {
  zoo::Batch batch = zoo::Batch::empty(B, T, F);
  for (int64_t b = 0; b < B; ++b) {
    const float k = static_cast<float>(b);
    put_vehicle(batch, b, 0, 0.0f, 0.0f, 20.0f + 2.0f * k, 0.0f, 0.4f * (k - 1.5f));
    put_vehicle(batch, b, 1, 25.0f + k, 0.2f, 22.0f - k, 0.0f);
    put_vehicle(batch, b, 4, 3.0f, 3.6f, 19.0f, -0.1f * k);
  }
  return batch;
}

using zoo::test::load_state;
using zoo::test::save_state;

torch::Tensor target(const zoo::Prediction& p) {
  return p.point.select(1, 0);
}

}  // namespace

TEST(VLstm, ShapesAndEmptySlots) {
  Baselines p;
  auto model = p.vlstm();
  EXPECT_EQ(model->name(), "vlstm");
  EXPECT_TRUE(model->trainable());
  ASSERT_NE(model->module(), nullptr);
  zoo::Batch batch = small_batch(2, 5, 7);
  batch.validate();
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  EXPECT_EQ(out.point.sizes(), (std::vector<int64_t>{2, 9, 7, 2}));
  EXPECT_FALSE(out.point.requires_grad());
  EXPECT_FALSE(out.modes.defined());
  EXPECT_FALSE(out.gaussian.defined());
  for (int64_t n = 0; n < 9; ++n) {
    const bool present = n == 0 || n == 1 || n == 4;
    const float size = out.point.select(1, n).abs().sum().item<float>();
    if (present)
      EXPECT_GT(size, 0.0f) << "slot " << n;
    else
      EXPECT_EQ(size, 0.0f) << "slot " << n;
  }
  // Starts near the agent's last position (an untrained step is small).
  EXPECT_NEAR(out.point[0][1][0][0].item<float>(), 25.0f, 5.0f);
}

TEST(VLstm, GaussianOutputFillsOneMode) {
  Baselines p;
  auto model = p.vlstm("output = 'gaussian'\n");
  zoo::Batch batch = small_batch(2, 5, 7);
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  EXPECT_EQ(out.modes.sizes(), (std::vector<int64_t>{2, 9, 1, 7, 2}));
  EXPECT_EQ(out.gaussian.sizes(), (std::vector<int64_t>{2, 9, 1, 7, 5}));
  EXPECT_TRUE(torch::equal(out.modes.select(2, 0), out.point));
  EXPECT_TRUE(torch::equal(out.gaussian.select(2, 0).slice(-1, 0, 2), out.point));
  EXPECT_EQ(out.mode_prob[0][0][0].item<float>(), 1.0f);
  EXPECT_EQ(out.mode_prob[0][2][0].item<float>(), 0.0f);  // empty slot
  auto sigma = out.gaussian.select(1, 0).slice(-1, 2, 4);
  EXPECT_GT(sigma.min().item<float>(), 0.0f);
  EXPECT_LT(out.gaussian.select(1, 0).select(-1, 4).abs().max().item<float>(), 1.0f);
  EXPECT_EQ(out.gaussian.select(1, 2).abs().sum().item<float>(), 0.0f);

  zoo::LossTerms terms = model->loss(batch);
  ASSERT_EQ(terms.count("total") + terms.count("nll") + terms.count("mse"), 3u);
  EXPECT_TRUE(torch::equal(terms["total"], terms["nll"]));
  const float first = terms["total"].item<float>();
  EXPECT_TRUE(std::isfinite(first));
  // The NLL learns: sigmas shrink around the fitted means. On noiseless
  // data it is spiky, so the test takes the best of the run.
  torch::optim::Adam adam(model->module()->parameters(), torch::optim::AdamOptions(3e-3));
  float best = first, last = first;
  for (int i = 0; i < 100; ++i) {
    adam.zero_grad();
    auto total = model->loss(batch)["total"];
    total.backward();
    adam.step();
    last = total.item<float>();
    best = std::min(best, last);
  }
  EXPECT_TRUE(std::isfinite(last));
  EXPECT_LT(best, first - 2.0f);
}

TEST(VLstm, PredictionsIgnoreOtherAgents) {
  Baselines p;
  auto model = p.vlstm();
  zoo::Batch batch = small_batch(2, 6, 5);
  zoo::Prediction before = model->predict(batch, {});

  zoo::Batch moved = small_batch(2, 6, 5);
  put_vehicle(moved, 0, 1, 40.0f, -1.0f, 12.0f, 0.5f, 1.0f);  // a different preceding vehicle
  put_vehicle(moved, 0, 7, -10.0f, -3.5f, 30.0f, 0.0f);       // and a new one in slot 7
  zoo::Prediction after = model->predict(moved, {});
  EXPECT_TRUE(torch::equal(target(before), target(after)));
  EXPECT_TRUE(torch::equal(before.point.select(1, 4), after.point.select(1, 4)));
  EXPECT_FALSE(torch::equal(before.point.select(1, 1), after.point.select(1, 1)));

  // The target's own history does matter.
  zoo::Batch own = small_batch(2, 6, 5);
  put_vehicle(own, 0, 0, 0.0f, 0.0f, 30.0f, 1.0f);
  EXPECT_FALSE(torch::equal(target(before)[0], target(model->predict(own, {}))[0]));
  EXPECT_TRUE(torch::equal(target(before)[1], target(model->predict(own, {}))[1]));
}

TEST(VLstm, LossCoversTheConfiguredAgents) {
  Baselines p;
  zoo::Batch batch = small_batch(2, 6, 5);
  zoo::Batch other = small_batch(2, 6, 5);
  other.future[0][1] += 3.0f;  // the preceding vehicle's future only
  auto on_target = p.vlstm();
  EXPECT_TRUE(torch::equal(on_target->loss(batch)["total"], on_target->loss(other)["total"]));
  auto on_all = p.vlstm("loss_agents = 'all'\n");
  EXPECT_GT(on_all->loss(other)["total"].item<float>(), on_all->loss(batch)["total"].item<float>());

  // Unobserved future frames are left out: what they hold does not count.
  zoo::Batch masked = small_batch(2, 6, 5), garbage = small_batch(2, 6, 5);
  masked.future_mask[1][0].slice(0, 2, 5) = false;
  garbage.future_mask[1][0].slice(0, 2, 5) = false;
  garbage.future[1][0].slice(0, 2, 5) = 1.0e4f;
  EXPECT_TRUE(torch::equal(on_target->loss(masked)["mse"], on_target->loss(garbage)["mse"]));
  EXPECT_FALSE(torch::equal(on_target->loss(masked)["mse"], on_target->loss(batch)["mse"]));
}

TEST(VLstm, OverfitsOneSmallBatch) {
  Baselines p;
  auto model = p.vlstm();
  zoo::Batch batch = small_batch();
  torch::optim::Adam adam(model->module()->parameters(), torch::optim::AdamOptions(1e-2));
  const auto start = std::chrono::steady_clock::now();
  const float first = model->loss(batch)["total"].item<float>();
  float last = first;
  int steps = 0;
  for (; steps < 200; ++steps) {
    adam.zero_grad();
    auto total = model->loss(batch)["total"];
    total.backward();
    adam.step();
    last = total.item<float>();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "vlstm overfit: loss " << first << " -> " << last << " (ratio " << first / last
            << ") in " << steps << " steps, " << seconds << " s\n";
  EXPECT_GE(first / last, 10.0f);
  EXPECT_LT(last, 0.05f);  // m^2: fitted to centimetres, not just to the mean motion
}

TEST(VLstm, SaveLoadGivesBitIdenticalPredictions) {
  Baselines p;
  auto trained = p.vlstm("", 1);
  zoo::Batch batch = small_batch();
  zoo::test::train_steps(*trained, batch, 5);
  const std::string bytes = save_state(*trained);
  auto fresh = p.vlstm("", 2);
  ASSERT_FALSE(
      torch::equal(target(trained->predict(batch, {})), target(fresh->predict(batch, {}))));
  load_state(*fresh, bytes);
  EXPECT_TRUE(torch::equal(trained->predict(batch, {}).point, fresh->predict(batch, {}).point));
}

TEST(VLstm, SeedDeterminesParametersAndPredictions) {
  Baselines p;
  zoo::Batch batch = small_batch();
  auto a = p.vlstm("", 7), b = p.vlstm("", 7), c = p.vlstm("", 8);
  EXPECT_EQ(save_state(*a), save_state(*b));
  EXPECT_TRUE(torch::equal(a->predict(batch, {}).point, b->predict(batch, {}).point));
  EXPECT_FALSE(torch::equal(a->predict(batch, {}).point, c->predict(batch, {}).point));
}

TEST(VLstm, DropoutIsOffInPredict) {
  Baselines p;
  auto model = p.vlstm("dropout = 0.5\nlayers = 2\n");
  zoo::Batch batch = small_batch();
  ASSERT_TRUE(model->module()->is_training());
  EXPECT_TRUE(torch::equal(model->predict(batch, {}).point, model->predict(batch, {}).point));
  EXPECT_TRUE(model->module()->is_training());  // predict restores the mode
  // Training mode does drop: two losses differ.
  EXPECT_NE(model->loss(batch)["total"].item<float>(), model->loss(batch)["total"].item<float>());
}

TEST(VLstm, WorksForAnyFutureLength) {
  Baselines p;
  auto model = p.vlstm();
  zoo::Batch short_batch = small_batch(2, 8, 3), long_batch = small_batch(2, 8, 12);
  zoo::Prediction s = model->predict(short_batch, {}), l = model->predict(long_batch, {});
  s.validate(short_batch);
  l.validate(long_batch);
  EXPECT_EQ(l.point.size(2), 12);
  // The decoder is causal: the first three steps do not depend on F.
  EXPECT_TRUE(torch::allclose(s.point, l.point.slice(2, 0, 3), 1e-5, 1e-5));
  EXPECT_TRUE(std::isfinite(model->loss(long_batch)["total"].item<float>()));
}

TEST(VLstm, BadConfigValuesAreOneLineErrors) {
  Baselines p;
  EXPECT_EQ(error_of([&] { p.vlstm("encoder_hidden = 0\n"); }),
            "vlstm.toml: model.encoder_hidden: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of([&] { p.vlstm("embedding = -3\n"); }),
            "vlstm.toml: model.embedding: expected an integer >= 1, got -3");
  EXPECT_EQ(error_of([&] { p.vlstm("decoder_hidden = 'big'\n"); }),
            "vlstm.toml: model.decoder_hidden: expected an integer, got a string");
  EXPECT_EQ(error_of([&] { p.vlstm("layers = 0\n"); }),
            "vlstm.toml: model.layers: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of([&] { p.vlstm("dropout = 1.5\n"); }),
            "vlstm.toml: model.dropout: expected a number in [0, 1), got 1.5");
  EXPECT_EQ(error_of([&] { p.vlstm("output = 'laplace'\n"); }),
            "vlstm.toml: model.output: expected 'mse' or 'gaussian', got 'laplace'");
  EXPECT_EQ(error_of([&] { p.vlstm("loss_agents = 'neighbours'\n"); }),
            "vlstm.toml: model.loss_agents: expected 'target' or 'all', got 'neighbours'");
  EXPECT_EQ(error_of([&] { p.vlstm("position_scale = 0\n"); }),
            "vlstm.toml: model.position_scale: expected a number > 0, got 0");
  EXPECT_EQ(
      error_of([&] { p.vlstm("encoder_hiden = 8\n"); }),
      "vlstm.toml: model.encoder_hiden: model 'vlstm' has no key 'encoder_hiden' (did you mean "
      "'encoder_hidden'? its keys: embedding, encoder_hidden, decoder_hidden, layers, dropout, "
      "output, loss_agents, position_scale, future_anchor, velocity_scale)");
}

TEST(VLstm, ShippedConfigBuildsTheModel) {
  Baselines p;
  for (const char* profile : {"", "quick"}) {
    zoo::Config c = zoo::Config::load(ZOO_TEST_SOURCE_DIR "/configs/models/vlstm.toml");
    if (*profile) c.apply_profile(profile);
    auto model = p.registries.create_model(c, zoo::WindowSpec{});
    c.mark_used("train"),
        c.mark_used("eval");  // the harness's table: zoo config check covers it (tests/eval)
    c.check_unused();
    EXPECT_EQ(model->name(), "vlstm");
    EXPECT_EQ(c.get_int("model.decoder_hidden"), *profile ? 48 : 128);
  }
}
