#include "multipath.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>

#include <zoo/nn/eval_scope.h>
#include <zoo/registry.h>

#include "aggregation.h"
#include "context_gating.h"
#include "mixture.h"
#include "road_inputs.h"

namespace zoo::mapaware {

namespace {

struct MultiPathOptions {
  int64_t hidden = 32;   // h: the target and each agent are 2h wide, the road h
  int64_t blocks = 5;    // CG blocks per MCG
  int64_t modes = 6;     // M per head
  int64_t ensemble = 5;  // E heads
  int64_t segment = 5;   // lane points per road token
  int64_t history = 30;  // T
  int64_t future = 50;   // F
  AggregationOptions aggregation;
  FeatureScales scales;
};

// One agent's history -> [2h]: the last state of an LSTM over the steps,
// beside an MCG over the steps (each an MLP of its features and a one-hot
// of its time) without context; unobserved steps are absent.
struct HistoryEncoderImpl : torch::nn::Module {
  HistoryEncoderImpl(int64_t T, int64_t h, int64_t blocks)
      : lstm(register_module(
            "lstm", torch::nn::LSTM(torch::nn::LSTMOptions(kAgentFeatures, h).batch_first(true)))),
        step(register_module("step", two_layer_mlp(kAgentFeatures + T, h, h))),
        gating(register_module("gating", MultiContextGating(h, blocks))) {}

  // features [R, T, 5] -> [R, 2h]
  torch::Tensor forward(const torch::Tensor& features) {
    const int64_t R = features.size(0), T = features.size(1);
    auto last = std::get<0>(lstm->forward(features)).select(1, T - 1);             // [R, h]
    auto time = torch::eye(T, features.options()).unsqueeze(0).expand({R, T, T});  // [R, T, T]
    auto observed = features.select(-1, kAgentFeatures - 1) > 0.5;                 // [R, T]
    auto steps = step->forward(torch::cat({features, time}, -1)) *
                 observed.unsqueeze(-1).to(features.scalar_type());  // [R, T, h]
    auto context = torch::ones({R, steps.size(-1)}, features.options());
    return torch::cat({last, gating->forward(steps, context, observed).context}, -1);
  }

  torch::nn::LSTM lstm;
  torch::nn::Sequential step;
  MultiContextGating gating;
};
TORCH_MODULE(HistoryEncoder);

// One head: M learned anchors gated by the scene embedding, each decoded
// into F x (dx, dy, log sigma_x, log sigma_y, rho) and a logit.
struct AnchorDecoderImpl : torch::nn::Module {
  AnchorDecoderImpl(int64_t width, int64_t modes, int64_t future, int64_t blocks)
      : anchors(register_parameter("anchors", (torch::rand({modes, width}) * 2 - 1) /
                                                  std::sqrt(static_cast<double>(width)))),
        gating(register_module("gating", MultiContextGating(width, blocks))),
        head(register_module("head", two_layer_mlp(width, width, future * 5 + 1))),
        future(future) {}

  // scene [B, D] -> raw [B, M, F, 5], logit [B, M]
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& scene) {
    const int64_t B = scene.size(0), M = anchors.size(0);
    auto set = anchors.unsqueeze(0).expand({B, M, anchors.size(1)});
    auto out = head->forward(gating->forward(set, scene).set);  // [B, M, 5F + 1]
    return {out.slice(-1, 0, 5 * future).view({B, M, future, 5}), out.select(-1, 5 * future)};
  }

  torch::Tensor anchors;  // [M, D]
  MultiContextGating gating;
  torch::nn::Sequential head;
  int64_t future;
};
TORCH_MODULE(AnchorDecoder);

}  // namespace

struct MultiPathImpl : torch::nn::Module {
  explicit MultiPathImpl(const MultiPathOptions& o)
      : options(o),
        target(register_module("target", HistoryEncoder(o.history, o.hidden, o.blocks))),
        others(register_module("others", HistoryEncoder(o.history, o.hidden, o.blocks))),
        interaction(register_module("interaction", MultiContextGating(2 * o.hidden, o.blocks))),
        road_points(register_module(
            "road_points", PolylineEncoder(kLanePointFeatures, o.hidden, o.hidden, o.segment))),
        road_context(
            register_module("road_context", two_layer_mlp(4 * o.hidden, o.hidden, o.hidden))),
        road(register_module("road", MultiContextGating(o.hidden, o.blocks))),
        decoders(register_module("decoders", torch::nn::ModuleList())) {
    for (int64_t e = 0; e < o.ensemble; ++e)
      decoders->push_back(AnchorDecoder(5 * o.hidden, o.modes, o.future, o.blocks));
  }

  // The scene embedding [B, 5h]: target [2h], interactions [2h], road [h].
  torch::Tensor encode(const Batch& batch) {
    const int64_t B = batch.batch_size(), N = batch.history.size(1), T = batch.history_frames();
    auto features = agent_features(batch, options.scales);                      // [B, N, T, 5]
    auto own = target->forward(features.select(1, 0));                          // [B, 2h]
    auto present = (batch.agent_mask & last_observed(batch).seen).slice(1, 1);  // [B, N-1]
    auto neighbours =
        others->forward(features.slice(1, 1).reshape({B * (N - 1), T, kAgentFeatures}))
            .view({B, N - 1, 2 * options.hidden}) *
        present.unsqueeze(-1).to(own.scalar_type());                       // [B, N-1, 2h]
    auto social = interaction->forward(neighbours, own, present).context;  // [B, 2h]
    auto tokens = road_points->forward(lane_point_features(batch, options.scales), batch.lane_mask);
    auto lanes = road->forward(tokens.value, road_context->forward(torch::cat({own, social}, -1)),
                               tokens.mask)
                     .context;                    // [B, h]
    return torch::cat({own, social, lanes}, -1);  // [B, 5h]
  }

  // Each head's mixture for the target, on `anchor` [B, F, 2].
  std::vector<Mixture> forward(const Batch& batch, const torch::Tensor& anchor) {
    auto scene = encode(batch);
    std::vector<Mixture> heads;
    for (const auto& d : *decoders) {
      auto [raw, logit] = d->as<AnchorDecoder>()->forward(scene);
      heads.push_back(mixture_from_raw(raw, logit, anchor, options.scales.position));
    }
    return heads;
  }

  MultiPathOptions options;
  HistoryEncoder target, others;
  MultiContextGating interaction;
  PolylineEncoder road_points;
  torch::nn::Sequential road_context;
  MultiContextGating road;
  torch::nn::ModuleList decoders;
};

Schema MultiPathModel::schema() {
  return Schema()
      .integer("hidden", 32, 1, 4096,
               "h: each agent's history encoding is 2h wide, the road's h, the scene 5h")
      .integer("blocks", 5, 1, 32,
               "context-gating blocks per multi-context gating (MultiPath++: 5)")
      .integer("modes", 6, 1, 64, "M: anchors per head and modes predicted (MultiPath++: 6)")
      .integer("ensemble", 5, 1, 64, "E: decoder heads whose E x M trajectories are aggregated")
      .integer("segment", 5, 1, 100, "lane points per road token")
      .positive("aggregation_radius", 2.0,
                "m of mean displacement within which a centroid covers a trajectory")
      .integer("aggregation_iterations", 3, 0, 32,
               "weighted k-means passes after the greedy choice")
      .extend(feature_scales_schema())
      .extend(zoo::nn::future_anchor_schema());
}

MultiPathModel::MultiPathModel(const Config& config, const WindowSpec& window) : window_(window) {
  const Options in(config, schema());
  window.require_road("multipath");
  MultiPathOptions o;
  o.hidden = in.integer("hidden");
  o.blocks = in.integer("blocks");
  o.modes = in.integer("modes");
  o.ensemble = in.integer("ensemble");
  o.segment = in.integer("segment");
  o.history = window.history;
  o.future = window.future;
  o.aggregation = {o.modes, in.number("aggregation_radius"), in.integer("aggregation_iterations")};
  o.scales = feature_scales(in);
  anchor_ = zoo::nn::future_anchor_from_config(config);
  net_ = std::make_shared<MultiPathImpl>(o);
}

MultiPathModel::~MultiPathModel() = default;

std::shared_ptr<torch::nn::Module> MultiPathModel::module() {
  return net_;
}

std::map<std::string, std::string> MultiPathModel::notes() const {
  const auto& o = net_->options;
  return {{"aggregation", o.ensemble == 1 ? std::string("one head: its M components as they are")
                                          : fmt::format("{} heads x {} trajectories -> {} modes",
                                                        o.ensemble, o.modes, o.modes)}};
}

Prediction MultiPathModel::predict(const Batch& batch, const PredictOptions&) {
  window_.check_road(batch, "multipath");
  c10::InferenceMode inference;
  zoo::nn::EvalScope eval(*net_);
  const int64_t B = batch.batch_size(), N = batch.history.size(1);
  auto heads = net_->forward(batch, zoo::nn::future_anchor(batch, anchor_).select(1, 0));
  Mixture out = heads.front();
  if (heads.size() > 1) {
    // The E heads' components, each head's probabilities shared by E.
    Mixture pooled;
    std::vector<torch::Tensor> mean, sigma, rho, logit;
    const double share = std::log(static_cast<double>(heads.size()));
    for (const Mixture& h : heads) {
      mean.push_back(h.mean), sigma.push_back(h.sigma), rho.push_back(h.rho);
      logit.push_back(torch::log_softmax(h.logit, -1) - share);
    }
    pooled = {torch::cat(mean, 1), torch::cat(sigma, 1), torch::cat(rho, 1), torch::cat(logit, 1)};
    out = aggregate(pooled, net_->options.aggregation);
  }
  auto rows = torch::arange(B, batch.maneuver.options()) * N;  // the target's rows
  return mixture_prediction(out, rows, batch.agent_mask.select(1, 0), B, N);
}

// Every head's hard-assignment loss on the target (MultiPath's: the NLL of
// the component closest to the truth and the cross entropy of its
// logits), summed over the heads.
LossTerms MultiPathModel::loss(const Batch& batch) {
  window_.check_road(batch, "multipath");
  auto heads = net_->forward(batch, zoo::nn::future_anchor(batch, anchor_).select(1, 0));
  auto truth = batch.future.select(1, 0);  // [B, F, 2]
  auto mask = batch.future_mask.select(1, 0) & batch.agent_mask.select(1, 0).unsqueeze(-1);
  torch::Tensor nll, ce;
  for (const Mixture& h : heads) {
    MixtureLoss l = mixture_loss(h, truth, mask, net_->options.scales.position, 0.0);
    nll = nll.defined() ? nll + l.nll : l.nll;
    ce = ce.defined() ? ce + l.ce : l.ce;
  }
  const double E = static_cast<double>(heads.size());
  return {{"total", nll + ce}, {"nll", nll / E}, {"ce", ce / E}};
}

ZOO_REGISTER(models, MultiPathModel, "multipath",
             "MultiPath++: context-gating encoders of history, agents and lanes, learned anchors, "
             "Gaussian mixture, trajectory aggregation");

}  // namespace zoo::mapaware
