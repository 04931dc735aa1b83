// [train] augment = "rotate" (eval/pipeline/augment.h): each training
// window turned about its origin, the angles a pure function of (seed,
// epoch, batch), the same for a data-parallel rank's part.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "augment.h"
#include "tiny_experiment.h"

namespace {

zoo::Batch random_batch(int64_t B) {
  torch::manual_seed(3);
  zoo::Batch b = zoo::Batch::empty(B, 4, 5, 0.1, 3);
  b.history = torch::randn({B, 3, 4, 4});
  b.future = torch::randn({B, 3, 5, 2});
  b.history_mask.fill_(true), b.future_mask.fill_(true), b.agent_mask.fill_(true);
  return b;
}

// A source of fixed batches, to wrap.
struct Fixed : zoo::BatchSource {
  std::vector<zoo::Batch> batches;
  int64_t num_batches() const override { return static_cast<int64_t>(batches.size()); }
  int64_t num_windows() const override { return num_batches() * batches[0].batch_size(); }
  zoo::Batch batch(int64_t index, int64_t) override {
    zoo::Batch b = batches[index];
    for (at::Tensor* t : b.tensors())
      if (t->defined()) *t = t->clone();
    return b;
  }
  int64_t batch_windows(int64_t index) const override { return batches[index].batch_size(); }
};

}  // namespace

TEST(Augment, ARotationTurnsPositionsVelocitiesAndTheFutureTogether) {
  const zoo::Batch before = random_batch(2);
  zoo::Batch after = before;
  for (at::Tensor* t : after.tensors())
    if (t->defined()) *t = t->clone();
  zoo::cli::rotate_windows(after, {M_PI / 2, 0.0});
  // Window 0 turned a quarter: (x, y) -> (-y, x), in every channel pair.
  auto turned = [](const at::Tensor& t) {
    return torch::stack({-t.select(-1, 1), t.select(-1, 0)}, -1);
  };
  const at::Tensor h0 = before.history[0];
  EXPECT_TRUE(
      torch::allclose(after.history[0].slice(-1, 0, 2), turned(h0.slice(-1, 0, 2)), 1e-5, 1e-5));
  EXPECT_TRUE(
      torch::allclose(after.history[0].slice(-1, 2, 4), turned(h0.slice(-1, 2, 4)), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(after.future[0], turned(before.future[0]), 1e-5, 1e-5));
  // Window 1 not turned; distances to the origin kept everywhere.
  EXPECT_TRUE(torch::equal(after.history[1], before.history[1]));
  EXPECT_TRUE(torch::allclose(after.future.norm(2, -1), before.future.norm(2, -1), 1e-5, 1e-5));
  EXPECT_TRUE(torch::equal(after.history_mask, before.history_mask));
  EXPECT_TRUE(torch::equal(after.maneuver, before.maneuver));
}

TEST(Augment, AnglesDependOnSeedEpochAndBatchOnlyAndPartsAgree) {
  const auto a = zoo::cli::rotation_angles(7, 2, 5, 16);
  EXPECT_EQ(a, zoo::cli::rotation_angles(7, 2, 5, 16));  // resumable: the same draw again
  EXPECT_NE(a, zoo::cli::rotation_angles(7, 3, 5, 16));  // another epoch, other turns
  EXPECT_NE(a, zoo::cli::rotation_angles(7, 2, 6, 16));
  EXPECT_NE(a, zoo::cli::rotation_angles(8, 2, 5, 16));
  for (double x : a) {
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 2 * M_PI);
  }
  Fixed fixed;
  fixed.batches = {random_batch(6), random_batch(6)};
  zoo::cli::RotatedSource rotated(fixed, 7);
  const zoo::Batch whole = rotated.batch(1, 4);
  const zoo::Batch part = rotated.batch_part(1, 4, 2, 5);  // a rank's windows 2..4
  EXPECT_TRUE(torch::allclose(part.history, whole.history.slice(0, 2, 5)));
  EXPECT_TRUE(torch::allclose(part.future, whole.future.slice(0, 2, 5)));
  EXPECT_FALSE(torch::allclose(whole.future, fixed.batches[1].future));
}

TEST(Augment, TrainingWithRotationRunsAndABadValueIsOneLine) {
  zoo::test::Tiny t;
  zoo::test::Result r =
      t.zoo("train " + t.vlstm.string() + " --data " + t.dataset.string() +
            " --set train.augment=\"rotate\" --out " + (t.dir.path / "rot").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = t.zoo("config check " + t.vlstm.string() + " --set train.augment=\"spin\"");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("train.augment"), std::string::npos) << r.err;
}
