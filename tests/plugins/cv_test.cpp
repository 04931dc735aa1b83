// The constant-velocity model of plugins/baselines, loaded as a plugin.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/plugin_loader.h>

#include "test_util.h"

using zoo::test::error_of;

namespace {

struct Baselines {
  zoo::Registries registries;
  zoo::PluginLoader loader{registries};
  Baselines() { loader.load(ZOO_TEST_PLUGIN_DIR); }
  std::shared_ptr<zoo::Model> cv(const std::string& toml) {
    zoo::Config c = zoo::Config::parse(toml, "cv.toml");
    auto model = registries.create_model(c, zoo::WindowSpec{});
    c.check_unused();
    return model;
  }
};

// T = 4 history frames, F = 3 future frames, dt = 0.1 s:
//  slot 0 (target): x = 0, 1, 2, 3 with vx = 10, y = 0.5 with vy = -1;
//  slot 1: vx over the last three frames 8, 10, 12 (mean 10), last x = 20;
//  slot 3: observed only at frame 2, at x = 5 with vx = 20;
//  other slots empty.
zoo::Batch hand_made_batch() {
  const int64_t T = 4, F = 3;
  zoo::Batch b = zoo::Batch::empty(1, T, F);
  for (int t = 0; t < T; ++t) {
    b.history[0][0][t] = torch::tensor({static_cast<float>(t), 0.5f, 10.0f, -1.0f});
  }
  b.history[0][1][1] = torch::tensor({16.0f, 0.0f, 8.0f, 0.0f});
  b.history[0][1][2] = torch::tensor({18.0f, 0.0f, 10.0f, 0.0f});
  b.history[0][1][3] = torch::tensor({20.0f, 0.0f, 12.0f, 0.0f});
  b.history[0][3][2] = torch::tensor({5.0f, 1.0f, 20.0f, 0.0f});
  b.history_mask[0][0] = true;
  b.history_mask[0][1] = true;
  b.history_mask[0][3][2] = true;  // frames 0, 1 and 3 unobserved
  for (int n : {0, 1, 3})
    b.agent_mask[0][n] = true;
  return b;
}

}  // namespace

TEST(ConstantVelocity, ExtrapolatesTheLastVelocity) {
  Baselines p;
  auto model = p.cv("[model]\nname = 'cv'\n");
  zoo::Batch batch = hand_made_batch();
  batch.validate();
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  auto point = out.point.accessor<float, 4>();
  for (int f = 0; f < 3; ++f) {
    float elapsed = 0.1f * static_cast<float>(f + 1);
    EXPECT_FLOAT_EQ(point[0][0][f][0], 3.0f + 10.0f * elapsed);
    EXPECT_FLOAT_EQ(point[0][0][f][1], 0.5f - 1.0f * elapsed);
    EXPECT_FLOAT_EQ(point[0][1][f][0], 20.0f + 12.0f * elapsed);  // last velocity only
  }
  // Slot 3's last observation is one frame older: 2, 3, 4 frames ahead.
  EXPECT_FLOAT_EQ(point[0][3][0][0], 5.0f + 20.0f * 0.2f);
  EXPECT_FLOAT_EQ(point[0][3][2][0], 5.0f + 20.0f * 0.4f);
  EXPECT_FLOAT_EQ(point[0][3][2][1], 1.0f);
  // Empty slots predict zeros.
  EXPECT_EQ(out.point[0][2].abs().sum().item<float>(), 0.0f);
  EXPECT_FALSE(out.modes.defined());
}

TEST(ConstantVelocity, AveragesOverTheConfiguredFrames) {
  Baselines p;
  auto model = p.cv("[model]\nname = 'cv'\nframes = 3\n");
  zoo::Prediction out = model->predict(hand_made_batch(), {});
  // Slot 1: mean of 8, 10, 12 = 10 m/s.
  EXPECT_FLOAT_EQ(out.point[0][1][2][0].item<float>(), 20.0f + 10.0f * 0.3f);
  // Slot 3 has one observed frame among its last three: its own 20 m/s.
  EXPECT_FLOAT_EQ(out.point[0][3][0][0].item<float>(), 5.0f + 20.0f * 0.2f);
}

TEST(ConstantVelocity, UsesTheBatchFrameInterval) {
  Baselines p;
  auto model = p.cv("[model]\nname = 'cv'\n");
  zoo::Batch batch = hand_made_batch();
  batch.dt = 0.04;  // 25 Hz
  zoo::Prediction out = model->predict(batch, {});
  EXPECT_FLOAT_EQ(out.point[0][0][0][0].item<float>(), 3.0f + 10.0f * 0.04f);
}

TEST(ConstantVelocity, BadConfigValuesAreOneLineErrors) {
  Baselines p;
  EXPECT_EQ(error_of([&] { p.cv("[model]\nname = 'cv'\nframes = 0\n"); }),
            "cv.toml: model.frames: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of([&] { p.cv("[model]\nname = 'cv'\nframes = 'all'\n"); }),
            "cv.toml: model.frames: expected an integer, got a string");
  EXPECT_EQ(error_of([&] { p.cv("[model]\nname = 'cv'\nframe = 2\n"); }),
            "cv.toml: model.frame: model 'cv' has no key 'frame' (did you mean 'frames'? its keys: "
            "frames)");
  const std::string unknown = error_of([&] { p.cv("[model]\nname = 'vc'\n"); });
  EXPECT_EQ(unknown.rfind("cv.toml: model.name: unknown model 'vc' (did you mean 'cv'? known: ", 0),
            0u)
      << unknown;
  EXPECT_NE(unknown.find(" cv, "), std::string::npos) << unknown;  // the list, sorted
}

TEST(ConstantVelocity, ShippedConfigBuildsTheModel) {
  Baselines p;
  zoo::Config c = zoo::Config::load(ZOO_TEST_SOURCE_DIR "/configs/models/cv.toml");
  auto model = p.registries.create_model(c, zoo::WindowSpec{});
  c.check_unused();
  EXPECT_EQ(model->name(), "cv");
  EXPECT_FALSE(model->trainable());
  EXPECT_THROW(model->loss(hand_made_batch()), zoo::Error);
}
