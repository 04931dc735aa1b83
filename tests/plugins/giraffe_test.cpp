// GIRAFFE (plugins/giraffe), loaded as a plugin.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "batch_builder.h"
#include "model_state.h"
#include "plugin_models.h"
#include "test_util.h"

namespace {

// A small giraffe built from `keys` (TOML lines of [model]) after manual_seed(seed).
struct Giraffe : zoo::test::PluginModels {
  std::shared_ptr<zoo::Model> model(const std::string& keys = "", uint64_t seed = 0) {
    return build("giraffe", "hidden = 16\nembedding = 8\nlatent = 16\ndecoder_hidden = 32\n" + keys,
                 seed);
  }
};

using zoo::test::put_vehicle;

// B windows: a target (slot 0) drifting left, straight or right by window,
// a preceding vehicle (slot 1) and a left-alongside one (slot 4).
zoo::Batch small_batch(int64_t B = 4, int64_t T = 8, int64_t F = 6) {
  zoo::Batch batch = zoo::Batch::empty(B, T, F);
  for (int64_t b = 0; b < B; ++b) {
    const float k = static_cast<float>(b);
    const int64_t label = b % 3;  // L, K, R
    put_vehicle(batch, b, 0, 0.0f, 0.0f, 20.0f + 2.0f * k, 1.0f - static_cast<float>(label));
    put_vehicle(batch, b, 1, 25.0f + k, 0.2f, 22.0f - k, 0.0f);
    put_vehicle(batch, b, 4, 3.0f, 3.6f, 19.0f, -0.1f * k);
    batch.maneuver[b][0] = label;
  }
  return batch;
}

using zoo::test::load_state;
using zoo::test::save_state;

}  // namespace

TEST(Giraffe, ShapesWithEmptySlots) {
  Giraffe g;
  auto model = g.model();
  EXPECT_EQ(model->name(), "giraffe");
  EXPECT_TRUE(model->trainable());
  zoo::Batch batch = small_batch(2, 5, 7);
  batch.validate();
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  EXPECT_EQ(out.modes.sizes(), (std::vector<int64_t>{2, 9, 3, 7, 2}));
  EXPECT_EQ(out.mode_prob.sizes(), (std::vector<int64_t>{2, 9, 3}));
  EXPECT_EQ(out.gaussian.sizes(), (std::vector<int64_t>{2, 9, 3, 7, 5}));
  EXPECT_EQ(out.point.sizes(), (std::vector<int64_t>{2, 9, 7, 2}));
  EXPECT_FALSE(out.point.requires_grad());
  for (int64_t n = 0; n < 9; ++n) {
    const bool present = n == 0 || n == 1 || n == 4;
    const float size = out.gaussian.select(1, n).abs().sum().item<float>();
    if (present) {
      EXPECT_GT(size, 0.0f) << "slot " << n;
      EXPECT_NEAR(out.mode_prob.select(1, n).sum(-1)[0].item<float>(), 1.0f, 1e-5);
    } else {
      EXPECT_EQ(size, 0.0f) << "slot " << n;
      EXPECT_EQ(out.mode_prob.select(1, n).abs().sum().item<float>(), 0.0f) << "slot " << n;
    }
  }
  // point is the most probable mode.
  auto best = out.mode_prob[1][0].argmax().item<int64_t>();
  EXPECT_TRUE(torch::equal(out.point[1][0], out.modes[1][0][best]));
  EXPECT_GT(out.gaussian.select(-1, 2)[0][0].min().item<float>(), 0.0f);
  EXPECT_NEAR(out.point[0][1][0][0].item<float>(), 25.0f, 10.0f);  // starts near its last position
}

TEST(Giraffe, InfeasibleModesGetProbabilityExactlyZero) {
  Giraffe g;
  auto model = g.model();
  zoo::Batch batch = small_batch(2, 5, 7);
  batch.lane_feasible[0][0][0] = false;  // leftmost lane: no L
  batch.lane_feasible[1][0][2] = false;  // rightmost lane: no R
  batch.lane_feasible[1][1][0] = false;
  batch.lane_feasible[1][1][2] = false;  // only K
  zoo::Prediction out = model->predict(batch, {});
  EXPECT_EQ(out.mode_prob[0][0][0].item<float>(), 0.0f);
  EXPECT_GT(out.mode_prob[0][0][2].item<float>(), 0.0f);
  EXPECT_EQ(out.mode_prob[1][0][2].item<float>(), 0.0f);
  EXPECT_EQ(out.mode_prob[1][1][1].item<float>(), 1.0f);
  EXPECT_NEAR(out.mode_prob[0][0].sum().item<float>(), 1.0f, 1e-5);
  // The loss stays finite and trains with masked modes.
  auto terms = model->loss(batch);
  EXPECT_TRUE(std::isfinite(terms["total"].item<float>()));
  terms["total"].backward();
  for (const auto& p : model->module()->parameters())
    EXPECT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
}

TEST(Giraffe, AgentGraphHasDistanceWeightsAndNoEdgesForAbsentSlots) {
  Giraffe g;
  zoo::Config c = zoo::Config::parse("graph_scale = 10.0\ngraph_radius = 20.0\n", "graph.toml");
  auto builder = g.registries.graph_builders.create("giraffe_agent_graph", c,
                                                    zoo::BuildContext{g.registries, {}});
  zoo::Batch batch = small_batch(1, 5, 3);  // slot 0 at (0, 0), 1 at (26, 0.2), 4 at (3, 3.6)
  zoo::Graph graph = builder->build(batch, {});
  const auto& a = graph.adjacency;  // [1, 9, 9]
  EXPECT_EQ(a.sizes(), (std::vector<int64_t>{1, 9, 9}));
  EXPECT_NEAR(a[0][0][4].item<float>(), std::exp(-std::hypot(3.0f, 3.6f) / 10.0f), 1e-6);
  EXPECT_NEAR(a[0][4][0].item<float>(), a[0][0][4].item<float>(), 1e-7);
  EXPECT_EQ(a[0][0][1].item<float>(), 0.0f);  // 26 m > graph_radius
  EXPECT_EQ(a[0][1][4].item<float>(), 0.0f);  // 23.3 m > graph_radius
  EXPECT_EQ(a[0][0][0].item<float>(), 0.0f);  // no self loop
  for (int64_t n : {2, 3, 5, 6, 7, 8}) {
    EXPECT_EQ(a[0][n].abs().sum().item<float>(), 0.0f) << "slot " << n;
    EXPECT_EQ(a[0].select(1, n).abs().sum().item<float>(), 0.0f) << "slot " << n;
    EXPECT_FALSE(graph.node_mask[0][n].item<bool>());
  }
  // Transition matrices: rows with edges sum to 1, isolated rows are zero.
  auto pf = graph.extras.at("forward");
  EXPECT_NEAR(pf[0][0].sum().item<float>(), 1.0f, 1e-6);
  EXPECT_EQ(pf[0][2].sum().item<float>(), 0.0f);
  EXPECT_TRUE(graph.extras.count("backward"));
}

// The Kronecker expansion A^b = A^a (x) Lambda on a hand-made 2-agent window:
// the target at (0, 0) in the leftmost lane (L infeasible) and its
// preceding vehicle 10 m ahead, graph_scale 10, so A^a_01 = A^a_10 = e^-1.
TEST(Giraffe, BehaviorGraphIsTheKroneckerExpansionWithInfeasibleNodesIsolated) {
  Giraffe g;
  zoo::Batch batch = zoo::Batch::empty(1, 2, 3);
  batch.agent_mask[0][0] = true, batch.agent_mask[0][1] = true;
  batch.history_mask[0][0] = true, batch.history_mask[0][1] = true;
  batch.history[0][1][1][0] = 10.0f;
  batch.lane_feasible[0][0][0] = false;  // the target cannot move left
  auto features = torch::arange(9 * 3 * 2, torch::kFloat).view({1, 9, 3, 2});  // v_{i,m}
  const float e = std::exp(-1.0f);
  for (const char* relation : {"full", "same"}) {
    zoo::Config c = zoo::Config::parse(
        std::string("graph_scale = 10.0\nbehavior_relation = '") + relation + "'\n", "b.toml");
    auto builder = g.registries.graph_builders.create("giraffe_behavior_graph", c,
                                                      zoo::BuildContext{g.registries, {}});
    c.check_unused();
    zoo::Graph graph = builder->build(batch, features);
    const auto& a = graph.adjacency;  // [1, 27, 27], node i*3+m
    ASSERT_EQ(a.sizes(), (std::vector<int64_t>{1, 27, 27}));
    const bool full = std::string(relation) == "full";
    for (int m = 0; m < 3; ++m) {
      for (int n = 0; n < 3; ++n) {
        // Agent 0's L node (m = 0) is isolated; otherwise A^a_01 * Lambda_mn.
        float expected = (m == 0) ? 0.0f : ((full || m == n) ? e : 0.0f);
        EXPECT_NEAR(a[0][0 * 3 + m][1 * 3 + n].item<float>(), expected, 1e-6) << m << n;
        float back = (n == 0) ? 0.0f : ((full || m == n) ? e : 0.0f);
        EXPECT_NEAR(a[0][1 * 3 + m][0 * 3 + n].item<float>(), back, 1e-6) << m << n;
        EXPECT_EQ(a[0][m][n].item<float>(), 0.0f);  // no edges within one agent
      }
    }
    EXPECT_EQ(a[0][0].abs().sum().item<float>(), 0.0f);  // L node of agent 0: no edges
    EXPECT_EQ(a[0].select(1, 0).abs().sum().item<float>(), 0.0f);
    EXPECT_EQ(a.slice(1, 6).abs().sum().item<float>(), 0.0f);  // absent agents 2..8
    EXPECT_FALSE(graph.node_mask[0][0].item<bool>());
    EXPECT_TRUE(graph.node_mask[0][1].item<bool>());
    EXPECT_TRUE(graph.node_mask[0][5].item<bool>());
    EXPECT_FALSE(graph.node_mask[0][6].item<bool>());
    // Node features are v_{i,m} in node order i*3+m.
    EXPECT_TRUE(torch::equal(graph.features[0][4], features[0][1][1]));
  }
  zoo::Config bad = zoo::Config::parse("behavior_relation = 'some'\n", "b.toml");
  EXPECT_EQ(zoo::test::error_of([&] {
              g.registries.graph_builders.create("giraffe_behavior_graph", bad,
                                                 zoo::BuildContext{g.registries, {}});
            }),
            "b.toml: behavior_relation: expected 'full' or 'same', got 'some'");
  zoo::Config ok = zoo::Config::parse("", "b.toml");
  auto builder = g.registries.graph_builders.create("giraffe_behavior_graph", ok,
                                                    zoo::BuildContext{g.registries, {}});
  EXPECT_NE(zoo::test::error_of([&] {
              builder->build(batch, torch::zeros({1, 9, 2}));
            }).find("expected node features [B=1, N=9, 3, D]"),
            std::string::npos);
}

// What a later stage (RHINO) gets through the SDK alone: H~ and v_{i,m} in
// Prediction::extras, the Agent-Behavior graph from the registry, and
// gradients through predict when it asks for them.
TEST(Giraffe, ExposesEmbeddingsAndTheAgentBehaviorGraphToALaterStage) {
  Giraffe g;
  auto model = g.model();
  zoo::Batch batch = small_batch(2, 5, 7);
  batch.lane_feasible[0][0][2] = false;  // the target of window 0 cannot move right
  zoo::Prediction out = model->predict(batch, {});
  out.validate(batch);
  const auto& h = out.extras.at("embeddings");
  const auto& v = out.extras.at("behavior_features");
  EXPECT_EQ(h.sizes(), (std::vector<int64_t>{2, 9, 32}));              // 2 * hidden
  EXPECT_EQ(v.sizes(), (std::vector<int64_t>{2, 9, 3, 32 + 1 + 14}));  // [H~; m^; x^ (F = 7)]
  EXPECT_TRUE(torch::equal(v[1][4][2].slice(0, 0, 32), h[1][4]));
  EXPECT_EQ(v[1][4][2][32].item<float>(), out.mode_prob[1][4][2].item<float>());
  // x^ is the candidate relative to the last observed position, / position_scale.
  auto last = batch.history[1][4][-1].slice(0, 0, 2);
  EXPECT_TRUE(torch::allclose(v[1][4][2].slice(0, 33).view({7, 2}),
                              (out.modes[1][4][2] - last) / 10.0, 1e-5, 1e-5));
  EXPECT_EQ(v.select(1, 2).abs().sum().item<float>(), 0.0f);  // absent slot

  zoo::Config c = zoo::Config::parse("", "b.toml");
  auto builder = g.registries.graph_builders.create("giraffe_behavior_graph", c,
                                                    zoo::BuildContext{g.registries, {}});
  zoo::Graph graph = builder->build(batch, v);
  EXPECT_EQ(graph.features.sizes(), (std::vector<int64_t>{2, 27, 47}));
  EXPECT_FALSE(graph.node_mask[0][2].item<bool>());  // infeasible R of the target: isolated
  EXPECT_EQ(graph.adjacency[0][2].abs().sum().item<float>(), 0.0f);
  EXPECT_TRUE(graph.node_mask[0][1].item<bool>());
  EXPECT_GT(graph.adjacency[0][1].sum().item<float>(), 0.0f);

  EXPECT_FALSE(v.requires_grad());
  zoo::PredictOptions keep;
  keep.keep_grad = true;
  zoo::Prediction with_grad = model->predict(batch, keep);
  ASSERT_TRUE(with_grad.extras.at("behavior_features").requires_grad());
  with_grad.extras.at("behavior_features").sum().backward();
  double total = 0;
  for (const auto& p : model->module()->parameters())
    if (p.grad().defined()) total += p.grad().abs().sum().item<double>();
  EXPECT_GT(total, 0.0);
}

// What GIRAFFE says it offers a stage holder (Model::offered_extras, sized
// from the window without running it) is what predict() fills.
TEST(Giraffe, OffersTheExtrasItFills) {
  Giraffe g;
  zoo::WindowSpec window;
  window.history = 8, window.future = 6;
  auto model =
      g.build("giraffe", "hidden = 8\nembedding = 4\nlatent = 8\ndecoder_hidden = 8\n", 0, window);
  const zoo::Prediction p = model->predict(small_batch(2, 8, 6), {});
  const auto offered = model->offered_extras();
  ASSERT_EQ(offered.size(), p.extras.size());
  for (const auto& [key, shape] : offered) {
    ASSERT_TRUE(p.extras.count(key)) << key;
    const auto sizes = p.extras.at(key).sizes().vec();
    EXPECT_EQ(std::vector<int64_t>(sizes.begin() + 2, sizes.end()), shape) << key;
  }
  EXPECT_EQ(offered.at(zoo::extras::kBehaviorFeatures),
            (std::vector<int64_t>{3, 16 + 1 + 2 * 6}));  // [H~; m^; x^] with F = 6
}

// Each component's table is checked against the keys it declares (its
// Schema) before it is built: a key of another part of GIRAFFE, or a
// misspelt one, fails naming the component and the closest declared key.
TEST(Giraffe, ComponentsRejectKeysTheyDoNotDeclare) {
  Giraffe g;
  const zoo::Config c = zoo::Config::parse(
      "[graph]\nhidden = 8\n[encoder]\nhiden = 8\n[decoder]\nlatent = 8\n", "parts.toml");
  EXPECT_EQ(zoo::test::error_of([&] {
              g.registries.graph_builders.create("giraffe_agent_graph", c.table("graph"),
                                                 zoo::BuildContext{g.registries, {}});
            }),
            "parts.toml: graph.hidden: graph builder 'giraffe_agent_graph' has no key 'hidden' "
            "(its keys: graph_radius, graph_scale)");
  const std::string encoder = zoo::test::error_of([&] {
    g.registries.encoders.create("giraffe_dgcn", c.table("encoder"),
                                 zoo::BuildContext{g.registries, {}});
  });
  EXPECT_EQ(encoder.rfind("parts.toml: encoder.hiden: encoder 'giraffe_dgcn' has no key 'hiden' "
                          "(did you mean 'hidden'? its keys: graph_radius, ",
                          0),
            0u)
      << encoder;
  // The decoder's in_features has no default: the caller knows H~'s width.
  EXPECT_EQ(zoo::test::error_of([&] {
              g.registries.generators.create("giraffe_decoder", c.table("decoder"),
                                             zoo::BuildContext{g.registries, {}});
            }),
            "parts.toml: decoder.in_features: missing, expected an integer");
}

// One DGCN layer on a 3-node directed graph with known weights, against the
// diffusion worked out by hand (README.md, "DGCN").
TEST(Giraffe, DiffusionConvMatchesHandComputation) {
  Giraffe g;
  for (const char* basis : {"diffusion", "chebyshev"}) {
    zoo::Config c = zoo::Config::parse(
        std::string("in_features = 1\nout_features = 1\norder = 2\nbasis = '") + basis + "'\n",
        "dgcn.toml");
    auto encoder = g.registries.encoders.create("giraffe_diffusion_conv", c,
                                                zoo::BuildContext{g.registries, {}});
    c.check_unused();
    torch::NoGradGuard no_grad;
    auto params = encoder->module()->named_parameters();
    const float f[3] = {1, 2, 3}, b[3] = {4, 5, 6};
    for (int k = 0; k < 3; ++k) {
      params["forward_" + std::to_string(k)].fill_(f[k]);
      params["backward_" + std::to_string(k)].fill_(b[k]);
    }
    params["bias"].fill_(0.5f);
    zoo::Graph graph;
    graph.adjacency = torch::tensor({0.f, 2.f, 0.f, 1.f, 0.f, 1.f, 0.f, 3.f, 0.f}).view({1, 3, 3});
    graph.features = torch::tensor({1.f, 2.f, 3.f}).view({1, 3, 1});
    // P_f x = (2, 2, 2), P_f^2 x = (2, 2, 2); P_b x = (2, 2.2, 2), P_b^2 x = (2.2, 2, 2.2).
    // Chebyshev T_2 = 2 P (P x) - x: forward (3, 2, 1), backward (3.4, 2, 1.4).
    const bool cheb = std::string(basis) == "chebyshev";
    auto expected =
        cheb ? torch::tensor({48.9f, 43.5f, 40.9f}) : torch::tensor({38.7f, 43.5f, 48.7f});
    auto z = encoder->encode(zoo::Batch::empty(1, 2, 2), &graph);
    ASSERT_EQ(z.sizes(), (std::vector<int64_t>{1, 3, 1}));
    EXPECT_TRUE(torch::allclose(z.flatten(), expected, 1e-5, 1e-4)) << basis << ": " << z;
  }
}

TEST(Giraffe, EncoderAndGeneratorComposeIntoAPrediction) {
  Giraffe g;
  // Each part reads its own table: the keys it declares, nothing else.
  zoo::Config c = zoo::Config::parse(
      "[graph]\n[encoder]\nhidden = 8\nembedding = 4\n[decoder]\nin_features = 16\n"
      "latent = 8\ndecoder_hidden = 8\n",
      "parts.toml");
  auto builder = g.registries.graph_builders.create("giraffe_agent_graph", c.table("graph"),
                                                    zoo::BuildContext{g.registries, {}});
  auto encoder = g.registries.encoders.create("giraffe_dgcn", c.table("encoder"),
                                              zoo::BuildContext{g.registries, {}});
  auto generator = g.registries.generators.create("giraffe_decoder", c.table("decoder"),
                                                  zoo::BuildContext{g.registries, {}});
  c.check_unused();
  zoo::Batch batch = small_batch(2, 5, 4);
  zoo::Graph graph = builder->build(batch, {});
  auto h = encoder->encode(batch, &graph);
  EXPECT_EQ(h.sizes(), (std::vector<int64_t>{2, 9, 16}));
  EXPECT_TRUE(torch::equal(h, encoder->encode(batch, nullptr)));  // builds the same graph
  EXPECT_EQ(h[0][3].abs().sum().item<float>(), 0.0f);             // empty slot
  zoo::Prediction p = generator->generate(h, batch);
  p.validate(batch);
  auto terms = generator->loss(p, batch);
  EXPECT_TRUE(terms.count("pred") && terms.count("int") && terms.count("total"));
  EXPECT_NEAR(terms["total"].item<float>(), (terms["pred"] + terms["int"]).item<float>(), 1e-4);
}

TEST(Giraffe, LossTermsAreWeightedAndNamed) {
  Giraffe g;
  zoo::Batch batch = small_batch();
  auto model = g.model("loss_pred_weight = 0.5\nloss_int_weight = 2.0\nloss_fut_weight = 3.0\n");
  auto t = model->loss(batch);
  ASSERT_TRUE(t.count("pred") && t.count("int") && t.count("fut") && t.count("total"));
  EXPECT_NEAR(t["total"].item<float>(),
              (0.5 * t["pred"] + 2.0 * t["int"] + 3.0 * t["fut"]).item<float>(), 1e-4);
  EXPECT_GT(t["fut"].item<float>(), 0.0f);
}

// The batch's futures are exactly constant velocity, so on the default CV
// anchor L_pred would be 0 from the first step and teach the encoder
// nothing: the test decodes from the last position, where L_pred makes the
// encoder carry each target's lateral velocity, which the labels follow.
TEST(Giraffe, OverfitsOneSmallBatch) {
  Giraffe g;
  auto model = g.model("pred_loss = 'mse'\nfuture_anchor = 'last-position'\n");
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
  auto terms = model->loss(batch);
  std::cout << "giraffe overfit: loss " << first << " -> " << last << " (ratio " << first / last
            << ") in " << steps << " steps, " << seconds << " s; pred "
            << terms["pred"].item<float>() << " int " << terms["int"].item<float>() << " fut "
            << terms["fut"].item<float>() << "\n";
  EXPECT_GE(first / last, 10.0f);
  // The intention predictor learns the labels.
  auto p = model->predict(batch, {});
  for (int64_t b = 0; b < batch.batch_size(); ++b)
    EXPECT_EQ(p.mode_prob[b][0].argmax().item<int64_t>(), batch.maneuver[b][0].item<int64_t>());
}

TEST(Giraffe, SaveLoadGivesIdenticalPredictions) {
  Giraffe g;
  auto trained = g.model("", 1);
  zoo::Batch batch = small_batch();
  torch::optim::Adam adam(trained->module()->parameters(), torch::optim::AdamOptions(1e-2));
  for (int i = 0; i < 5; ++i) {
    adam.zero_grad();
    trained->loss(batch)["total"].backward();
    adam.step();
  }
  const std::string bytes = save_state(*trained);
  auto fresh = g.model("", 2);
  ASSERT_FALSE(torch::equal(trained->predict(batch, {}).point, fresh->predict(batch, {}).point));
  load_state(*fresh, bytes);
  auto a = trained->predict(batch, {}), b = fresh->predict(batch, {});
  EXPECT_TRUE(torch::equal(a.gaussian, b.gaussian));
  EXPECT_TRUE(torch::equal(a.mode_prob, b.mode_prob));
  EXPECT_TRUE(torch::equal(a.point, b.point));
}

TEST(Giraffe, SeedDeterminesPredictions) {
  Giraffe g;
  zoo::Batch batch = small_batch();
  auto a = g.model("", 7), b = g.model("", 7), c = g.model("", 8);
  EXPECT_EQ(save_state(*a), save_state(*b));
  EXPECT_TRUE(torch::equal(a->predict(batch, {}).gaussian, b->predict(batch, {}).gaussian));
  EXPECT_FALSE(torch::equal(a->predict(batch, {}).point, c->predict(batch, {}).point));
}

TEST(Giraffe, ShippedConfigBuildsTheModel) {
  Giraffe g;
  for (const char* profile : {"", "quick"}) {
    zoo::Config c = zoo::Config::load(ZOO_TEST_SOURCE_DIR "/configs/models/giraffe.toml");
    if (*profile) c.apply_profile(profile);
    auto model = g.registries.create_model(c, zoo::WindowSpec{});
    c.mark_used("train"), c.mark_used("eval");
    c.check_unused();
    EXPECT_EQ(model->name(), "giraffe");
    EXPECT_EQ(c.get_int("model.hidden"), *profile ? 32 : 128);
  }
}

TEST(Giraffe, EveryConfigKeyRejectsBadValuesInOneLine) {
  Giraffe g;
  auto error = [&](const std::string& line) {
    return zoo::test::error_of([&] {
      g.registries.create_model(
          zoo::Config::parse("[model]\nname = 'giraffe'\n" + line + "\n", "g.toml"),
          zoo::WindowSpec{});
    });
  };
  for (const char* key : {"embedding", "hidden", "order", "latent", "decoder_hidden"}) {
    EXPECT_EQ(error(std::string(key) + " = 0"),
              std::string("g.toml: model.") + key + ": expected an integer >= 1, got 0");
  }
  for (const char* key : {"graph_radius", "graph_scale", "position_scale", "velocity_scale"}) {
    EXPECT_EQ(error(std::string(key) + " = -1.0"),
              std::string("g.toml: model.") + key + ": expected a number > 0, got -1");
  }
  for (const char* key : {"loss_pred_weight", "loss_int_weight", "loss_fut_weight"}) {
    EXPECT_EQ(error(std::string(key) + " = -0.5"),
              std::string("g.toml: model.") + key + ": expected a number >= 0, got -0.5");
  }
  EXPECT_EQ(error("basis = 'fourier'"),
            "g.toml: model.basis: expected 'diffusion' or 'chebyshev', got 'fourier'");
  EXPECT_EQ(error("pred_loss = 'l1'"),
            "g.toml: model.pred_loss: expected 'nll' or 'mse', got 'l1'");
  EXPECT_EQ(error("loss_agents = 'some'"),
            "g.toml: model.loss_agents: expected 'all' or 'target', got 'some'");
  EXPECT_EQ(error("hidden = 'big'"), "g.toml: model.hidden: expected an integer, got a string");
}
