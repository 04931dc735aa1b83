// What PiP, STDAN, WSiP and GaVa share with S-LSTM and CS-LSTM (the
// maneuver-based decoder of plugins/baselines/src/maneuver_model.h),
// checked for each: the six modes for the target only, only grid
// neighbours mattering, learning one small batch, save / load and seeds,
// the shipped configs. Each model's own part: pip_test.cpp,
// stdan_test.cpp, wsip_test.cpp, gava_test.cpp.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "grid_scene.h"
#include "model_state.h"
#include "plugin_models.h"

using zoo::test::grid_scene;
using zoo::test::put_vehicle;
using zoo::test::train_steps;

namespace {

// The four of Wu et al.'s table, and with S-LSTM and CS-LSTM all six
// models on ManeuverModel.
const std::vector<std::string> kModels = {"pip", "stdan", "wsip", "gava"};
const std::vector<std::string> kAll = {"slstm", "cslstm", "pip", "stdan", "wsip", "gava"};

// The target's point prediction [B, F, 2].
torch::Tensor target(const zoo::Prediction& p) {
  return p.point.select(1, 0);
}

// The scene with the following vehicle within the grid (10 m behind), so
// that PiP's plan slot holds a vehicle.
zoo::Batch scene(int64_t B = 4) {
  zoo::Batch batch = grid_scene(B);
  for (int64_t b = 0; b < B; ++b)
    put_vehicle(batch, b, 2, -10.0f, 0.0f, 22.0f, 0.0f);
  return batch;
}

}  // namespace

TEST(ManeuverModels, FillSixManeuverModesForTheTargetOnly) {
  zoo::test::PluginModels p;
  for (const auto& name : kModels) {
    auto model = p.build(name);
    EXPECT_EQ(model->name(), name);
    EXPECT_TRUE(model->trainable());
    zoo::Batch batch = scene(3);
    zoo::Prediction out = model->predict(batch, {});
    out.validate(batch);
    EXPECT_EQ(out.modes.sizes(), (std::vector<int64_t>{3, 9, 6, 10, 2})) << name;
    EXPECT_TRUE(torch::allclose(out.mode_prob.select(1, 0).sum(-1), torch::ones({3}))) << name;
    for (int64_t n = 1; n < 9; ++n)
      EXPECT_EQ(out.point.select(1, n).abs().sum().item<float>(), 0.0f) << name << " slot " << n;
    EXPECT_TRUE(torch::isfinite(out.gaussian).all().item<bool>()) << name;
  }
}

TEST(ManeuverModels, OnlyNeighboursInTheGridChangeTheTargetsPrediction) {
  zoo::test::PluginModels p;
  for (const auto& name : kAll) {
    auto model = p.build(name, "frame_stride = 1\n");
    zoo::Batch batch = grid_scene(2);  // the follower 60 m behind: off the grid
    train_steps(*model, batch, 3);
    zoo::Prediction before = model->predict(batch, {});
    zoo::Batch off_grid = grid_scene(2);
    put_vehicle(off_grid, 0, 2, -45.0f, 0.5f, 30.0f, 0.0f);
    EXPECT_TRUE(torch::equal(target(before), target(model->predict(off_grid, {})))) << name;
    zoo::Batch in_grid = grid_scene(2);  // the preceding vehicle moves within the grid
    put_vehicle(in_grid, 0, 1, 12.0f, 0.1f, 15.0f, 0.0f);
    auto moved = target(model->predict(in_grid, {}));
    EXPECT_FALSE(torch::equal(target(before)[0], moved[0])) << name;
    EXPECT_TRUE(torch::equal(target(before)[1], moved[1])) << name;  // the other window
    zoo::Batch shadowed = grid_scene(2);  // a farther car in the left car's cell loses it
    put_vehicle(shadowed, 0, 3, 2.0f, 3.6f, 25.0f, 0.0f);
    EXPECT_TRUE(torch::equal(target(before), target(model->predict(shadowed, {})))) << name;
  }
}

TEST(ManeuverModels, OverfitOneSmallBatch) {
  zoo::test::PluginModels p;
  for (const auto& name : kAll) {
    auto model = p.build(name);
    // PiP's plan vehicle on the grid; the others the scene S-LSTM and
    // CS-LSTM were always fitted on (S-LSTM's fully connected pooling fits
    // the one with the extra follower more slowly: x6.8 in 200 steps).
    zoo::Batch batch = name == "pip" ? scene() : grid_scene();
    torch::optim::Adam adam(model->module()->parameters(), torch::optim::AdamOptions(1e-2));
    const auto mse = zoo::test::fit_steps(*model, batch, adam, 200);
    std::cout << name << " overfit (MSE phase): " << mse.first << " -> " << mse.last << " (x"
              << mse.first / mse.last << ") in 200 steps\n";
    EXPECT_GE(mse.first / mse.last, 10.0f) << name;
    // The NLL phase learns too: its best value falls well below its first.
    model->begin_epoch(5);  // the first NLL epoch (pretrain_epochs defaults to 5)
    const auto nll = zoo::test::fit_steps(*model, batch, adam, 100);
    EXPECT_TRUE(std::isfinite(nll.best)) << name;
    EXPECT_LT(nll.best, nll.first - 1.0f) << name;
  }
}

TEST(ManeuverModels, SaveLoadAndSeedGiveIdenticalPredictions) {
  zoo::test::PluginModels p;
  zoo::Batch batch = scene();
  for (const auto& name : kAll) {
    auto trained = p.build(name, "", 1);
    train_steps(*trained, batch, 5);
    const std::string bytes = zoo::test::save_state(*trained);
    auto fresh = p.build(name, "", 2);
    ASSERT_FALSE(
        torch::equal(target(trained->predict(batch, {})), target(fresh->predict(batch, {}))))
        << name;
    zoo::test::load_state(*fresh, bytes);
    zoo::Prediction a = trained->predict(batch, {}), b = fresh->predict(batch, {});
    EXPECT_TRUE(torch::equal(a.gaussian, b.gaussian)) << name;
    EXPECT_TRUE(torch::equal(a.mode_prob, b.mode_prob)) << name;
    auto x = p.build(name, "", 7), y = p.build(name, "", 7);
    EXPECT_EQ(zoo::test::save_state(*x), zoo::test::save_state(*y)) << name;
  }
}

TEST(ManeuverModels, ShippedConfigsBuildTheModels) {
  zoo::test::PluginModels p;
  for (const auto& name : kAll) {
    for (const char* profile : {"", "quick"}) {
      zoo::Config c =
          zoo::Config::load(std::string(ZOO_TEST_SOURCE_DIR "/configs/models/") + name + ".toml");
      if (*profile) c.apply_profile(profile);
      auto model = p.registries.create_model(c, zoo::WindowSpec{});
      c.mark_used("train"),
          c.mark_used("eval");  // the harness's table: zoo config check covers it (tests/eval)
      c.check_unused();
      EXPECT_EQ(model->name(), name);
      zoo::Batch batch = scene(2);
      model->predict(batch, {}).validate(batch);
    }
  }
}

TEST(ManeuverModels, ManeuversAreSwitchable) {
  zoo::test::PluginModels p;
  zoo::Batch batch = scene(2);
  for (const auto& name : kModels) {
    auto plain = p.build(name, "maneuvers = false\n");
    EXPECT_EQ(plain->predict(batch, {}).modes.size(2), 1) << name;
    EXPECT_EQ(plain->loss(batch).count("lateral_ce"), 0u) << name;
    EXPECT_EQ(plain->notes().at("point"), "Gaussian mean") << name;
  }
}
