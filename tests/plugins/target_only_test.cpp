// PredictOptions::target_only: every shipped model predicts the same target
// (slot 0) with it as without it; the models that skip work for it leave
// the other slots empty. The quick profile of each shipped config, on
// zoo check's scenes (road included).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>

#include <zoo/config.h>
#include <zoo/testing/scenes.h>

#include "plugin_models.h"

namespace {

// Each field of slot 0, the largest difference either way beyond float
// rounding of the value (one part in 10^6: 1.5e-5 m at 100 m).
double target_difference(const zoo::Prediction& a, const zoo::Prediction& b) {
  double worst = 0.0;
  auto compare = [&](const at::Tensor& x, const at::Tensor& y, const char* field) {
    ASSERT_EQ(x.defined(), y.defined()) << field;
    if (!x.defined()) return;
    ASSERT_EQ(x.sizes(), y.sizes()) << field;
    auto d = (x.select(1, 0) - y.select(1, 0)).abs() - 1e-6 * x.select(1, 0).abs();
    worst = std::max(worst, d.max().item<double>());
  };
  compare(a.point, b.point, "point");
  compare(a.modes, b.modes, "modes");
  compare(a.mode_prob, b.mode_prob, "mode_prob");
  compare(a.samples, b.samples, "samples");
  compare(a.gaussian, b.gaussian, "gaussian");
  return worst;
}

class TargetOnly : public ::testing::TestWithParam<std::string> {};

TEST_P(TargetOnly, PredictsTheSameTarget) {
  static zoo::test::PluginModels models;
  const std::string name = GetParam();
  zoo::Config config =
      zoo::Config::load(std::string(ZOO_TEST_SOURCE_DIR) + "/configs/models/" + name + ".toml");
  if (name != "cv") config.apply_profile("quick");
  const zoo::check::SceneShape shape{30, 50, 0.1};
  zoo::WindowSpec window;
  window.history = shape.history, window.future = shape.future;
  torch::manual_seed(0);
  auto model = models.registries.create_model(config, window);
  zoo::Batch batch = zoo::check::scene_batch(6, shape, 3);
  zoo::PredictOptions all, target;
  target.target_only = true;
  torch::manual_seed(11);
  zoo::Prediction every = model->predict(batch, all);
  torch::manual_seed(11);
  zoo::Prediction only = model->predict(batch, target);
  only.validate(batch);
  // The same products over fewer rows may round differently in the last bit.
  EXPECT_LT(target_difference(every, only), 1e-5) << name;
  // What they skipped: giraffe, rhino and vlstm predict nothing for the
  // neighbours (scene 3 has some), the others may.
  if (name == "giraffe" || name == "rhino" || name == "vlstm") {
    const at::Tensor& p = only.point;
    EXPECT_EQ(p.narrow(1, 1, p.size(1) - 1).abs().max().item<double>(), 0.0) << name;
    EXPECT_GT(every.point.narrow(1, 1, p.size(1) - 1).abs().max().item<double>(), 0.0) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, TargetOnly,
                         ::testing::Values("cv", "vlstm", "slstm", "cslstm", "grip", "pip", "stdan",
                                           "wsip", "gava", "gameformer", "multipath", "giraffe",
                                           "rhino", "rhino-wo-hg", "rhino-wo-mm", "rhino-wo-pdl"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
