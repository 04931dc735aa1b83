// zoo::testing (eval/testing): `zoo check` as a library call, what a
// plugin's own tests run. A model that reads the future fails causality; a
// causal one passes every property.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <zoo/nn/rollout.h>
#include <zoo/testing/check.h>

namespace {

// Constant velocity, optionally nudged by the ground-truth future.
class RolloutModel : public zoo::Model {
 public:
  explicit RolloutModel(bool peek) : peek_(peek) {}
  std::string name() const override { return peek_ ? "peeking" : "rollout"; }
  zoo::Prediction predict(const zoo::Batch& batch, const zoo::PredictOptions&) override {
    zoo::Prediction p;
    p.point = zoo::nn::constant_velocity_rollout(batch);  // [B, N, F, 2]
    if (peek_) p.point = p.point + 1e-3 * batch.future;
    p.point = p.point * batch.agent_mask.view({batch.batch_size(), -1, 1, 1});
    return p;
  }

 private:
  bool peek_;
};

zoo::testing::CheckOptions small() {
  zoo::testing::CheckOptions o;
  o.windows = 8, o.history = 10, o.future = 12;
  return o;
}

TEST(Testing, CheckModelPassesACausalModel) {
  auto report = zoo::testing::check_model(
      [](uint64_t) { return std::make_shared<RolloutModel>(false); }, small());
  EXPECT_TRUE(report.passed()) << report.summary("rollout");
  EXPECT_EQ(report.properties.size(), 8u);
  EXPECT_NE(report.summary("rollout").find("rollout: 8 of 8 properties passed"), std::string::npos);
}

TEST(Testing, CheckModelFailsAModelThatReadsTheFuture) {
  auto report = zoo::testing::check_model(
      [](uint64_t) { return std::make_shared<RolloutModel>(true); }, small());
  EXPECT_FALSE(report.passed());
  bool causality_failed = false;
  for (const auto& p : report.properties)
    causality_failed |= p.name == "causality" && p.status == zoo::check::Property::Status::kFail;
  EXPECT_TRUE(causality_failed) << report.summary("peeking");
}

}  // namespace
