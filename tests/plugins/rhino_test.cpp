// RHINO (plugins/rhino), loaded as a plugin with its GIRAFFE stage.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <zoo/plugin_loader.h>

#include "batch_builder.h"
#include "model_state.h"
#include "nets.h"  // plugins/rhino/src: gumbel_softmax (linked from zoo_rhino_parts)
#include "test_util.h"

namespace {

using zoo::test::error_of;
using zoo::test::put_vehicle;

constexpr int64_t kT = 6, kF = 5;

struct Rhino {
  zoo::test::TempDir dir;
  zoo::Registries registries;
  zoo::PluginLoader loader{registries};
  std::string stage;
  Rhino() {
    torch::set_num_threads(1);
    loader.load(ZOO_TEST_PLUGIN_DIR);
    stage = dir.write("giraffe.toml",
                      "[model]\nname = 'giraffe'\nhidden = 8\nembedding = 8\nlatent = 8\n"
                      "decoder_hidden = 8\n")
                .string();
  }
  // The TOML of a small rhino plus `extra` lines (appended to the file).
  std::string toml(const std::string& extra = "") const {
    return "[model]\nname = 'rhino'\ndim = 16\nsamples = 4\n[model.stage]\nconfig = '" + stage +
           "'\n[model.history_encoder]\ndim = 8\nscales = [2, 3]\n"
           "[model.future_encoder]\ndim = 8\nscales = [2, 3]\n"
           "[model.generator]\nlatent_dim = 4\nlatent_width = 16\nhidden = 16\n" +
           extra;
  }
  std::shared_ptr<zoo::Model> model(const std::string& text, uint64_t seed = 0) {
    zoo::Config c = zoo::Config::parse(text, (dir.path / "rhino.toml").string(), dir.path);
    torch::manual_seed(seed);
    auto m = registries.create_model(c, window());
    c.check_unused();
    return m;
  }
  // The windows of small_batch: T kT, F kF at 10 Hz.
  static zoo::WindowSpec window() {
    zoo::WindowSpec w;
    w.history = kT, w.future = kF;
    return w;
  }
};

// Windows with a target, a leader and a left neighbour; the rest absent.
zoo::Batch small_batch(int64_t B = 3) {
  zoo::Batch batch = zoo::Batch::empty(B, kT, kF);
  for (int64_t b = 0; b < B; ++b) {
    const float k = static_cast<float>(b);
    put_vehicle(batch, b, 0, 0.0f, 0.0f, 20.0f + k, 0.3f * (1.0f - k));
    put_vehicle(batch, b, 1, 20.0f + k, 0.1f, 22.0f, 0.0f);
    put_vehicle(batch, b, 4, 2.0f, 3.6f, 18.0f + k, -0.2f);
    batch.maneuver[b][0] = b % 3;
  }
  return batch;
}

using zoo::test::load_state;
using zoo::test::save_state;

// Members of hyperedge `edge` (column) of a [V, E] incidence.
std::vector<int64_t> members(const torch::Tensor& incidence, int64_t edge) {
  std::vector<int64_t> out;
  for (int64_t i = 0; i < incidence.size(0); ++i)
    if (incidence[i][edge].item<float>() > 0) out.push_back(i);
  return out;
}

}  // namespace

// Agents 0-3 present with embeddings at 0, 10, 30 and 100 degrees; cosine
// affinities order the groups by hand: 0 -> {0,1}, 1 -> {0,1}, 2 -> {1,2},
// 3 -> {2,3} at scale 0 (pairwise), and {0,1,2} x 3, {1,2,3} at J = 3.
TEST(Rhino, TopologyInferenceGivesTheExactIncidencePerScale) {
  Rhino r;
  zoo::Batch batch = zoo::Batch::empty(1, kT, kF);
  for (int64_t n = 0; n < 4; ++n)
    put_vehicle(batch, 0, n, 10.0f * n, 0.0f, 20.0f, 0.0f);
  const double deg = M_PI / 180.0;
  auto q = torch::zeros({1, 9, 2});
  for (auto [n, angle] : {std::pair{0, 0.0}, {1, 10.0}, {2, 30.0}, {3, 100.0}, {5, 10.0}}) {
    q[0][n][0] = std::cos(angle * deg);
    q[0][n][1] = std::sin(angle * deg);
  }  // slot 5 is absent: its embedding must not matter
  for (const char* duplicates : {"keep", "remove"}) {
    zoo::Config c = zoo::Config::parse(
        std::string("scales = [3]\nduplicates = '") + duplicates + "'\n", "t.toml");
    auto builder = r.registries.graph_builders.create("rhino_hypergraph_topology", c,
                                                      zoo::BuildContext{r.registries, {}});
    c.check_unused();
    zoo::Graph g = builder->build(batch, q);
    ASSERT_EQ(g.incidence.sizes(), (std::vector<int64_t>{1, 9, 18}));
    auto h = g.incidence[0];
    const bool keep = std::string(duplicates) == "keep";
    using M = std::vector<int64_t>;
    // scale 0: columns 0..8
    EXPECT_EQ(members(h, 0), (M{0, 1}));
    EXPECT_EQ(members(h, 1), keep ? (M{0, 1}) : M{});  // the same set as edge 0
    EXPECT_EQ(members(h, 2), (M{1, 2}));
    EXPECT_EQ(members(h, 3), (M{2, 3}));
    // scale 1 (J = 3): columns 9..17
    EXPECT_EQ(members(h, 9), (M{0, 1, 2}));
    EXPECT_EQ(members(h, 10), keep ? (M{0, 1, 2}) : M{});
    EXPECT_EQ(members(h, 11), keep ? (M{0, 1, 2}) : M{});
    EXPECT_EQ(members(h, 12), (M{1, 2, 3}));
    EXPECT_EQ(g.edge_mask[0][1].item<bool>(), keep);
    EXPECT_EQ(g.edge_mask[0][11].item<bool>(), keep);
    // Absent agents own no hyperedge and join none.
    for (int64_t n = 4; n < 9; ++n) {
      EXPECT_TRUE(members(h, n).empty()) << n;
      EXPECT_TRUE(members(h, 9 + n).empty()) << n;
      EXPECT_FALSE(g.edge_mask[0][n].item<bool>());
      EXPECT_EQ(h[n].sum().item<float>(), 0.0f) << n;
    }
    EXPECT_NEAR(g.extras.at("affinity")[0][0][2].item<float>(), std::cos(30 * deg), 1e-6);
  }
  // A group larger than the valid nodes takes them all.
  zoo::Config big = zoo::Config::parse("scales = [5]\n", "t.toml");
  auto builder = r.registries.graph_builders.create("rhino_hypergraph_topology", big,
                                                    zoo::BuildContext{r.registries, {}});
  EXPECT_EQ(members(builder->build(batch, q).incidence[0], 9 + 3),
            (std::vector<int64_t>{0, 1, 2, 3}));
  // Agent-Behavior nodes: an infeasible behaviour joins nothing.
  batch.lane_feasible[0][0][0] = false;
  auto qb = torch::randn({1, 27, 4});
  zoo::Graph gb = builder->build(batch, qb);
  EXPECT_EQ(gb.incidence.sizes(), (std::vector<int64_t>{1, 27, 54}));
  EXPECT_EQ(gb.incidence[0][0].sum().item<float>(), 0.0f);
  EXPECT_FALSE(gb.node_mask[0][0].item<bool>());
  EXPECT_TRUE(gb.node_mask[0][1].item<bool>());
  EXPECT_EQ(gb.incidence[0].select(1, 1).sum().item<float>(), 2.0f);  // node 1, scale 0

  zoo::Config bad = zoo::Config::parse("scales = [1]\n", "t.toml");
  EXPECT_EQ(error_of([&] {
              r.registries.graph_builders.create("rhino_hypergraph_topology", bad,
                                                 zoo::BuildContext{r.registries, {}});
            }),
            "t.toml: scales: expected each integer from 2 to 64, got 1");
  zoo::Config dup = zoo::Config::parse("duplicates = 'drop'\n", "t.toml");
  EXPECT_EQ(error_of([&] {
              r.registries.graph_builders.create("rhino_hypergraph_topology", dup,
                                                 zoo::BuildContext{r.registries, {}});
            }),
            "t.toml: duplicates: expected 'keep' or 'remove', got 'drop'");
  EXPECT_NE(error_of([&] {
              builder->build(batch, torch::zeros({1, 7, 2}));
            }).find("7 nodes"),
            std::string::npos);
}

TEST(Rhino, GumbelSoftmaxRowsSumToOneAndHardenAsTauFalls) {
  torch::manual_seed(1);
  auto logits = torch::randn({200, 4});
  double previous = 0;
  for (double tau : {2.0, 1.0, 0.1, 0.01}) {
    auto c = zoo::rhino::gumbel_softmax(logits, tau, true);
    EXPECT_TRUE(torch::allclose(c.sum(-1), torch::ones({200}), 1e-5, 1e-5)) << tau;
    EXPECT_GE(c.min().item<float>(), 0.0f);
    const double sharpness = std::get<0>(c.max(-1)).mean().item<double>();
    EXPECT_GT(sharpness, previous) << tau;
    previous = sharpness;
  }
  EXPECT_GT(previous, 0.99);  // tau = 0.01: one-hot rows
  // Without noise, a small tau gives the one-hot of the argmax.
  auto hard = zoo::rhino::gumbel_softmax(logits, 1e-3, false);
  EXPECT_TRUE(torch::equal(hard.argmax(-1), logits.argmax(-1)));
  EXPECT_GT(std::get<0>(hard.max(-1)).min().item<float>(), 0.99f);
}

// The four runs of the ablation table: RHINO and its ablations from their
// shipped configs (the quick profile, T and F set for the small batch).
TEST(Rhino, ShippedConfigsAndAblationsPredictKSamplesPerAgent) {
  Rhino r;
  zoo::Batch batch = small_batch(2);
  for (const char* file : {"rhino", "rhino-wo-hg", "rhino-wo-mm", "rhino-wo-pdl"}) {
    zoo::Config c =
        zoo::Config::load(std::string(ZOO_TEST_SOURCE_DIR) + "/configs/models/" + file + ".toml");
    c.apply_profile("quick");
    c.set("model.samples", "6");
    torch::manual_seed(0);
    auto m = r.registries.create_model(c, Rhino::window());
    c.mark_used("train"), c.mark_used("eval");
    c.mark_used("profile");
    c.check_unused();
    zoo::Prediction p = m->predict(batch, {});
    p.validate(batch);
    ASSERT_EQ(p.samples.sizes(), (std::vector<int64_t>{2, 9, 6, kF, 2})) << file;
    EXPECT_EQ(p.point.sizes(), (std::vector<int64_t>{2, 9, kF, 2})) << file;
    EXPECT_EQ(p.samples.select(1, 2).abs().sum().item<float>(), 0.0f) << file;  // absent
    EXPECT_GT(p.samples.select(1, 0).abs().sum().item<float>(), 0.0f) << file;
    // point is one of the samples.
    auto d = (p.samples[0][0] - p.point[0][0].unsqueeze(0)).abs().sum({1, 2});
    EXPECT_EQ(d.min().item<float>(), 0.0f) << file;
    // PredictOptions::samples overrides K.
    zoo::PredictOptions three;
    three.samples = 3;
    EXPECT_EQ(m->predict(batch, three).samples.size(2), 3) << file;
    auto terms = m->loss(batch);
    EXPECT_TRUE(std::isfinite(terms.at("total").item<float>())) << file;
    EXPECT_EQ(terms.count("kl"), std::string(file) == "rhino-wo-pdl" ? 0u : 1u) << file;
  }
}

TEST(Rhino, SamplesDifferWithThePdlAndAreIdenticalWithout) {
  Rhino r;
  zoo::Batch batch = small_batch(2);
  auto with = r.model(r.toml())->predict(batch, {}).samples[0][0];  // [K, F, 2]
  EXPECT_GT((with[0] - with[1]).abs().max().item<float>(), 1e-4);
  std::string text = r.toml();
  text.insert(text.find("latent_dim"), "latent = false\n");
  auto without = r.model(text)->predict(batch, {}).samples[0][0];
  EXPECT_EQ((without[0] - without[1]).abs().max().item<float>(), 0.0f);
  EXPECT_EQ((without[0] - without[3]).abs().max().item<float>(), 0.0f);
}

// curve_degree = d: every sample is the constant-velocity anchor (linear in
// the frame) plus two Bezier curves of degree d (polynomials of degree d in
// the frame), so its (d + 1)-th difference over frames vanishes; the
// paper's per-frame head (0) leaves it far from 0.
TEST(Rhino, CurveDegreeMakesEverySampleAPolynomialOfThatDegree) {
  Rhino r;
  zoo::Batch batch = small_batch();
  auto roughness = [&](const std::string& extra, int64_t order) {
    auto samples = r.model(r.toml(extra))->predict(batch, {}).samples;  // [B, N, K, F, 2]
    return at::diff(samples.select(1, 0).to(torch::kDouble), order, -2).abs().max().item<double>();
  };
  EXPECT_LT(roughness("curve_degree = 3\n", 4), 1e-4);
  EXPECT_GT(roughness("curve_degree = 3\n", 3), 1e-6);  // a cubic, not a line
  EXPECT_GT(roughness("curve_degree = 0\n", 4), 1e-3);
}

TEST(Rhino, OverfitsOneSmallBatch) {
  Rhino r;
  auto model = r.model(r.toml());
  zoo::Batch batch = small_batch(3);
  torch::optim::Adam adam(model->module()->parameters(), torch::optim::AdamOptions(3e-3));
  const double first = model->loss(batch).at("total").item<double>();
  double last = first;
  for (int step = 0; step < 300; ++step) {
    adam.zero_grad();
    auto terms = model->loss(batch);
    terms.at("total").backward();
    adam.step();
    last = terms.at("total").item<double>();
  }
  std::cout << "rhino overfit: loss " << first << " -> " << last << " (ratio " << first / last
            << ") in 300 steps\n";
  EXPECT_GT(first / last, 10.0);
}

TEST(Rhino, FrozenStageGetsNoGradientsAndFinetuneTrainsIt) {
  Rhino r;
  zoo::Batch batch = small_batch(2);
  for (bool finetune : {false, true}) {
    std::string text = r.toml();
    if (finetune) text.insert(text.find("[model.history_encoder]"), "finetune = true\n");
    auto model = r.model(text);
    model->loss(batch).at("total").backward();
    double stage = 0;
    for (const auto& item : model->module()->named_parameters()) {
      const auto& p = item.value();
      if (item.key().rfind("stage.", 0) == 0 && p.grad().defined())
        stage += p.grad().abs().sum().item<double>();
    }
    if (finetune)
      EXPECT_GT(stage, 0.0);
    else
      EXPECT_EQ(stage, 0.0);
  }
}

TEST(Rhino, SaveLoadAndSeedGiveIdenticalSamples) {
  Rhino r;
  zoo::Batch batch = small_batch(2);
  auto a = r.model(r.toml(), 1);
  auto b = r.model(r.toml(), 2);
  torch::manual_seed(7);
  auto pa = a->predict(batch, {}).samples;
  torch::manual_seed(7);
  EXPECT_FALSE(torch::equal(pa, b->predict(batch, {}).samples));
  load_state(*b, save_state(*a));
  torch::manual_seed(7);
  EXPECT_TRUE(torch::equal(pa, b->predict(batch, {}).samples));
  auto c = r.model(r.toml(), 1);
  torch::manual_seed(7);
  EXPECT_TRUE(torch::equal(pa, c->predict(batch, {}).samples));
}

TEST(Rhino, BadConfigValuesAndBatchesAreOneLineErrors) {
  Rhino r;
  const std::string file = (r.dir.path / "rhino.toml").string();
  auto error = [&](const std::string& from, const std::string& to) {
    std::string text = r.toml();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return error_of([&] { r.model(text); });
  };
  EXPECT_EQ(error("samples = 4", "samples = 0"),
            file + ": model.samples: expected an integer >= 1, got 0");
  EXPECT_EQ(error("dim = 16", "dim = -1"), file + ": model.dim: expected an integer >= 1, got -1");
  EXPECT_EQ(error("latent_dim = 4", "latent_dim = 0"),
            file + ": model.generator.latent_dim: expected an integer >= 1, got 0");
  EXPECT_EQ(error("hidden = 16", "hidden = 16\nsample_from = 'both'"),
            file + ": model.generator.sample_from: expected 'posterior' or 'prior', got 'both'");
  EXPECT_EQ(error("hidden = 16", "hidden = 16\ncurve_degree = -1"),
            file + ": model.generator.curve_degree: expected an integer >= 0, got -1");
  EXPECT_EQ(error("samples = 4", "samples = 4\nfuture_anchor = 'cv'"),
            file +
                ": model.future_anchor: expected 'constant-velocity' or 'last-position', got "
                "'cv'");
  EXPECT_EQ(
      error("[model.history_encoder]\ndim = 8", "[model.history_encoder]\ndim = 8\ntau = 0.0"),
      file + ": model.history_encoder.tau: expected a number > 0, got 0");
  EXPECT_EQ(error("[model.future_encoder]\ndim = 8\nscales = [2, 3]",
                  "[model.future_encoder]\ndim = 8\nscales = []"),
            file + ": model.future_encoder.scales: expected at least one group size, got []");
  EXPECT_NE(error("giraffe.toml'", "nothing.toml'").find("nothing.toml: cannot open config file"),
            std::string::npos);
  EXPECT_EQ(error("[model.history_encoder]", "[model.history_encoder]\nname = 'hypergraf'"),
            file +
                ": model.history_encoder.name: unknown encoder 'hypergraf' (known: "
                "giraffe_dgcn, giraffe_diffusion_conv, rhino_hypergraph_encoder)");
  EXPECT_EQ(error("[model.generator]", "[model.generator]\nlatent_layerz = 2"),
            file +
                ": model.generator.latent_layerz: model 'rhino' [generator] has no key "
                "'latent_layerz' (did you mean 'latent_layers'? its keys: latent, sample_from, "
                "latent_dim, latent_layers, latent_width, hidden, curve_degree)");

  auto model = r.model(r.toml());
  zoo::Batch other = zoo::Batch::empty(1, kT + 1, kF);
  EXPECT_EQ(error_of([&] { model->predict(other, {}); }),
            "rhino: built for windows of T 6, F 5 (the dataset's), got a batch with T 7, F 5");
}

// Every other key of the model and its tables: a bad value is one line
// naming the file, the dotted key and what was expected.
TEST(Rhino, EveryConfigKeyRejectsBadValuesInOneLine) {
  Rhino r;
  const std::string file = (r.dir.path / "rhino.toml").string();
  struct Case {
    const char* table;  // the table header the line goes under
    const char* line;
    const char* key;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"[model]", "train_samples = 0", "model.train_samples", "expected an integer >= 1, got 0"},
      {"[model]", "position_scale = 0.0", "model.position_scale", "expected a number > 0, got 0"},
      {"[model]", "velocity_scale = -1.0", "model.velocity_scale", "expected a number > 0, got -1"},
      {"[model]", "loss_pred_weight = -1.0", "model.loss_pred_weight",
       "expected a number >= 0, got -1"},
      {"[model]", "loss_kl_weight = -0.5", "model.loss_kl_weight",
       "expected a number >= 0, got -0.5"},
      {"[model]", "loss_recon_weight = -2.0", "model.loss_recon_weight",
       "expected a number >= 0, got -2"},
      {"[model]", "loss_variety_weight = -1.0", "model.loss_variety_weight",
       "expected a number >= 0, got -1"},
      {"[model]", "prior_variance = 0.0", "model.prior_variance", "expected a number > 0, got 0"},
      {"[model]", "loss_agents = 'some'", "model.loss_agents",
       "expected 'all' or 'target', got 'some'"},
      {"[model.generator]", "latent = 'yes'", "model.generator.latent",
       "expected a boolean, got a string"},
      {"[model.generator]", "latent_layers = 0", "model.generator.latent_layers",
       "expected an integer >= 1, got 0"},
      {"[model.history_encoder]", "categories = 0", "model.history_encoder.categories",
       "expected an integer >= 1, got 0"},
      {"[model.history_encoder]", "iterations = 0", "model.history_encoder.iterations",
       "expected an integer >= 1, got 0"},
      {"[model.history_encoder]", "gumbel_at_eval = 1", "model.history_encoder.gumbel_at_eval",
       "expected a boolean, got an integer"},
      {"[model.future_encoder]", "duplicates = 'drop'", "model.future_encoder.duplicates",
       "expected 'keep' or 'remove', got 'drop'"},
      {"[model.stage]", "finetune = 'no'", "model.stage.finetune",
       "expected a boolean, got a string"},
  };
  for (const Case& c : cases) {
    std::string text = r.toml();
    const std::string header = std::string(c.table) + "\n";
    text.insert(text.find(header) + header.size(), std::string(c.line) + "\n");
    EXPECT_EQ(error_of([&] { r.model(text); }), file + ": " + c.key + ": " + c.expected) << c.line;
  }
  std::string width = r.toml();
  width.replace(width.find("latent_width = 16"), 17, "latent_width = 0");
  EXPECT_EQ(error_of([&] { r.model(width); }),
            file + ": model.generator.latent_width: expected an integer >= 1, got 0");
  // [model.inputs] and the stage checkpoint.
  EXPECT_EQ(error_of([&] { r.model(r.toml("[model.inputs]\nmultimodal = 2\n")); }),
            file + ": model.inputs.multimodal: expected a boolean, got an integer");
  std::string missing = r.toml();
  missing.insert(missing.find("[model.history_encoder]"), "checkpoint = 'nowhere/best.pt'\n");
  const std::string e = error_of([&] { r.model(missing); });
  EXPECT_NE(e.find("nowhere/best.pt"), std::string::npos) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 0) << e;
}
