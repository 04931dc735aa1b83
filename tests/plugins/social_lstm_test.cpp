// S-LSTM and CS-LSTM of plugins/baselines, loaded as a plugin (the grid
// placement itself: social_grid_test.cpp; what they share with PiP, STDAN,
// WSiP and GaVa: maneuver_models_test.cpp).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/rollout.h>

#include <cmath>
#include <iostream>

#include "batch_builder.h"
#include "grid_scene.h"
#include "model_state.h"
#include "plugin_models.h"
#include "social_lstm.h"
#include "test_util.h"

using zoo::test::error_of;
using zoo::test::put_vehicle;
using zoo::test::train_steps;

namespace {

zoo::Batch small_batch(int64_t B = 4) {
  return zoo::test::grid_scene(B);
}

torch::Tensor target(const zoo::Prediction& p) {
  return p.point.select(1, 0);
}

}  // namespace

TEST(SocialLstm, CsLstmFillsSixManeuverModesForTheTargetOnly) {
  zoo::test::PluginModels p;
  auto model = p.build("cslstm");
  EXPECT_EQ(model->name(), "cslstm");
  EXPECT_TRUE(model->trainable());
  zoo::Batch batch = small_batch(3);
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  EXPECT_EQ(out.modes.sizes(), (std::vector<int64_t>{3, 9, 6, 10, 2}));
  EXPECT_EQ(out.gaussian.sizes(), (std::vector<int64_t>{3, 9, 6, 10, 5}));
  EXPECT_FALSE(out.point.requires_grad());
  // Mode probabilities are P(lateral) P(longitudinal): they sum to 1.
  EXPECT_TRUE(torch::allclose(out.mode_prob.select(1, 0).sum(-1), torch::ones({3})));
  // The point is the most probable mode's mean.
  for (int64_t b = 0; b < 3; ++b) {
    const int64_t best = out.mode_prob[b][0].argmax().item<int64_t>();
    EXPECT_TRUE(torch::equal(out.point[b][0], out.modes[b][0][best]));
  }
  auto sigma = out.gaussian.select(1, 0).slice(-1, 2, 4);
  EXPECT_GT(sigma.min().item<float>(), 0.0f);
  EXPECT_LT(out.gaussian.select(1, 0).select(-1, 4).abs().max().item<float>(), 1.0f);
  // Neighbours (present or not) get no prediction: the model is for the target.
  for (int64_t n = 1; n < 9; ++n) {
    EXPECT_EQ(out.point.select(1, n).abs().sum().item<float>(), 0.0f) << "slot " << n;
    EXPECT_EQ(out.mode_prob.select(1, n).abs().sum().item<float>(), 0.0f) << "slot " << n;
  }
  EXPECT_EQ(model->notes().at("point"), "mean of the most probable of 3 x 2 maneuvers");
}

TEST(SocialLstm, SLstmFillsOneGaussianMode) {
  zoo::test::PluginModels p;
  auto model = p.build("slstm");
  EXPECT_EQ(model->name(), "slstm");
  zoo::Batch batch = small_batch(2);
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  EXPECT_EQ(out.modes.sizes(), (std::vector<int64_t>{2, 9, 1, 10, 2}));
  EXPECT_TRUE(torch::equal(out.modes.select(2, 0), out.point));
  EXPECT_EQ(out.mode_prob[1][0][0].item<float>(), 1.0f);
  EXPECT_EQ(model->notes().at("point"), "Gaussian mean");
  // The interpolated 10 Hz frames sit between the 5 Hz steps the network predicts.
  auto mean = out.point[0][0];  // [F, 2]
  EXPECT_TRUE(torch::allclose(mean[2], 0.5 * (mean[1] + mean[3]), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(mean[0], 0.5 * mean[1], 1e-5, 1e-5));  // from the origin
}

TEST(SocialLstm, LongitudinalManeuverIsBrakingBelowFourFifthsOfTheHistorySpeed) {
  zoo::Batch batch = zoo::Batch::empty(4, 10, 10);
  put_vehicle(batch, 0, 0, 0.0f, 0.0f, 20.0f, 0.0f);  // constant speed: normal
  for (int64_t b = 1; b < 4; ++b)
    put_vehicle(batch, b, 0, 0.0f, 0.0f, 20.0f, 0.0f);
  // Window 1: the future at 10 m/s (half the history's 20): braking.
  // Window 2: at 17 m/s (0.85): normal. Window 3: no observed future: normal.
  for (int64_t f = 0; f < 10; ++f) {
    batch.future[1][0][f][0] = 10.0f * 0.1f * static_cast<float>(f + 1);
    batch.future[2][0][f][0] = 17.0f * 0.1f * static_cast<float>(f + 1);
  }
  batch.future_mask[3][0] = false;
  auto label = zoo::baselines::SocialLstmModel::longitudinal_maneuver(batch);
  EXPECT_TRUE(torch::equal(label, torch::tensor({0, 1, 0, 0}, torch::kLong)));
  // The ratio is the threshold: at 0.9, 17/20 brakes too.
  EXPECT_EQ(zoo::baselines::SocialLstmModel::longitudinal_maneuver(batch, 0.9)[2].item<int64_t>(),
            1);
}

TEST(SocialLstm, PretrainsWithMseThenSwitchesToNllAndCrossEntropy) {
  zoo::test::PluginModels p;
  auto model = p.build("cslstm", "pretrain_epochs = 2\n");
  zoo::Batch batch = small_batch();
  EXPECT_FALSE(model->begin_epoch(0));
  zoo::LossTerms mse_phase = model->loss(batch);
  EXPECT_TRUE(torch::equal(mse_phase["total"], mse_phase["mse"]));
  EXPECT_TRUE(mse_phase["total"].requires_grad());
  EXPECT_FALSE(mse_phase["nll"].requires_grad());  // logged, not trained
  EXPECT_FALSE(model->begin_epoch(1));
  EXPECT_TRUE(model->begin_epoch(2));  // the objective changes: a fresh best.pt
  zoo::LossTerms nll_phase = model->loss(batch);
  EXPECT_NEAR(
      nll_phase["total"].item<float>(),
      (nll_phase["nll"] + nll_phase["lateral_ce"] + nll_phase["longitudinal_ce"]).item<float>(),
      1e-5);
  EXPECT_FALSE(nll_phase["mse"].requires_grad());
  EXPECT_FALSE(model->begin_epoch(3));
  // No pre-training: NLL from the first epoch, and no switch.
  auto direct = p.build("slstm", "pretrain_epochs = 0\n");
  EXPECT_FALSE(direct->begin_epoch(0));
  zoo::LossTerms terms = direct->loss(batch);
  EXPECT_TRUE(torch::equal(terms["total"], terms["nll"]));
  EXPECT_EQ(terms.count("lateral_ce"), 0u);
}

TEST(SocialLstm, LossLeavesOutUnobservedFutureFrames) {
  zoo::test::PluginModels p;
  auto model = p.build("cslstm", "frame_stride = 1\n");
  zoo::Batch masked = small_batch(), garbage = small_batch();
  masked.future_mask[1][0].slice(0, 4, 10) = false;
  garbage.future_mask[1][0].slice(0, 4, 10) = false;
  garbage.future[1][0].slice(0, 4, 10) = 1.0e4f;
  EXPECT_TRUE(torch::equal(model->loss(masked)["mse"], model->loss(garbage)["mse"]));
  // Neighbours' futures are not the model's to predict.
  zoo::Batch other = small_batch();
  other.future[0][1] += 3.0f;
  EXPECT_TRUE(torch::equal(model->loss(small_batch())["mse"], model->loss(other)["mse"]));
}

TEST(SocialLstm, PoolingAndManeuversAreSwitchable) {
  zoo::test::PluginModels p;
  zoo::Batch batch = small_batch(2);
  // CS-LSTM without maneuvers (the paper's "CS-LSTM" row) and S-LSTM with conv pooling.
  auto cs_plain = p.build("cslstm", "maneuvers = false\n");
  EXPECT_EQ(cs_plain->predict(batch, {}).modes.size(2), 1);
  EXPECT_EQ(cs_plain->loss(batch).count("lateral_ce"), 0u);
  auto s_conv = p.build("slstm", "pooling = 'conv'\nmaneuvers = true\n");
  EXPECT_EQ(s_conv->predict(batch, {}).modes.size(2), 6);
  // The two poolings have different parameters.
  auto names = [](zoo::Model& m) {
    std::string all;
    for (const auto& item : m.module()->named_parameters())
      all += item.key() + " ";
    return all;
  };
  EXPECT_NE(names(*p.build("slstm")).find("pool_fc"), std::string::npos);
  EXPECT_NE(names(*p.build("cslstm")).find("conv_3x1"), std::string::npos);
  EXPECT_EQ(names(*p.build("cslstm")).find("pool_fc"), std::string::npos);
}

TEST(SocialLstm, DecoderOutputIsAPositionOrADisplacementPerStep) {
  zoo::test::PluginModels p;
  zoo::Batch batch = small_batch(1);
  for (const char* output : {"position", "displacement"}) {
    auto model = p.build("slstm", std::string("frame_stride = 1\nfuture_anchor = 'last-position'\n"
                                              "decoder_output = '") +
                                      output + "'\n");
    // A head that ignores the LSTM and says mu = (1, 0) scale units (10 m).
    {
      torch::NoGradGuard no_grad;
      for (const auto& item : model->module()->named_parameters()) {
        if (item.key() == "head.weight") item.value().zero_();
        if (item.key() == "head.bias")
          item.value().copy_(torch::tensor({1.0f, 0.0f, 0.0f, 0.0f, 0.0f}));
      }
    }
    auto x = model->predict(batch, {}).point[0][0].select(-1, 0);  // [F] metres
    for (int64_t f = 0; f < x.size(0); ++f) {
      const float expected = std::string(output) == "position" ? 10.0f : 10.0f * (f + 1);
      EXPECT_NEAR(x[f].item<float>(), expected, 1e-4) << output << " frame " << f;
    }
  }
  // On the constant-velocity anchor the same head gives the CV roll-out plus 10 m.
  auto model = p.build("slstm", "frame_stride = 1\ndecoder_output = 'position'\n");
  {
    torch::NoGradGuard no_grad;
    for (const auto& item : model->module()->named_parameters()) {
      if (item.key() == "head.weight") item.value().zero_();
      if (item.key() == "head.bias")
        item.value().copy_(torch::tensor({1.0f, 0.0f, 0.0f, 0.0f, 0.0f}));
    }
  }
  auto cv = zoo::nn::constant_velocity_rollout(batch)[0][0];  // [F, 2]
  EXPECT_GT(cv[-1][0].item<float>(), 1.0f);                   // the target moves
  auto point = model->predict(batch, {}).point[0][0];         // [F, 2]
  EXPECT_TRUE(torch::allclose(point.select(-1, 0), cv.select(-1, 0) + 10.0f, 1e-5, 1e-4));
  EXPECT_TRUE(torch::allclose(point.select(-1, 1), cv.select(-1, 1), 1e-5, 1e-4));
}

// The history's velocities reach the prediction only with velocity_input.
TEST(SocialLstm, VelocityInputIsSwitchable) {
  zoo::test::PluginModels p;
  zoo::Batch batch = small_batch(1);
  zoo::Batch faster = small_batch(1);
  faster.history.select(-1, 2).mul_(1.5);  // vx of every slot, positions kept
  for (bool fed : {true, false}) {
    auto model =
        p.build("slstm", std::string("future_anchor = 'last-position'\nvelocity_input = ") +
                             (fed ? "true" : "false") + "\n");
    const bool same =
        torch::equal(target(model->predict(batch, {})), target(model->predict(faster, {})));
    EXPECT_EQ(same, !fed) << "velocity_input = " << fed;
  }
}

TEST(SocialLstm, BadConfigValuesAreOneLineErrors) {
  zoo::test::PluginModels p;
  auto error = [&](const char* name, const std::string& keys) {
    return error_of([&] { p.build(name, keys); });
  };
  EXPECT_EQ(error("cslstm", "future_anchor = 'first'\n"),
            "cslstm.toml: model.future_anchor: expected 'constant-velocity' or 'last-position', "
            "got 'first'");
  EXPECT_EQ(error("cslstm", "encoder_hidden = 0\n"),
            "cslstm.toml: model.encoder_hidden: expected an integer >= 1, got 0");
  EXPECT_EQ(error("cslstm", "embedding = 0\n"),
            "cslstm.toml: model.embedding: expected an integer >= 1, got 0");
  EXPECT_EQ(error("cslstm", "decoder_hidden = -1\n"),
            "cslstm.toml: model.decoder_hidden: expected an integer >= 1, got -1");
  EXPECT_EQ(error("cslstm", "dynamics_embedding = 0\n"),
            "cslstm.toml: model.dynamics_embedding: expected an integer >= 1, got 0");
  EXPECT_EQ(error("cslstm", "pooling = 'max'\n"),
            "cslstm.toml: model.pooling: expected 'conv' or 'fc', got 'max'");
  EXPECT_EQ(error("slstm", "pooling = 'max'\n"),
            "slstm.toml: model.pooling: expected 'conv' or 'fc', got 'max'");
  EXPECT_EQ(error("cslstm", "conv_depth = 0\n"),
            "cslstm.toml: model.conv_depth: expected an integer >= 1, got 0");
  EXPECT_EQ(error("cslstm", "conv_3x1_depth = 0\n"),
            "cslstm.toml: model.conv_3x1_depth: expected an integer >= 1, got 0");
  EXPECT_EQ(error("slstm", "social_embedding = 0\n"),
            "slstm.toml: model.social_embedding: expected an integer >= 1, got 0");
  EXPECT_EQ(error("cslstm", "maneuvers = 'yes'\n"),
            "cslstm.toml: model.maneuvers: expected a boolean, got a string");
  EXPECT_EQ(error("cslstm", "decoder_output = 'velocity'\n"),
            "cslstm.toml: model.decoder_output: expected 'position' or 'displacement', got "
            "'velocity'");
  EXPECT_EQ(error("cslstm", "grid_length = 4\n"),
            "cslstm.toml: model.grid_length: expected an integer >= 5, got 4");
  EXPECT_EQ(error("slstm", "grid_length = 0\n"),
            "slstm.toml: model.grid_length: expected an integer >= 1, got 0");
  EXPECT_EQ(error("cslstm", "grid_cell = 0\n"),
            "cslstm.toml: model.grid_cell: expected a number > 0, got 0");
  EXPECT_EQ(error("cslstm", "pretrain_epochs = -1\n"),
            "cslstm.toml: model.pretrain_epochs: expected an integer >= 0, got -1");
  EXPECT_EQ(error("cslstm", "position_scale = -2\n"),
            "cslstm.toml: model.position_scale: expected a number > 0, got -2");
  EXPECT_EQ(error("cslstm", "velocity_input = 1\n"),
            "cslstm.toml: model.velocity_input: expected a boolean, got an integer");
  EXPECT_EQ(error("slstm", "velocity_scale = 0\n"),
            "slstm.toml: model.velocity_scale: expected a number > 0, got 0");
  EXPECT_EQ(error("cslstm", "frame_stride = 0\n"),
            "cslstm.toml: model.frame_stride: expected an integer >= 1, got 0");
  EXPECT_EQ(error("slstm", "grid = 'hex'\n"),
            "slstm.toml: model.grid: expected 'lanes' or 'metric', got 'hex'");
  EXPECT_EQ(error("slstm", "grid = 'metric'\nmetric_cells = 0\n"),
            "slstm.toml: model.metric_cells: expected an integer >= 1, got 0");
  EXPECT_EQ(error("slstm", "grid = 'metric'\nmetric_size = -1.0\n"),
            "slstm.toml: model.metric_size: expected a number > 0, got -1");
  EXPECT_EQ(error("slstm", "grid = 'metric'\npooling = 'conv'\n"),
            "slstm.toml: model.pooling: the metric grid pools with \"fc\" (Alahi et al.'s sum "
            "pooling)");
  EXPECT_EQ(error("cslstm", "grid = 'metric'\n")
                .rfind("cslstm.toml: model.grid: model 'cslstm' "
                       "has no key 'grid'",
                       0),
            0u);
  EXPECT_EQ(error("cslstm", "manuevers = true\n"),
            "cslstm.toml: model.manuevers: model 'cslstm' has no key 'manuevers' (did you mean "
            "'maneuvers'? its keys: embedding, encoder_hidden, dynamics_embedding, pooling, "
            "conv_depth, conv_3x1_depth, social_embedding, grid_length, grid_cell, "
            "decoder_hidden, maneuvers, decoder_output, pretrain_epochs, frame_stride, "
            "position_scale, velocity_input, velocity_scale, future_anchor)");
}
