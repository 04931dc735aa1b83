// The model's tests: the conformance check every zoo model passes, and a
// check that its loss learns. Built against the installed SDK (zoo::testing);
// run with `ctest --test-dir build`.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/error.h>
#include <zoo/testing/batch_builder.h>
#include <zoo/testing/check.h>

#include "../src/model.h"

namespace {

zoo::Config model_config() {
  return zoo::Config::parse("[model]\nname = '" ZOO_MODEL_NAME "'\n", "test.toml").table("model");
}

// Windows of T 30, F 50 at 10 Hz: what check_model's scenes have.
std::shared_ptr<zoo::Model> build(uint64_t seed) {
  torch::manual_seed(seed);
  return std::make_unique<zoo_model::LinearMotionModel>(model_config(), zoo::WindowSpec{});
}

TEST(Model, PassesTheConformanceCheck) {
  const zoo::testing::CheckReport report = zoo::testing::check_model(build);
  EXPECT_TRUE(report.passed()) << report.summary(ZOO_MODEL_NAME);
}

TEST(Model, LossFallsOnABatchItCanFit) {
  zoo::Batch batch = zoo::Batch::empty(8, 30, 50);
  for (int64_t b = 0; b < 8; ++b)  // the target drifting left, a neighbour ahead
    zoo::testing::put_vehicle(batch, b, 0, 0, 0, 20 + b, 0, 0.3f);
  for (int64_t b = 0; b < 8; ++b)
    zoo::testing::put_vehicle(batch, b, 1, 30, 0, 18, 0);
  auto model = build(0);
  torch::optim::Adam adam(model->module()->parameters(), 1e-2);
  const double first = model->loss(batch).at("total").item<double>();
  for (int step = 0; step < 100; ++step) {
    adam.zero_grad();
    model->loss(batch).at("total").backward();
    adam.step();
  }
  EXPECT_LT(model->loss(batch).at("total").item<double>(), 0.2 * first);
}

TEST(Model, RefusesABatchOfAnotherWindowShape) {
  auto model = build(0);
  try {
    model->predict(zoo::Batch::empty(2, 30, 40), {});
    FAIL() << "a batch of F 40 accepted";
  } catch (const zoo::Error& e) {
    EXPECT_NE(std::string(e.what()).find("built for windows of T 30, F 50"), std::string::npos)
        << e.what();
  }
}

TEST(Model, RejectsAnUndeclaredKeyThroughTheSchema) {
  const zoo::Config c = zoo::Config::parse("[model]\nhiden = 8\n", "bad.toml").table("model");
  try {
    zoo_model::LinearMotionModel::schema().check(c, "model '" ZOO_MODEL_NAME "'");
    FAIL() << "hiden accepted";
  } catch (const zoo::Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'hidden'"), std::string::npos) << e.what();
  }
}

}  // namespace
