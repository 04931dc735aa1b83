// zoo_metrics against numbers worked out by hand on tiny batches: the
// target's errors are 3-4-5 triangles and the like, so every value is exact.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <zoo/config.h>
#include <zoo/eval/evaluation.h>
#include <zoo/eval/metrics.h>
#include <zoo/json.h>
#include <zoo/registry.h>

#include "test_util.h"

namespace {

using zoo::eval::Protocol;
using zoo::test::error_of;

constexpr int64_t kF = 4;  // future frames; horizons {2, 4}
const zoo::eval::Horizons kHorizons = {2, 4};
const double kLog2Pi = std::log(2 * M_PI);

// The view t[i0][i1]...
at::Tensor view(at::Tensor t, std::initializer_list<int64_t> index) {
  for (int64_t i : index)
    t = t.select(0, i);
  return t;
}
void put(const at::Tensor& t, std::initializer_list<int64_t> index, std::vector<float> values) {
  at::Tensor v = view(t, index);
  v.copy_(at::tensor(values).reshape(v.sizes()));
}

// Ground truth of the target at frame f (0-based): (2 (f+1), 0.5 (f+1)), observed.
zoo::Batch make_batch(int64_t B) {
  zoo::Batch batch = zoo::Batch::empty(B, 2, kF);
  for (int64_t b = 0; b < B; ++b) {
    batch.agent_mask[b][0] = true;
    for (int64_t f = 0; f < kF; ++f) {
      put(batch.future, {b, 0, f}, {2.0f * (f + 1), 0.5f * (f + 1)});
      batch.future_mask[b][0][f] = true;
    }
  }
  return batch;
}

using Errors = std::vector<std::pair<float, float>>;  // (dx, dy) per future frame

// Writes ground truth + errors into the target's [.., F, 2] slice at `index`.
void put_track(const at::Tensor& t, std::initializer_list<int64_t> index, const zoo::Batch& batch,
               int64_t b, const Errors& errors) {
  for (int64_t f = 0; f < kF; ++f)
    view(t, index)[f].copy_(batch.future[b][0][f] +
                            at::tensor({errors[f].first, errors[f].second}));
}

zoo::Prediction point_prediction(const zoo::Batch& batch, const std::vector<Errors>& errors) {
  zoo::Prediction p;
  p.point = at::zeros_like(batch.future);
  for (std::size_t b = 0; b < errors.size(); ++b)
    put_track(p.point, {static_cast<int64_t>(b), 0}, batch, b, errors[b]);
  return p;
}

// Window 0 errors 0, 5, 1, 10 m; window 1 errors 0, 0, 0, 5 m.
const std::vector<Errors> kTwoWindows = {{{0, 0}, {3, 4}, {0, 1}, {6, 8}},
                                         {{0, 0}, {0, 0}, {0, 0}, {3, 4}}};

TEST(Metrics, PointRmseLateralLongitudinalAdeFde) {
  zoo::Batch batch = make_batch(2);
  zoo::eval::DisplacementSums sums(Protocol::kPoint);
  sums.add(point_prediction(batch, kTwoWindows), batch);
  EXPECT_EQ(sums.windows(), 2);
  EXPECT_EQ(sums.k(), 1);
  EXPECT_NEAR(sums.rmse(2), std::sqrt((25.0 + 0) / 2), 1e-9);  // not an average up to h
  EXPECT_NEAR(sums.rmse(4), std::sqrt((100.0 + 25) / 2), 1e-9);
  EXPECT_NEAR(sums.rmse_lat(4), std::sqrt((64.0 + 16) / 2), 1e-9);  // y
  EXPECT_NEAR(sums.rmse_lon(4), std::sqrt((36.0 + 9) / 2), 1e-9);   // x
  EXPECT_NEAR(sums.rmse_lat(2), std::sqrt(16.0 / 2), 1e-9);
  EXPECT_NEAR(sums.rmse_lon(2), std::sqrt(9.0 / 2), 1e-9);
  EXPECT_NEAR(sums.ade(), ((0 + 5 + 1 + 10) / 4.0 + 5 / 4.0) / 2, 1e-9);
  EXPECT_NEAR(sums.fde(), (10.0 + 5) / 2, 1e-9);
  EXPECT_DOUBLE_EQ(sums.miss_rate(), 1.0);
}

TEST(Metrics, MaskedFutureFramesAreExcluded) {
  zoo::Batch batch = make_batch(3);
  batch.future_mask[1][0][3] = false;  // window 1: frame 4 unobserved
  put(batch.future, {1, 0, 3}, {1000, -1000});
  batch.future_mask[2][0].fill_(false);  // window 2: nothing observed
  std::vector<Errors> errors = kTwoWindows;
  errors.push_back({{7, 7}, {7, 7}, {7, 7}, {7, 7}});
  zoo::Prediction p = point_prediction(batch, errors);
  zoo::eval::DisplacementSums sums(Protocol::kPoint);
  sums.add(p, batch);
  EXPECT_EQ(sums.windows(), 2);
  EXPECT_EQ(sums.windows_at(2), 2);
  EXPECT_EQ(sums.windows_at(4), 1);
  EXPECT_NEAR(sums.rmse(2), std::sqrt(25.0 / 2), 1e-9);
  EXPECT_NEAR(sums.rmse(4), 10.0, 1e-9);
  EXPECT_NEAR(sums.ade(), ((0 + 5 + 1 + 10) / 4.0 + 0.0 / 3) / 2, 1e-9);
  EXPECT_NEAR(sums.fde(), 10.0, 1e-9);  // only window 0 observes frame F
  EXPECT_DOUBLE_EQ(sums.miss_rate(), 1.0);
}

// One window, K = 2: sample 0 is closer at frame 4, sample 1 at frame 2.
zoo::Prediction two_samples(const zoo::Batch& batch) {
  zoo::Prediction p = point_prediction(batch, {{{9, 9}, {9, 9}, {9, 9}, {9, 9}}});
  p.samples = at::zeros({1, zoo::kNumSlots, 2, kF, 2});
  put_track(p.samples, {0, 0, 0}, batch, 0, {{0, 0}, {3, 4}, {0, 0}, {0, 1}});
  put_track(p.samples, {0, 0, 1}, batch, 0, {{0, 0}, {0, 1}, {0, 0}, {6, 8}});
  return p;
}

TEST(Metrics, BestOfKTakesTheMinimumPerHorizon) {
  zoo::Batch batch = make_batch(1);
  zoo::eval::DisplacementSums sums(Protocol::kBestOfK);
  sums.add(two_samples(batch), batch);
  EXPECT_EQ(sums.k(), 2);
  EXPECT_NEAR(sums.rmse(2), 1.0, 1e-9);  // sample 1
  EXPECT_NEAR(sums.rmse(4), 1.0, 1e-9);  // sample 0
  EXPECT_NEAR(sums.rmse_lat(4), 1.0, 1e-9);
  EXPECT_NEAR(sums.rmse_lon(4), 0.0, 1e-9);
  EXPECT_NEAR(sums.ade(), (0 + 5 + 0 + 1) / 4.0, 1e-9);  // min(1.5, 2.75)
  EXPECT_NEAR(sums.fde(), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(sums.miss_rate(), 0.0);
  zoo::eval::DisplacementMetric tight(Protocol::kBestOfK, 0.5);  // min final error 1 > 0.5
  tight.add(two_samples(batch), batch);
  EXPECT_DOUBLE_EQ(tight.result().scalars.at("miss_rate"), 1.0);
}

TEST(Metrics, MeanOfKScoresTheMeanOfTheSamples) {
  zoo::Batch batch = make_batch(1);
  zoo::eval::DisplacementSums sums(Protocol::kMeanOfK);
  sums.add(two_samples(batch), batch);
  EXPECT_EQ(sums.k(), 2);
  // frame 2: mean error (1.5, 2.5); frame 4: (3, 4.5)
  EXPECT_NEAR(sums.rmse(2), std::sqrt(1.5 * 1.5 + 2.5 * 2.5), 1e-6);
  EXPECT_NEAR(sums.rmse_lon(2), 1.5, 1e-6);
  EXPECT_NEAR(sums.rmse_lat(2), 2.5, 1e-6);
  EXPECT_NEAR(sums.fde(), std::sqrt(9 + 4.5 * 4.5), 1e-6);
}

TEST(Metrics, ModesStandInForSamplesAndSamplesWin) {
  zoo::Batch batch = make_batch(1);
  zoo::Prediction with_samples = two_samples(batch);
  zoo::Prediction with_modes = with_samples;
  with_modes.modes = with_samples.samples;
  with_modes.mode_prob = at::full({1, zoo::kNumSlots, 2}, 0.5);
  with_modes.samples = at::Tensor();
  zoo::eval::DisplacementSums from_modes(Protocol::kBestOfK);
  from_modes.add(with_modes, batch);
  EXPECT_NEAR(from_modes.rmse(2), 1.0, 1e-9);
  EXPECT_NEAR(from_modes.ade(), 1.5, 1e-9);

  with_samples.modes = at::zeros({1, zoo::kNumSlots, 3, kF, 2});  // far off, ignored
  with_samples.mode_prob = at::full({1, zoo::kNumSlots, 3}, 1.0 / 3);
  zoo::eval::DisplacementSums from_samples(Protocol::kBestOfK);
  from_samples.add(with_samples, batch);
  EXPECT_EQ(from_samples.k(), 2);
  EXPECT_NEAR(from_samples.ade(), 1.5, 1e-9);
}

TEST(Metrics, BestOfKWithoutCandidatesIsAnError) {
  zoo::Batch batch = make_batch(2);
  zoo::eval::DisplacementSums sums(Protocol::kBestOfK);
  std::string e = error_of([&] { sums.add(point_prediction(batch, kTwoWindows), batch); });
  EXPECT_NE(e.find("best-of-K"), std::string::npos) << e;
  EXPECT_NE(e.find("prediction.samples"), std::string::npos) << e;
}

TEST(Metrics, MissRateThresholdIsExclusive) {
  zoo::Batch batch = make_batch(3);
  // final errors: exactly 2 m, 2.5 m, 2.5 m
  zoo::Prediction p = point_prediction(batch, {{{0, 0}, {0, 0}, {0, 0}, {0, 2}},
                                               {{0, 0}, {0, 0}, {0, 0}, {0, 2.5}},
                                               {{0, 0}, {0, 0}, {0, 0}, {1.5, 2}}});
  zoo::eval::DisplacementMetric at2(Protocol::kPoint, 2.0);
  at2.add(p, batch);
  EXPECT_NEAR(at2.result().scalars.at("miss_rate"), 2.0 / 3, 1e-12);
  zoo::eval::DisplacementMetric at25(Protocol::kPoint, 2.5);
  at25.add(p, batch);
  EXPECT_NEAR(at25.result().scalars.at("miss_rate"), 0.0, 1e-12);
}

// A gaussian [B, N, M, F, 5]: window b, mode m at params[b M + m] = (mu
// as an offset from the ground truth, sigma_x, sigma_y, rho) at every frame.
at::Tensor gaussian(const zoo::Batch& batch, int64_t M,
                    const std::vector<std::vector<float>>& params) {
  std::vector<float> flat;
  for (const auto& q : params)
    flat.insert(flat.end(), q.begin(), q.end());
  at::Tensor g = at::tensor(flat).reshape({-1, M, 1, 5}).repeat({1, 1, kF, 1});  // [B, M, F, 5]
  g.slice(-1, 0, 2) += batch.future.select(1, 0).unsqueeze(1);
  return g.unsqueeze(1).repeat({1, zoo::kNumSlots, 1, 1, 1});
}

TEST(Metrics, NllOfAUnitGaussian) {
  zoo::Batch batch = make_batch(2);
  batch.future_mask[1][0][3] = false;
  zoo::Prediction p = point_prediction(batch, kTwoWindows);
  p.gaussian = gaussian(batch, 1, {{3, 4, 1, 1, 0}, {0, 0, 1, 1, 0}});
  zoo::eval::NllSums sums;
  sums.add(p, batch);
  EXPECT_NEAR(sums.nll(2), kLog2Pi + 0.5 * 25 / 2, 1e-6);      // windows at d = 5 and d = 0
  EXPECT_NEAR(sums.nll(4), kLog2Pi + 0.5 * 25, 1e-6);          // window 1 masked at frame 4
  EXPECT_NEAR(sums.mean(), kLog2Pi + 0.5 * 25 * 4 / 7, 1e-6);  // 7 observed frames
}

TEST(Metrics, NllOfACorrelatedGaussian) {
  zoo::Batch batch = make_batch(1);
  zoo::Prediction p = point_prediction(batch, {kTwoWindows[1]});
  // gt - mu = (1, 0.5), sigma (2, 0.5), rho 0.5: z = 0.25 + 1 - 0.5 = 0.75, /(1 - rho^2) = 1
  p.gaussian = gaussian(batch, 1, {{-1, -0.5, 2, 0.5, 0.5}});
  zoo::eval::NllMetric metric(kHorizons);
  metric.add(p, batch);
  const double expected = kLog2Pi + std::log(2.0) + std::log(0.5) + 0.5 * std::log(0.75) + 0.5;
  EXPECT_NEAR(metric.result().per_horizon.at("nll").at(4), expected, 1e-6);
  EXPECT_NEAR(metric.result().scalars.at("nll_mean"), expected, 1e-6);
}

TEST(Metrics, NllOfATwoModeMixtureIsStable) {
  zoo::Batch batch = make_batch(2);
  zoo::Prediction p = point_prediction(batch, kTwoWindows);
  // window 0: p = (0.25, 0.75), modes at d = 0 and d = 5; window 1: both far
  p.gaussian =
      gaussian(batch, 2, {{0, 0, 1, 1, 0}, {3, 4, 1, 1, 0}, {100, 0, 1, 1, 0}, {200, 0, 1, 1, 0}});
  p.modes = p.gaussian.slice(-1, 0, 2).contiguous();
  p.mode_prob = at::zeros({2, zoo::kNumSlots, 2});
  put(p.mode_prob, {0, 0}, {0.25f, 0.75f});
  put(p.mode_prob, {1, 0}, {0.5f, 0.5f});
  zoo::eval::NllSums sums;
  sums.add(p, batch);
  const double w0 = kLog2Pi - std::log(0.25 + 0.75 * std::exp(-12.5));
  const double w1 = kLog2Pi + 5000 + std::log(2.0);  // 0.5 e^-5000 + 0.5 e^-20000
  EXPECT_NEAR(sums.nll(2), (w0 + w1) / 2, 1e-6);
}

TEST(Metrics, InvalidGaussianParametersAreOneLineErrors) {
  zoo::Batch batch = make_batch(1);
  zoo::Prediction p = point_prediction(batch, {kTwoWindows[1]});
  zoo::eval::NllSums sums;
  p.gaussian = gaussian(batch, 1, {{0, 0, 0, 1, 0}});
  std::string e = error_of([&] { sums.add(p, batch); });
  EXPECT_EQ(e.rfind("prediction.gaussian: expected sigma_x, sigma_y > 0", 0), 0u) << e;
  p.gaussian = gaussian(batch, 1, {{0, 0, 1, 1, -1}});
  e = error_of([&] { sums.add(p, batch); });
  EXPECT_EQ(e.rfind("prediction.gaussian: expected |rho| < 1", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  p.gaussian = gaussian(batch, 2, {{0, 0, 1, 1, 0}, {0, 0, 1, 1, 0}});
  e = error_of([&] { sums.add(p, batch); });
  EXPECT_EQ(e.rfind("prediction.mode_prob: undefined", 0), 0u) << e;
  zoo::eval::NllMetric metric;
  p.gaussian = at::Tensor();
  e = error_of([&] { metric.add(p, zoo::Batch::empty(1, 2, 50)); });
  EXPECT_EQ(e.rfind("prediction.gaussian: undefined", 0), 0u) << e;
}

// Windows [begin, end) of a batch or prediction.
template <class T>
T rows(T out, std::initializer_list<at::Tensor T::*> fields, int64_t begin, int64_t end) {
  for (at::Tensor T::*t : fields)
    if ((out.*t).defined()) out.*t = (out.*t).slice(0, begin, end);
  return out;
}
zoo::Batch rows(const zoo::Batch& b, int64_t begin, int64_t end) {
  using B = zoo::Batch;
  return rows(b,
              {&B::history, &B::history_mask, &B::future, &B::future_mask, &B::agent_mask,
               &B::lane_feasible, &B::maneuver},
              begin, end);
}
zoo::Prediction rows(const zoo::Prediction& p, int64_t begin, int64_t end) {
  using P = zoo::Prediction;
  return rows(p, {&P::modes, &P::mode_prob, &P::samples, &P::point, &P::gaussian}, begin, end);
}

void expect_same(const zoo::eval::ProtocolScores& a, const zoo::eval::ProtocolScores& b) {
  using S = zoo::eval::ProtocolScores;
  EXPECT_EQ(std::make_pair(a.windows, a.k), std::make_pair(b.windows, b.k));
  for (auto m : {&S::rmse, &S::rmse_lat, &S::rmse_lon})
    for (int h : kHorizons)
      EXPECT_NEAR((a.*m).at(h), (b.*m).at(h), 1e-12);
  for (auto x : {&S::ade, &S::fde, &S::miss_rate})
    EXPECT_NEAR(a.*x, b.*x, 1e-12);
}

TEST(Metrics, TwoBatchesGiveTheSameNumbersAsOne) {
  at::manual_seed(7);
  zoo::Batch batch = make_batch(5);
  batch.future += at::randn_like(batch.future);
  batch.future_mask[3][0][3] = false, batch.future_mask[1][0][1] = false;
  zoo::Prediction p;
  p.point = batch.future + at::randn_like(batch.future);
  p.samples = batch.future.unsqueeze(2) + 2 * at::randn({5, zoo::kNumSlots, 3, kF, 2});
  p.gaussian = at::cat({p.samples.slice(2, 0, 1), at::rand({5, zoo::kNumSlots, 1, kF, 2}) + 0.5,
                        at::rand({5, zoo::kNumSlots, 1, kF, 1}) - 0.5},
                       -1);
  zoo::eval::Evaluation whole(kHorizons), split(kHorizons);
  whole.add(p, batch);
  split.add(rows(p, 0, 2), rows(batch, 0, 2));
  split.add(rows(p, 2, 5), rows(batch, 2, 5));
  const auto a = whole.scores(), b = split.scores();
  EXPECT_EQ(a.windows, 5);
  expect_same(a.point, b.point);
  ASSERT_TRUE(a.best_of_k && b.best_of_k && a.mean_of_k && b.mean_of_k && a.nll && b.nll);
  expect_same(*a.best_of_k, *b.best_of_k);
  expect_same(*a.mean_of_k, *b.mean_of_k);
  for (int h : kHorizons)
    EXPECT_NEAR(a.nll->per_horizon.at(h), b.nll->per_horizon.at(h), 1e-9);
  EXPECT_NEAR(a.nll->mean, b.nll->mean, 1e-9);
}

TEST(Metrics, EvaluationJsonHasTheDesignFields) {
  zoo::Batch batch = make_batch(1);
  zoo::eval::Evaluation point_only(kHorizons);
  point_only.add(point_prediction(batch, {kTwoWindows[0]}), batch);
  std::string j = point_only.to_json({"rhino", "ngsim", "test", {}, {}, {}, {}});
  EXPECT_EQ(j.rfind("{\"model\":\"rhino\",\"dataset\":\"ngsim\",\"split\":\"test\",\"windows\":1,"
                    "\"protocol\":\"point\",",
                    0),
            0u)
      << j;
  EXPECT_NE(j.find("\"rmse\":{\"2\":5,\"4\":10}"), std::string::npos) << j;
  EXPECT_NE(j.find("\"rmse_lat\":{\"2\":4,\"4\":8}"), std::string::npos) << j;
  EXPECT_NE(j.find("\"rmse_lon\":{\"2\":3,\"4\":6}"), std::string::npos) << j;
  EXPECT_NE(j.find("\"ade\":4,\"fde\":10,\"miss_rate\":1"), std::string::npos) << j;
  EXPECT_EQ(j.find("best_of_k"), std::string::npos) << j;
  EXPECT_EQ(j.find("nll"), std::string::npos) << j;

  zoo::eval::Evaluation full(kHorizons);
  zoo::Prediction p = two_samples(batch);
  p.gaussian = gaussian(batch, 1, {{0, 0, 1, 1, 0}});
  full.add(p, batch);
  j = full.to_json({"rhino", "ngsim", "test", {}, {}, {}, {}});
  EXPECT_NE(j.find("\"best_of_k\":{\"k\":2,\"rmse\":{\"2\":1,\"4\":1},"), std::string::npos) << j;
  EXPECT_NE(j.find("\"mean_of_k\":{\"k\":2,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"nll\":{\"2\":"), std::string::npos) << j;
  EXPECT_NE(j.find(",\"mean\":"), std::string::npos) << j;
  EXPECT_EQ(j.back(), '}');
  j = full.to_json({"rhino", "ngsim", "test", {{"latent", "posterior"}}, {}, {}, {}});
  EXPECT_NE(j.find("\"split\":\"test\",\"model_notes\":{\"latent\":\"posterior\"},\"windows\""),
            std::string::npos)
      << j;
}

// Four windows labelled L, K, K, R: each label's windows scored on their own.
TEST(Metrics, BreakdownByTheTargetsManeuver) {
  zoo::Batch batch = make_batch(4);
  const int64_t labels[] = {0, 1, 1, 2};
  for (int64_t b = 0; b < 4; ++b)
    batch.maneuver[b][0] = labels[b];
  batch.maneuver[0][3] = 2;  // a neighbour's label changes nothing
  const std::vector<Errors> errors = {{{0, 0}, {3, 4}, {0, 1}, {6, 8}},   // L: 5 at 2, 10 at 4
                                      {{0, 0}, {0, 0}, {0, 0}, {3, 4}},   // K: 0, 5
                                      {{0, 0}, {6, 8}, {0, 0}, {0, 0}},   // K: 10, 0
                                      {{0, 0}, {0, 0}, {0, 0}, {0, 0}}};  // R: 0, 0
  zoo::eval::Evaluation e(kHorizons);
  e.add(point_prediction(batch, errors), batch);
  const zoo::eval::EvaluationScores s = e.scores();
  ASSERT_TRUE(s.by_maneuver[0] && s.by_maneuver[1] && s.by_maneuver[2]);
  EXPECT_EQ(s.by_maneuver[0]->point.windows, 1);
  EXPECT_EQ(s.by_maneuver[1]->point.windows, 2);
  EXPECT_EQ(s.by_maneuver[2]->point.windows, 1);
  EXPECT_NEAR(s.by_maneuver[0]->point.rmse.at(4), 10.0, 1e-9);
  EXPECT_NEAR(s.by_maneuver[1]->point.rmse.at(2), std::sqrt(100.0 / 2), 1e-9);
  EXPECT_NEAR(s.by_maneuver[1]->point.rmse.at(4), std::sqrt(25.0 / 2), 1e-9);
  EXPECT_NEAR(s.by_maneuver[2]->point.rmse.at(4), 0.0, 1e-9);
  EXPECT_NEAR(s.point.rmse.at(4), std::sqrt((100.0 + 25.0) / 4), 1e-9);  // all four
  EXPECT_FALSE(s.by_maneuver[1]->best_of_k);
  const std::string j = e.to_json({"m", "d", "test", {}, {}, {}, {}});
  EXPECT_NE(j.find("\"by_maneuver\":{\"L\":{\"windows\":1,\"rmse\":{\"2\":5,\"4\":10},"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"R\":{\"windows\":1,\"rmse\":{\"2\":0,\"4\":0},"), std::string::npos) << j;
  // With samples, each label has its best-of-K too; a label without windows is left out.
  zoo::Batch one = make_batch(1);
  one.maneuver[0][0] = 2;
  zoo::eval::Evaluation k(kHorizons);
  k.add(two_samples(one), one);
  const auto ks = k.scores();
  EXPECT_FALSE(ks.by_maneuver[0]);
  ASSERT_TRUE(ks.by_maneuver[2] && ks.by_maneuver[2]->best_of_k);
  EXPECT_NEAR(ks.by_maneuver[2]->best_of_k->rmse.at(4), 1.0, 1e-9);
  EXPECT_EQ(k.to_json({"m", "d", "test", {}, {}, {}, {}}).find("\"L\":{"), std::string::npos);
}

// Six windows: labels L, K, K, K, R, R; guesses L, K, K, L, K, R; a seventh
// window without an observed future is not scored.
TEST(Metrics, IntentionAccuracyWithClassSharesAndRecall) {
  zoo::Batch batch = make_batch(7);
  batch.future_mask[6].fill_(false);
  const std::vector<int64_t> label = {0, 1, 1, 1, 2, 2, 0}, guess = {0, 1, 1, 0, 1, 2, 0};
  zoo::Prediction p = point_prediction(batch, {});
  p.modes = at::zeros({7, 9, 3, kF, 2});
  p.mode_prob = at::full({7, 9, 3}, 0.1);
  for (int64_t b = 0; b < 7; ++b) {
    batch.maneuver[b][0] = label[b];
    p.mode_prob[b][0][guess[b]] = 0.8;
  }
  zoo::Registries registries;
  zoo::eval::register_builtin_metrics(registries);
  auto metric = registries.metrics.create("intention", zoo::Config::parse("", "i.toml"),
                                          zoo::BuildContext{registries, {}});
  metric->add(p, batch);
  zoo::MetricResult r = metric->result();
  EXPECT_DOUBLE_EQ(r.scalars.at("windows"), 6);
  EXPECT_DOUBLE_EQ(r.scalars.at("intention_accuracy"), 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.scalars.at("share_L"), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.scalars.at("share_K"), 3.0 / 6.0);  // always-K would score 0.5
  EXPECT_DOUBLE_EQ(r.scalars.at("share_R"), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.scalars.at("recall_L"), 1.0);
  EXPECT_DOUBLE_EQ(r.scalars.at("recall_K"), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.scalars.at("recall_R"), 0.5);

  zoo::eval::Evaluation e(kHorizons);
  e.add(p, batch);
  std::string j = e.to_json({"giraffe", "ngsim", "test", {}, {}, {}, {}});
  EXPECT_NE(j.find("\"intention\":{\"windows\":6,\"accuracy\":0.666666"), std::string::npos) << j;
  EXPECT_NE(j.find("\"share\":{\"L\":0.166666"), std::string::npos) << j;
  EXPECT_NE(j.find("\"recall\":{\"L\":1,\"K\":0.666666"), std::string::npos) << j;

  zoo::Prediction no_modes = point_prediction(batch, {});
  EXPECT_EQ(error_of([&] { metric->add(no_modes, batch); }),
            "intention accuracy: needs prediction.mode_prob [B, N, 3] (L, K, R)");
  zoo::eval::Evaluation point_only(kHorizons);
  point_only.add(no_modes, batch);
  EXPECT_EQ(point_only.to_json({"cv", "ngsim", "test", {}, {}, {}, {}}).find("intention"),
            std::string::npos);
}

TEST(Metrics, RegisteredMetricsReadTheirConfig) {
  zoo::Registries registries;
  zoo::eval::register_builtin_metrics(registries);
  EXPECT_EQ(registries.metrics.names(),
            (std::vector<std::string>{"displacement", "intention", "nll", "rmse"}));
  zoo::Config c = zoo::Config::parse("protocol = \"best-of-K\"\nhorizons = [2, 4]\n", "m.toml");
  auto rmse = registries.metrics.create("rmse", c, zoo::BuildContext{registries, {}});
  EXPECT_TRUE(c.unused_keys().empty());
  zoo::Batch batch = make_batch(1);
  rmse->add(two_samples(batch), batch);
  zoo::MetricResult r = rmse->result();
  EXPECT_NEAR(r.per_horizon.at("rmse").at(2), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.scalars.at("k"), 2);
  rmse->reset();
  EXPECT_DOUBLE_EQ(rmse->result().scalars.at("windows"), 0);
  EXPECT_TRUE(std::isnan(rmse->result().per_horizon.at("rmse").at(2)));

  auto d = registries.metrics.create("displacement",
                                     zoo::Config::parse("miss_threshold = 20.0\n", "d.toml"),
                                     zoo::BuildContext{registries, {}});
  d->add(point_prediction(batch, {kTwoWindows[0]}), batch);
  EXPECT_DOUBLE_EQ(d->result().scalars.at("miss_rate"), 0.0);
  EXPECT_DOUBLE_EQ(d->result().scalars.at("fde"), 10.0);
}

TEST(Metrics, BadConfigValuesAreOneLineErrors) {
  zoo::Registries registries;
  zoo::eval::register_builtin_metrics(registries);
  auto error_for = [&](const std::string& name, const std::string& toml) {
    return error_of([&] {
      registries.metrics.create(name, zoo::Config::parse(toml, "m.toml"),
                                zoo::BuildContext{registries, {}});
    });
  };
  std::string e = error_for("rmse", "protocol = \"best-of-k\"\n");
  EXPECT_EQ(
      e, "m.toml: protocol: expected \"point\", \"best-of-K\" or \"mean-of-K\", got \"best-of-k\"");
  e = error_for("rmse", "horizons = [0, 10]\n");
  EXPECT_EQ(e, "m.toml: horizons: expected each integer from 1 to 100000, got 0");
  e = error_for("nll", "horizons = [10, 10]\n");
  EXPECT_EQ(e, "m.toml: horizons: horizon 10 is listed twice");
  e = error_for("nll", "horizons = []\n");
  EXPECT_NE(e.find("m.toml: horizons: expected at least one horizon"), std::string::npos) << e;
  e = error_for("displacement", "miss_threshold = -1.0\n");
  EXPECT_EQ(e, "m.toml: miss_threshold: expected metres > 0, got -1");
  e = error_for("rmse", "horizons = \"ten\"\n");
  EXPECT_NE(e.find("m.toml: horizons"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(Metrics, HorizonsBeyondTheFutureAreErrors) {
  zoo::Batch batch = make_batch(2);
  zoo::eval::RmseMetric rmse(Protocol::kPoint, {2, 6});
  std::string e = error_of([&] { rmse.add(point_prediction(batch, kTwoWindows), batch); });
  EXPECT_EQ(e.rfind("horizon 6: beyond the F = 4 future frames", 0), 0u) << e;
  zoo::eval::Evaluation evaluation;  // default horizons reach 50
  e = error_of([&] { evaluation.add(point_prediction(batch, kTwoWindows), batch); });
  EXPECT_EQ(e.rfind("horizon 10: beyond the F = 4", 0), 0u) << e;
  EXPECT_EQ(error_of([] { zoo::eval::RmseMetric(Protocol::kPoint, {0}); }),
            "horizons: expected future frames >= 1, got 0");
}

}  // namespace

// Per-window squared errors: their root mean per horizon is the RMSE of
// the Evaluation (point and best-of-K), unobserved frames are NaN, and the
// CSV names each window by the id it is given.
TEST(Metrics, WindowErrorsReproduceTheRmse) {
  at::manual_seed(3);
  zoo::Batch batch = make_batch(6);
  batch.future += at::randn_like(batch.future);
  batch.future_mask[2][0][1] = false;  // window 2 does not observe horizon 2
  zoo::Prediction p;
  p.point = batch.future + at::randn_like(batch.future);
  p.samples = batch.future.unsqueeze(2) + 2 * at::randn({6, zoo::kNumSlots, 4, kF, 2});
  zoo::eval::Evaluation e(kHorizons);
  e.add(rows(p, 0, 4), rows(batch, 0, 4));
  e.add(rows(p, 4, 6), rows(batch, 4, 6));
  const auto& errors = e.window_errors();
  EXPECT_EQ(errors.windows(), 6);
  const auto scores = e.scores();
  for (auto [protocol, expected] :
       {std::pair{Protocol::kPoint, scores.point}, std::pair{Protocol::kBestOfK, *scores.best_of_k},
        std::pair{Protocol::kMeanOfK, *scores.mean_of_k}}) {
    const std::vector<double>& sq = errors.squared().at(protocol);
    ASSERT_EQ(sq.size(), 12u);
    for (std::size_t j = 0; j < kHorizons.size(); ++j) {
      double sum = 0, n = 0;
      for (std::size_t w = 0; w < 6; ++w)
        if (!std::isnan(sq[w * 2 + j])) sum += sq[w * 2 + j], ++n;
      EXPECT_EQ(n, j == 0 ? 5 : 6);
      EXPECT_NEAR(std::sqrt(sum / n), expected.rmse.at(kHorizons[j]), 1e-9);
    }
    // The windows' ADE and FDE average to the protocol's (min)ADE / (min)FDE.
    for (const auto& [per_window, mean] : {std::pair{&errors.ade().at(protocol), expected.ade},
                                           std::pair{&errors.fde().at(protocol), expected.fde}}) {
      ASSERT_EQ(per_window->size(), 6u);
      double sum = 0, n = 0;
      for (double v : *per_window)
        if (!std::isnan(v)) sum += v, ++n;
      EXPECT_NEAR(sum / n, mean, 1e-9) << zoo::eval::protocol_name(protocol);
    }
  }
  EXPECT_TRUE(std::isnan(errors.squared().at(Protocol::kPoint)[2 * 2 + 0]));
  const std::string csv = errors.to_csv({10, 11, 12, 13, 14, 15});
  EXPECT_NE(csv.find("\nwindow,protocol,2,4,ade,fde\n10,point,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n12,point,,"), std::string::npos) << csv;  // the unobserved cell is empty
  EXPECT_NE(csv.find("\n15,best-of-K,"), std::string::npos) << csv;
  EXPECT_EQ(error_of([&] {
              (void)errors.to_csv({1, 2});
            }),
            "window errors: 2 window ids for 6 windows");
  // A later batch without the samples the earlier ones had is an error.
  zoo::Prediction point_only;
  point_only.point = p.point;
  EXPECT_NE(error_of([&] { e.add(point_only, batch); }).find("lacks the samples or modes"),
            std::string::npos);
}

TEST(Metrics, SmoothnessOfStraightCurvedAndZigZagPaths) {
  const double dt = 0.1;
  auto path = [](std::function<double(int)> y) {
    std::vector<float> v;
    for (int f = 0; f < 50; ++f)
      v.push_back(static_cast<float>(y(f)));
    return at::tensor(v).view({1, 50});
  };
  // A lane change as a cubic: constant jerk 6 a.
  const double a = 1e-4;
  zoo::eval::SmoothnessSums cubic;
  cubic.add(path([&](int f) { return a * f * f * f; }), dt);
  EXPECT_NEAR(cubic.lateral_jerk(), 6 * a / (dt * dt * dt), 1e-3);
  EXPECT_EQ(cubic.zigzag_share(), 0.0);
  // Jitter of +-1 cm around a straight line: rough, but no sign change of
  // the velocity beyond the 0.1 m/s hysteresis counts... except it is 0.2
  // m/s per frame: with a 0.5 m/s threshold none counts.
  auto jitter = path([](int f) { return f % 2 ? 0.01 : -0.01; });
  zoo::eval::SmoothnessSums loose(0.5), strict(0.1);
  loose.add(jitter, dt), strict.add(jitter, dt);
  EXPECT_EQ(loose.zigzag_share(), 0.0);
  EXPECT_EQ(strict.zigzag_share(), 1.0);
  EXPECT_NEAR(strict.lateral_jerk(), 8 * 0.01 / (dt * dt * dt), 1e-3);
  // A weave: left for 1 s, right for 1 s, ... changes sign 4 times in 5 s.
  const std::vector<double> weave = [] {
    std::vector<double> y(50);
    for (int f = 1; f < 50; ++f)
      y[f] = y[f - 1] + ((f - 1) / 10 % 2 ? -0.05 : 0.05);
    return y;
  }();
  EXPECT_EQ(zoo::eval::sign_changes(weave.data(), 50, dt, 0.1), 4);
  EXPECT_EQ(zoo::eval::sign_changes(weave.data(), 50, dt, 0.6), 0);  // 0.5 m/s never passes 0.6
  // Two paths at once: the means.
  zoo::eval::SmoothnessSums both(0.1);
  both.add(at::cat({path([&](int f) { return a * f * f * f; }), jitter}), dt);
  EXPECT_EQ(both.paths(), 2);
  EXPECT_NEAR(both.lateral_jerk(), (6 * a + 8 * 0.01) / 2 / (dt * dt * dt), 1e-3);
  EXPECT_EQ(both.zigzag_share(), 0.5);
  EXPECT_TRUE(std::isnan(zoo::eval::SmoothnessSums().lateral_jerk()));
}

// The Evaluation's smoothness: the ground truth's, the point's and every
// sample's paths, over windows observed at every future frame only.
TEST(Metrics, EvaluationSmoothnessBesideTheGroundTruth) {
  zoo::Batch batch = make_batch(3);    // straight lines: no jerk
  batch.future_mask[1][0][3] = false;  // window 1 is left out
  zoo::Prediction p;
  p.point = batch.future.clone();
  p.samples = batch.future.unsqueeze(2).repeat({1, 1, 2, 1, 1}).contiguous();
  // Window 0's second sample jerks: lateral +1 m at frame 1 (0-based) only.
  p.samples[0][0][1][1][1] += 1.0;
  // Window 1 (excluded) jerks far more in its point prediction.
  p.point[1][0][2][1] += 100.0;
  zoo::eval::Evaluation e(kHorizons);
  e.add(p, batch);
  const auto s = e.scores().smoothness;
  EXPECT_EQ(s.ground_truth.paths, 2);
  EXPECT_NEAR(s.ground_truth.lateral_jerk, 0.0, 1e-6);
  EXPECT_NEAR(s.point.lateral_jerk, 0.0, 1e-6);
  ASSERT_TRUE(s.candidates);
  EXPECT_EQ(s.candidates->paths, 4);
  // |1 - 3 * 0 ...|: the third difference of a unit bump at frame 1 of 4 is 3.
  EXPECT_NEAR(s.candidates->lateral_jerk, 3.0 / (0.1 * 0.1 * 0.1) / 4, 1e-3);
  zoo::eval::EvaluationInfo info;
  info.model = "m";
  const zoo::JsonValue j = zoo::parse_json(e.to_json(info), "m");
  EXPECT_EQ(j.at("smoothness", "m").at("candidates", "m").at("paths", "m").number, 4);
  EXPECT_EQ(j.at("smoothness", "m").at("threshold", "m").number, 0.5);
}

// minADE_K / minFDE_K under each convention (eval/metrics/README.md
// "Conventions"), on four windows of two scenes added in two batches.
// Errors along x per frame (F = 2), two samples:
//   w0 (scene 1): s0 (1, 1)    ADE 1,    FDE 1;  s1 (0, 3) ADE 1.5, FDE 3
//   w1 (scene 1): s0 (2, 2)    ADE 2,    FDE 2;  s1 (1, 0) ADE 0.5, FDE 0
//   w2 (scene 2): s0 (0, 1.5)  ADE 0.75, FDE 1.5; s1 (2, 1) ADE 1.5, FDE 1
//   w3 (scene 2): s0 (1, 1)    ADE 1,    FDE 1;  s1 (3, 3) ADE 3,   FDE 3
TEST(Metrics, BestOfConventions) {
  const float errors[4][2][2] = {
      {{1, 1}, {0, 3}}, {{2, 2}, {1, 0}}, {{0, 1.5f}, {2, 1}}, {{1, 1}, {3, 3}}};
  auto window = [&](int w) {
    zoo::Batch b = zoo::Batch::empty(1, 2, 2);
    b.agent_mask[0][0] = true;
    b.history_mask[0][0].fill_(true);
    b.future_mask[0][0].fill_(true);
    b.scene = at::full({1}, w < 2 ? 1 : 2, at::kLong);
    zoo::Prediction p;
    p.point = at::zeros({1, zoo::kNumSlots, 2, 2});
    p.samples = at::zeros({1, zoo::kNumSlots, 2, 2, 2});
    for (int k = 0; k < 2; ++k)
      for (int f = 0; f < 2; ++f)
        p.samples[0][0][k][f][0] = errors[w][k][f];
    return std::pair{b, p};
  };
  auto scores = [&](zoo::eval::Conventions c) {
    zoo::eval::Evaluation e({1, 2}, 2.0, c);
    for (std::vector<int> batch : {std::vector<int>{0, 2}, std::vector<int>{1, 3}}) {
      std::vector<zoo::Batch> bs;
      std::vector<at::Tensor> samples, points;
      for (int w : batch) {
        auto [b, p] = window(w);
        bs.push_back(b), samples.push_back(p.samples), points.push_back(p.point);
      }
      zoo::Batch b = bs[0];
      b.history = at::cat({bs[0].history, bs[1].history});
      b.history_mask = at::cat({bs[0].history_mask, bs[1].history_mask});
      b.future = at::cat({bs[0].future, bs[1].future});
      b.future_mask = at::cat({bs[0].future_mask, bs[1].future_mask});
      b.agent_mask = at::cat({bs[0].agent_mask, bs[1].agent_mask});
      b.lane_feasible = at::cat({bs[0].lane_feasible, bs[1].lane_feasible});
      b.maneuver = at::cat({bs[0].maneuver, bs[1].maneuver});
      b.scene = at::cat({bs[0].scene, bs[1].scene});
      zoo::Prediction p;
      p.point = at::cat(points), p.samples = at::cat(samples);
      e.add(p, b);
    }
    return *e.scores().best_of_k;
  };
  using zoo::eval::BestOf;
  using zoo::eval::MinAdeAt;
  const auto own = scores({BestOf::kPerAgent, MinAdeAt::kOwn});
  EXPECT_DOUBLE_EQ(own.ade, (1 + 0.5 + 0.75 + 1) / 4.0);
  EXPECT_DOUBLE_EQ(own.fde, (1 + 0 + 1 + 1) / 4.0);
  EXPECT_FALSE(own.brier_fde);  // samples carry no probabilities
  const auto at_fde = scores({BestOf::kPerAgent, MinAdeAt::kMinFde});
  EXPECT_DOUBLE_EQ(at_fde.ade, (1 + 0.5 + 1.5 + 1) / 4.0);  // w2 at s1, its min-FDE sample
  EXPECT_DOUBLE_EQ(at_fde.fde, own.fde);
  // Scene 1: ADE sums s0 3, s1 2; FDE sums 3, 3. Scene 2: ADE 1.75, 4.5; FDE 2.5, 4.
  const auto scene = scores({BestOf::kScene, MinAdeAt::kOwn});
  EXPECT_DOUBLE_EQ(scene.ade, (2 + 1.75) / 4.0);
  EXPECT_DOUBLE_EQ(scene.fde, (3 + 2.5) / 4.0);
  EXPECT_GE(scene.ade, own.ade);
  EXPECT_DOUBLE_EQ(own.miss_rate, scene.miss_rate);  // the miss rate stays per agent
  const auto scene_fde = scores({BestOf::kScene, MinAdeAt::kMinFde});
  EXPECT_DOUBLE_EQ(scene_fde.ade, (3 + 1.75) / 4.0);  // scene 1's tie: the first sample

  // Without scene ids the scene convention is one line.
  auto [b, p] = window(0);
  b.scene = at::Tensor();
  zoo::eval::Evaluation e({1, 2}, 2.0, {BestOf::kScene, MinAdeAt::kOwn});
  EXPECT_EQ(error_of([&] { e.add(p, b); }),
            "[eval] best_of = \"scene\": the batch has no scene ids (batch.scene)");
}

// Brier-minFDE over modes with probabilities: minFDE + (1 - p)^2 of the
// mode of minimum FDE.
TEST(Metrics, BrierMinFdeOfModes) {
  zoo::Batch b = zoo::Batch::empty(2, 2, 2);
  b.agent_mask.select(1, 0).fill_(true);
  b.future_mask.select(1, 0).fill_(true);
  zoo::Prediction p;
  p.point = at::zeros({2, zoo::kNumSlots, 2, 2});
  p.modes = at::zeros({2, zoo::kNumSlots, 2, 2, 2});
  p.modes[0][0][0][1][0] = 2.0f;  // window 0: mode 0 ends 2 m off, mode 1 on the truth
  p.modes[1][0][1][1][0] = 1.0f;  // window 1: mode 0 on the truth, mode 1 1 m off
  p.mode_prob = at::tensor({0.5f, 0.5f, 0.9f, 0.1f}).view({2, 1, 2}).repeat({1, zoo::kNumSlots, 1});
  zoo::eval::Evaluation e({1, 2});
  e.add(p, b);
  const auto s = *e.scores().best_of_k;
  ASSERT_TRUE(s.brier_fde);
  EXPECT_NEAR(*s.brier_fde, ((0 + 0.25) + (0 + 0.01)) / 2.0, 1e-6);
}
