// The model "rhino" (paper §3.3): GIRAFFE stage -> historical and future
// relational encoders -> posterior distribution learner -> residual motion
// generator, K samples in one batched pass; loss
// alpha MSE + beta KL + lambda recon + min-of-K variety.
#include <optional>

#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/nn/eval_scope.h>
#include <zoo/nn/rollout.h>
#include <zoo/registry.h>
#include <zoo/trainer.h>

#include "components.h"
#include "nets.h"

namespace zoo::rhino {

struct RhinoOptions {
  int64_t dim = 128;  // d: history embedding
  int64_t samples = 20;
  int64_t train_samples = 20;  // K drawn per training step (the variety loss' min over K)
  double position_scale = 10.0, velocity_scale = 10.0;
  double alpha = 1.0, beta = 0.8, recon = 0.5, variety = 1.0;  // loss weights
  double prior_variance = 0.5;                                 // lambda of N(0, lambda I)
  bool multimodal = true;  // inputs.multimodal: L/K/R nodes (false: one fused candidate)
  bool finetune = false;   // stage.finetune
  bool all_agents = true;  // loss_agents = "all" (else "target")
  // where the generated futures start (future_anchor)
  zoo::nn::FutureAnchor anchor = zoo::nn::FutureAnchor::kConstantVelocity;
  GeneratorOptions gen;
};

// The components RHINO wires together, each made by name through the registry.
struct RhinoModel::Parts {
  std::shared_ptr<Model> stage;  // GIRAFFE
  std::shared_ptr<GraphBuilder> history_graph, future_graph;
  std::shared_ptr<Encoder> history_encoder, future_encoder;
};

namespace {
constexpr int64_t kFeatures = 7;  // rel x, y; vx, vy; observed; x, y in the window frame
}

// RHINO's own parameters, with the encoders' and the stage's as submodules so
// that one checkpoint holds the whole model.
struct RhinoNetImpl : torch::nn::Module {
  RhinoNetImpl(const RhinoOptions& o, int64_t history_width, int64_t future_width) {
    embed = register_module("embed", torch::nn::Linear(kFeatures, 32));
    gru =
        register_module("gru", torch::nn::GRU(torch::nn::GRUOptions(32, o.dim).batch_first(true)));
    if (o.gen.latent)
      pdl =
          register_module("pdl", PosteriorDistributionLearner(future_width, history_width, o.gen));
    // V^p = [Z, V_T]; without the PDL the embeddings [V_F, V_T] go straight in.
    generator = register_module(
        "generator", MotionGenerator(o.gen.latent ? o.gen.latent_dim : 0,
                                     history_width + (o.gen.latent ? 0 : future_width), o.gen));
  }
  torch::nn::Linear embed{nullptr};
  torch::nn::GRU gru{nullptr};
  PosteriorDistributionLearner pdl{nullptr};
  MotionGenerator generator{nullptr};
};

namespace {

Config component_table(const Config& config, const std::string& key, const std::string& name) {
  Config t = config.table(key);
  if (!t.has("name")) t.set("name", "\"" + name + "\"");
  return t;
}

}  // namespace

RhinoModel::RhinoModel(const Config& config, const BuildContext& context)
    : options_(std::make_unique<RhinoOptions>()), parts_(std::make_unique<Parts>()) {
  RhinoOptions& o = *options_;
  const Config& c = config;
  const Options in(c, RhinoModel::schema());
  o.dim = in.integer("dim");
  o.samples = in.integer("samples");
  // Absent, train_samples follows samples (not the declared 20).
  o.train_samples = in.has("train_samples") ? in.integer("train_samples") : o.samples;
  o.position_scale = in.number("position_scale");
  o.velocity_scale = in.number("velocity_scale");
  o.alpha = in.number("loss_pred_weight");
  o.beta = in.number("loss_kl_weight");
  o.recon = in.number("loss_recon_weight");
  o.variety = in.number("loss_variety_weight");
  o.prior_variance = in.number("prior_variance");
  o.all_agents = in.choice("loss_agents") == "all";
  o.anchor = zoo::nn::future_anchor_from_config(c);
  // T and F from the dataset (BuildContext::window), not from keys.
  o.gen.history_frames = context.window.history;
  o.gen.future_frames = context.window.future;
  // RHINO's own sub-tables, each checked against its schema.
  auto sub = [&in](const char* key, const Schema& schema) {
    Config t = in.table(key);
    schema.check(t, std::string("model 'rhino' [") + key + "]");
    return Options(t, schema);
  };
  o.multimodal = sub("inputs", inputs_schema()).flag("multimodal");

  const Options g = sub("generator", generator_schema());
  o.gen.latent = g.flag("latent");
  o.gen.from_prior = g.choice("sample_from") == "prior";
  o.gen.latent_dim = g.integer("latent_dim");
  o.gen.latent_layers = g.integer("latent_layers");
  o.gen.latent_width = g.integer("latent_width");
  o.gen.hidden = g.integer("hidden");
  o.gen.curve_degree = g.integer("curve_degree");

  // The GIRAFFE stage: its own config file (and profile), optionally trained weights.
  const Options stage = sub("stage", stage_schema());
  const Config& s = stage.config();
  Config stage_config = Config::load(s.get_path("config"));
  if (std::string p = stage.text("profile"); !p.empty()) stage_config.apply_profile(p);
  Registries& registries = context.registries;
  parts_->stage = registries.create_model(stage_config, context.window);
  // checkpoint_hash (set by zoo run's stage_run): the hash the stage was trained under.
  if (stage.has("checkpoint"))
    Trainer::load_model(*parts_->stage, stage.path("checkpoint"), stage.text("checkpoint_hash"),
                        &context.window);
  o.finetune = stage.flag("finetune");
  if (!parts_->stage->module()) s.fail("config", "the stage model has no parameters");
  if (!o.finetune)
    for (auto& p : parts_->stage->module()->parameters())
      p.set_requires_grad(false);

  // The stage says what it offers (Model::offered_extras): the width of its
  // Agent-Behavior node features sizes the future encoder's input.
  const auto offered = parts_->stage->offered_extras();
  const auto behaviour = offered.find(extras::kBehaviorFeatures);
  if (behaviour == offered.end() || behaviour->second.empty())
    s.fail("config", "the stage model does not offer extras['behavior_features'] (GIRAFFE does)");
  const int64_t behaviour_width = behaviour->second.back();

  auto make_encoder = [&](const char* key, int64_t in) {
    Config t = component_table(c, key, "rhino_hypergraph_encoder");
    if (!t.has("in_features")) t.set("in_features", std::to_string(in));
    auto e = registries.encoders.create_named(t, context);
    if (e->out_features() < 1)
      t.fail("name", "this encoder does not say its output width (Encoder::out_features)");
    return e;
  };
  Config hg = component_table(c, "history_graph", "giraffe_agent_graph");
  parts_->history_graph = registries.graph_builders.create_named(hg, context);
  Config fg = component_table(c, "future_graph",
                              o.multimodal ? "giraffe_behavior_graph" : "giraffe_agent_graph");
  parts_->future_graph = registries.graph_builders.create_named(fg, context);
  parts_->history_encoder = make_encoder("history_encoder", o.dim);
  parts_->future_encoder = make_encoder("future_encoder", behaviour_width);
  const int64_t history_width = parts_->history_encoder->out_features();
  const int64_t future_width =
      parts_->future_encoder->out_features() * (o.multimodal ? kNumManeuvers : 1);

  net_ = std::make_shared<RhinoNetImpl>(o, history_width, future_width);
  if (auto m = parts_->history_encoder->module()) net_->register_module("history_encoder", m);
  if (auto m = parts_->future_encoder->module()) net_->register_module("future_encoder", m);
  net_->register_module("stage", parts_->stage->module());
}

RhinoModel::~RhinoModel() = default;

std::map<std::string, std::string> RhinoModel::notes() const {
  const RhinoOptions& o = *options_;
  return {{"latent", !o.gen.latent ? "none" : (o.gen.from_prior ? "prior" : "posterior")},
          {"point", "the sample nearest the mean of the K samples"}};
}
std::map<std::string, std::string> RhinoModel::check_exceptions() const {
  if (options_->gen.latent) return {};
  return {{"determinism",
           "w/o PDL has no latent Z: its K samples are one deterministic future repeated, so "
           "another seed gives the same samples (plugins/rhino/README.md)"}};
}

std::shared_ptr<torch::nn::Module> RhinoModel::module() {
  return net_;
}

namespace {

struct Forward {
  torch::Tensor agents;                  // [A] long: b * N + i of the present agents
  torch::Tensor anchor;                  // [A, F, 2] where the futures start (m)
  torch::Tensor past;                    // [A, T, 3] relative past (scaled) and observed
  MotionGeneratorImpl::Output out;       // future [A, K, F, 2], past [A, K, T, 2] (scaled)
  torch::Tensor mu, logvar;              // [A, Z] posterior (with the PDL)
  torch::Tensor prior_mu, prior_logvar;  // [A, Z] learned prior (sample_from = "prior")
};

}  // namespace

// One pass for K samples. `training`: posterior Z and stage gradients when
// fine-tuning. `target_only`: generate the target's futures alone (every
// agent is still encoded; the same Gaussian draws as for every agent).
static Forward run(RhinoNetImpl& net, RhinoModel::Parts& parts, const RhinoOptions& o,
                   const Batch& batch, int64_t K, bool training, bool target_only = false) {
  const auto& h = batch.history;  // [B, N, T, 4]
  const int64_t B = h.size(0), N = h.size(1), T = h.size(2), F = batch.future_frames();
  if (T != o.gen.history_frames || F != o.gen.future_frames) {
    throw Error(fmt::format(
        "rhino: built for windows of T {}, F {} (the dataset's), got a batch with T {}, F {}",
        o.gen.history_frames, o.gen.future_frames, T, F));
  }
  // The stage's L/K/R candidates and Agent-Behavior node features.
  PredictOptions stage_options;
  stage_options.keep_grad = training && o.finetune;
  Prediction sp = parts.stage->predict(batch, stage_options);
  const auto& behaviour = sp.extras.at(extras::kBehaviorFeatures);  // [B, N, 3, Dv]

  // History embedding per agent, then the historical relational encoder.
  auto last = last_observed(batch).position;                             // [B, N, 2]
  auto seen = batch.history_mask.any(-1) & batch.agent_mask;             // [B, N]
  auto observed = batch.history_mask.unsqueeze(-1).to(h.scalar_type());  // [B, N, T, 1]
  auto xy = h.slice(-1, 0, 2) / o.position_scale;
  auto relative = (h.slice(-1, 0, 2) - last.unsqueeze(2)) / o.position_scale;  // [B, N, T, 2]
  auto velocity = h.slice(-1, 2, 4) / o.velocity_scale;
  auto features =
      torch::cat({torch::cat({relative, velocity}, -1) * observed, observed, xy * observed},
                 -1);  // [B, N, T, 7]
  auto e = torch::leaky_relu(net.embed(features.view({B * N, T, kFeatures})), 0.1);
  auto h_hist = zoo::nn::gru_last_hidden(*net.gru, e).view({B, N, o.dim}) *
                seen.unsqueeze(-1).to(h.scalar_type());  // [B, N, d]
  Graph hg = parts.history_graph->build(batch, h_hist);
  if (!hg.features.defined()) hg.features = h_hist;
  auto v_t = parts.history_encoder->encode(batch, &hg);  // [B, N, W_T]

  // Future relational encoder: 3 behaviour nodes per agent, or one fused candidate.
  torch::Tensor node_input = behaviour;                                             // [B, N, 3, Dv]
  if (!o.multimodal) node_input = (sp.mode_prob.unsqueeze(-1) * behaviour).sum(2);  // [B, N, Dv]
  Graph fg = parts.future_graph->build(batch, node_input);
  if (!fg.features.defined()) fg.features = node_input;
  auto v_f = parts.future_encoder->encode(batch, &fg).reshape({B, N, -1});  // [B, N, W_F]

  // The present agents only, from here on (with target_only, the targets).
  Forward f;
  auto present = seen.reshape({B * N}).nonzero().squeeze(-1);  // [P]
  torch::Tensor among;  // [A] the generated rows among the present agents (target_only)
  f.agents = present;
  if (target_only) {
    among = (present % N == 0).nonzero().squeeze(-1);
    f.agents = present.index_select(0, among);
  }
  auto pick = [&](const torch::Tensor& t) { return t.flatten(0, 1).index_select(0, f.agents); };
  auto vt = pick(v_t), vf = pick(v_f);  // [A, W_T], [A, W_F]
  f.anchor = pick(zoo::nn::future_anchor(batch, o.anchor));
  f.past = pick(torch::cat({relative * observed, observed}, -1));  // [A, T, 3]

  Code code;
  if (o.gen.latent) {
    auto q = net.pdl->posterior(vf, vt);
    f.mu = q.mu, f.logvar = q.logvar;
    auto mu = q.mu, logvar = q.logvar;
    if (o.gen.from_prior) {
      auto p = net.pdl->prior(vt);
      f.prior_mu = p.mu, f.prior_logvar = p.logvar;
      if (!training) mu = p.mu, logvar = p.logvar;  // inference samples the learned prior
    }
    // Drawn for every present agent, so that the target's Z does not depend on target_only.
    auto eps = torch::randn({present.size(0), K, mu.size(-1)}, mu.options());
    if (target_only) eps = eps.index_select(0, among);
    code.sample = mu.unsqueeze(1) + (0.5 * logvar).exp().unsqueeze(1) * eps;  // Z ~ N(mu, s^2)
    code.agent = vt;                                                          // V^p = [Z, V_T]
  } else {
    code.agent = torch::cat({vf, vt}, -1);
  }
  f.out = net.generator->forward(code, f.past, K);
  return f;
}

Prediction RhinoModel::predict(const Batch& batch, const PredictOptions& options) {
  const RhinoOptions& o = *options_;
  zoo::nn::PredictScope scope(*net_, options.keep_grad);
  const int64_t K = options.samples > 0 ? options.samples : o.samples;
  Forward f = run(*net_, *parts_, o, batch, K, false, options.target_only);
  const int64_t B = batch.batch_size(), N = batch.history.size(1), F = batch.future_frames();
  const int64_t A = f.agents.size(0);
  auto samples = f.anchor.unsqueeze(1) + f.out.future * o.position_scale;  // [A, K, F, 2]
  // point: the sample nearest the mean of the K samples.
  auto mean = samples.mean(1, true);                             // [A, 1, F, 2]
  auto nearest = (samples - mean).pow(2).sum({2, 3}).argmin(1);  // [A]
  auto point = samples.gather(1, nearest.view({A, 1, 1, 1}).expand({A, 1, F, 2})).squeeze(1);
  Prediction p;
  p.samples = torch::zeros({B * N, K, F, 2}, samples.options())
                  .index_copy(0, f.agents, samples)
                  .view({B, N, K, F, 2});
  p.point = torch::zeros({B * N, F, 2}, samples.options())
                .index_copy(0, f.agents, point)
                .view({B, N, F, 2});
  // The historical hypergraph, for zoo report --scene (when the history
  // encoder is the hypergraph encoder).
  if (auto* encoder = dynamic_cast<HypergraphEncoder*>(parts_->history_encoder.get())) {
    Graph g = encoder->last_hypergraph();
    if (g.incidence.defined()) {
      p.extras[extras::kHypergraphAffinity] = g.extras.at("affinity");  // [B, N, N]
      p.extras[extras::kHypergraphIncidence] = g.incidence;             // [B, N, S1 * N]
      p.extras[extras::kHypergraphGroupSizes] =
          g.extras.at("group_sizes").view({1, 1, -1}).expand({B, N, -1});  // [B, N, S1]
    }
  }
  return p;
}

LossTerms RhinoModel::loss(const Batch& batch) {
  const RhinoOptions& o = *options_;
  Forward f = run(*net_, *parts_, o, batch, o.train_samples, true);
  const int64_t A = f.agents.size(0);
  auto pick = [&](const torch::Tensor& t) { return t.flatten(0, 1).index_select(0, f.agents); };
  auto future_mask = pick(batch.future_mask).to(f.past.scalar_type());  // [A, F]
  auto rows = future_mask.amax(-1);                                     // [A] has a future
  if (!o.all_agents) rows = rows * (f.agents % batch.history.size(1) == 0).to(rows.scalar_type());
  auto n_rows = rows.sum().clamp_min(1.0);
  auto target = (pick(batch.future) - f.anchor) / o.position_scale;  // [A, F, 2]

  // Per sample: mean squared error over the observed future frames [A, K].
  auto sq = (f.out.future - target.unsqueeze(1)).pow(2).sum(-1);  // [A, K, F]
  auto err = (sq * future_mask.unsqueeze(1)).sum(-1) / future_mask.sum(-1, true).clamp_min(1.0);
  auto l_pred = (err.select(1, 0) * rows).sum() / n_rows;            // alpha: one draw
  auto l_variety = (std::get<0>(err.min(1)) * rows).sum() / n_rows;  // min over K
  // lambda: the past reconstructed by every sample.
  auto past_mask = f.past.select(-1, 2);                                          // [A, T]
  auto rsq = (f.out.past - f.past.narrow(-1, 0, 2).unsqueeze(1)).pow(2).sum(-1);  // [A, K, T]
  auto l_recon =
      ((rsq * past_mask.unsqueeze(1)).sum({1, 2}) /
       (past_mask.sum(-1) * static_cast<double>(f.out.past.size(1))).clamp_min(1.0) * rows)
          .sum() /
      n_rows;
  LossTerms terms{{"pred", l_pred}, {"variety", l_variety}, {"recon", l_recon}};
  auto total = o.alpha * l_pred + o.variety * l_variety + o.recon * l_recon;
  if (o.gen.latent) {
    torch::Tensor kl;        // [A]
    if (o.gen.from_prior) {  // KL(q || p(Z | V_T))
      kl = 0.5 * (f.prior_logvar - f.logvar +
                  (f.logvar.exp() + (f.mu - f.prior_mu).pow(2)) / f.prior_logvar.exp() - 1.0)
                     .sum(-1);
    } else {  // KL(N(mu, sigma^2) || N(0, lambda I))
      const double lv = std::log(o.prior_variance);
      kl = 0.5 * ((f.logvar.exp() + f.mu.pow(2)) / o.prior_variance - 1.0 - f.logvar + lv).sum(-1);
    }
    auto l_kl = (kl * rows).sum() / n_rows;
    terms["kl"] = l_kl;
    total = total + o.beta * l_kl;
  }
  if (o.finetune) {
    auto stage = parts_->stage->loss(batch).at("total");
    terms["stage"] = stage;
    total = total + stage;
  }
  (void)A;
  terms["total"] = total;
  return terms;
}

ZOO_REGISTER(models, RhinoModel, "rhino",
             "RHINO: hypergraph relational reasoning over GIRAFFE's L/K/R candidates, CVAE, "
             "two-stage residual motion generator (K samples)");

}  // namespace zoo::rhino
