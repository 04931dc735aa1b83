#include "grip.h"

#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/nn/eval_scope.h>
#include <zoo/registry.h>

namespace zoo::baselines {

namespace {

constexpr int64_t kFeatures = 5;  // step dx, dy; x, y from the target; observed flag

struct GripOptions {
  std::vector<int64_t> channels{64, 64, 64};  // one graph-convolution block each
  int64_t temporal_kernel = 5;
  int64_t hops = 3;  // max_hop + 1 graph operators
  int64_t slots = 9;
  double dropout = 0.5;
  int64_t hidden = 60;  // GRU width, encoder and decoder
  int64_t layers = 2;   // stacked GRU layers
};

// One graph-convolution block: graph operation (Eq. of GRIP: sum over hops
// k of A_k (x W_k)), then BatchNorm, ReLU, temporal convolution, BatchNorm,
// dropout, with a residual path.
struct GraphConvBlockImpl : torch::nn::Module {
  GraphConvBlockImpl(int64_t in, int64_t out, const GripOptions& o, bool residual)
      : hops(o.hops),
        out_channels(out),
        spatial(register_module("spatial",
                                torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out * o.hops, 1)))),
        temporal(register_module(
            "temporal",
            torch::nn::Sequential(
                torch::nn::BatchNorm2d(out), torch::nn::ReLU(),
                torch::nn::Conv2d(torch::nn::Conv2dOptions(out, out, {o.temporal_kernel, 1})
                                      .padding({(o.temporal_kernel - 1) / 2, 0})),
                torch::nn::BatchNorm2d(out), torch::nn::Dropout(o.dropout)))) {
    if (residual && in != out) {
      shortcut = register_module(
          "shortcut", torch::nn::Sequential(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1)),
                                            torch::nn::BatchNorm2d(out)));
    }
    has_residual = residual;
  }

  // x [B, C, T', N], A [B, K, N, N] (already weighted) -> [B, C', T', N]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& A) {
    const int64_t B = x.size(0), T = x.size(2), N = x.size(3);
    auto y = spatial(x).view({B, hops, out_channels, T, N});  // [B, K, C', T', N]
    y = torch::einsum("bkctv,bkvw->bctw", {y, A});            // [B, C', T', N]
    y = temporal->forward(y);
    if (has_residual) y = y + (shortcut ? shortcut->forward(x) : x);
    return torch::relu(y);
  }

  int64_t hops, out_channels;
  bool has_residual = false;
  torch::nn::Conv2d spatial;
  torch::nn::Sequential temporal;
  torch::nn::Sequential shortcut{nullptr};
};
TORCH_MODULE(GraphConvBlock);

}  // namespace

// Input BatchNorm, the graph-convolution blocks with learned edge
// importance (one [K, N, N] weight per block, multiplying the operators),
// then per agent a GRU encoder and an autoregressive GRU decoder of the
// per-step displacement.
struct GripImpl : torch::nn::Module {
  explicit GripImpl(const GripOptions& o)
      : input_norm(register_module("input_norm", torch::nn::BatchNorm2d(kFeatures))),
        encoder(register_module("encoder", torch::nn::GRU(gru_options(o.channels.back(), o)))),
        decoder(register_module("decoder", torch::nn::GRU(gru_options(2, o)))),
        drop(register_module("drop", torch::nn::Dropout(o.dropout))),
        head(register_module("head", torch::nn::Linear(o.hidden, 2))) {
    int64_t in = kFeatures;
    for (std::size_t i = 0; i < o.channels.size(); ++i) {
      blocks.push_back(
          register_module(fmt::format("block{}", i), GraphConvBlock(in, o.channels[i], o, i > 0)));
      importance.push_back(register_parameter(fmt::format("importance{}", i),
                                              torch::ones({o.hops, o.slots, o.slots})));
      in = o.channels[i];
    }
  }

  static torch::nn::GRUOptions gru_options(int64_t in, const GripOptions& o) {
    return torch::nn::GRUOptions(in, o.hidden)
        .num_layers(o.layers)
        .batch_first(true)
        .dropout(o.layers > 1 ? o.dropout : 0.0);
  }

  // features [B, N, T', 5], A [B, K, N, N], first step [B N, 2] -> steps [B N, S, 2]
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& A,
                        const torch::Tensor& first_step, int64_t steps) {
    const int64_t B = features.size(0), N = features.size(1), T = features.size(2);
    auto x = input_norm(features.permute({0, 3, 2, 1}));  // [B, 5, T', N]
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      x = blocks[i]->forward(x, A * importance[i]);  // [B, C, T', N]
    }
    auto sequence = x.permute({0, 3, 2, 1}).reshape({B * N, T, x.size(1)});  // [B N, T', C]
    auto hidden = std::get<1>(encoder(sequence));  // [layers, B N, hidden]
    // Each step predicts the change of the displacement (GRIP++'s residual
    // decoder) and feeds its own output to the next step.
    auto step = first_step.unsqueeze(1);  // [B N, 1, 2]
    std::vector<torch::Tensor> out;
    out.reserve(static_cast<std::size_t>(steps));
    for (int64_t s = 0; s < steps; ++s) {
      auto decoded = decoder(step, hidden);
      hidden = std::get<1>(decoded);
      step = step + head(drop(std::get<0>(decoded)));  // [B N, 1, 2]
      out.push_back(step);
    }
    return torch::cat(out, 1);  // [B N, S, 2]
  }

  torch::nn::BatchNorm2d input_norm;
  std::vector<GraphConvBlock> blocks;
  std::vector<torch::Tensor> importance;
  torch::nn::GRU encoder, decoder;
  torch::nn::Dropout drop;
  torch::nn::Linear head;
};

Schema GripModel::schema() {
  return Schema()
      .integers("channels", {64, 64, 64}, 1, 4096,
                "non-empty, each >= 1: output width of each graph-convolution block")
      .integer("temporal_kernel", 5, 1, 101, "odd: temporal convolution length")
      .integer("max_hop", 2, 0, 16, "hop operators 0..max_hop")
      .positive("neighbor_distance", 25.0, "m, vehicles closer than this are linked")
      .non_negative("dropout", 0.5,
                    "below 1: in the blocks, between GRU layers and before the output; training "
                    "only")
      .integer("hidden", 60, 1, 4096, "GRU width (encoder and decoder)")
      .integer("layers", 2, 1, 32, "stacked GRU layers")
      .choice("loss_agents", {"all", "target"}, "all",
              "\"all\": every agent in the window; \"target\": slot 0 only")
      .integer("frame_stride", 2, 1, 100, "data frames per network step")
      .positive("position_scale", 10.0, "metres per network unit")
      .extend(zoo::nn::future_anchor_schema());
}

GripModel::GripModel(const Config& config, const WindowSpec& window) {
  const Options in(config, schema());
  GripOptions o;
  o.channels = in.integers("channels");
  if (o.channels.empty()) config.fail("channels", "expected a non-empty list of integers >= 1");
  for (int64_t c : o.channels) {
    if (c < 1) config.fail("channels", fmt::format("expected integers >= 1, got {}", c));
  }
  o.temporal_kernel = in.integer("temporal_kernel");
  if (o.temporal_kernel % 2 == 0) {
    config.fail("temporal_kernel", fmt::format("expected an odd integer (same length out), got {}",
                                               o.temporal_kernel));
  }
  max_hop_ = in.integer("max_hop");
  o.hops = max_hop_ + 1;
  o.slots = window.slots;
  neighbor_distance_ = in.number("neighbor_distance");
  o.dropout = in.number("dropout");
  if (!(o.dropout < 1.0))
    config.fail("dropout", fmt::format("expected a number in [0, 1), got {}", o.dropout));
  o.hidden = in.integer("hidden");
  o.layers = in.integer("layers");
  all_agents_ = in.choice("loss_agents") == "all";
  position_scale_ = in.number("position_scale");
  anchor_ = zoo::nn::future_anchor_from_config(config);
  stride_.stride = in.integer("frame_stride");
  net_ = std::make_shared<GripImpl>(o);
}

GripModel::~GripModel() = default;

std::shared_ptr<torch::nn::Module> GripModel::module() {
  return net_;
}

at::Tensor GripModel::hop_operators(const Batch& batch, double distance, int64_t max_hop) {
  const LastObserved lo = last_observed(batch);
  const int64_t N = lo.position.size(1);
  auto valid = (batch.agent_mask & lo.seen).to(torch::kFloat);  // [B, N]
  auto pair = valid.unsqueeze(2) * valid.unsqueeze(1);          // [B, N, N]
  auto eye = torch::eye(N, pair.options()).unsqueeze(0);
  auto near = (torch::cdist(lo.position, lo.position) < distance).to(torch::kFloat);
  auto link = near * pair * (1.0 - eye);  // [B, N, N] one hop, no self loops
  // reach[k]: within k hops; exactly k hops = reach[k] - reach[k - 1].
  std::vector<torch::Tensor> reach{eye * pair};
  for (int64_t k = 1; k <= max_hop; ++k) {
    reach.push_back(((reach.back() + torch::bmm(reach.back(), link)) > 0).to(torch::kFloat));
  }
  auto all = reach.back();  // [B, N, N]
  auto d = all.sum(-1);     // [B, N]
  auto d_inv = torch::where(d > 0, d.rsqrt(), torch::zeros_like(d));
  auto normalised = d_inv.unsqueeze(2) * all * d_inv.unsqueeze(1);  // D^-1/2 A D^-1/2
  std::vector<torch::Tensor> hops{normalised * reach[0]};
  for (int64_t k = 1; k <= max_hop; ++k)
    hops.push_back(normalised * (reach[k] - reach[k - 1]));
  return torch::stack(hops, 1);  // [B, K + 1, N, N]
}

// Inputs per slot and strided history frame: the step displacement from
// the previous strided frame (0 where either is unobserved), the position
// relative to the target at t, both over position_scale, and the flag.
at::Tensor GripModel::forward(const Batch& batch) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1), F = batch.future_frames();
  auto frames = stride_.history_frames(batch.history_frames(), batch.history.device());
  auto xy = batch.history.index_select(2, frames).slice(-1, 0, 2) / position_scale_;  // [B,N,T',2]
  auto seen = batch.history_mask.index_select(2, frames).unsqueeze(-1).to(xy.scalar_type());
  auto both = seen.slice(2, 1) * seen.slice(2, 0, -1);  // [B, N, T'-1, 1]
  auto step = torch::cat(
      {torch::zeros_like(xy.slice(2, 0, 1)), (xy.slice(2, 1) - xy.slice(2, 0, -1)) * both},
      2);                                                       // [B, N, T', 2]
  auto features = torch::cat({step, xy * seen, seen}, -1);      // [B, N, T', 5]
  auto A = hop_operators(batch, neighbor_distance_, max_hop_);  // [B, K, N, N]
  auto anchor = zoo::nn::future_anchor(batch, anchor_);         // [B, N, F, 2]
  // The residual decoder starts from the last observed step; on the
  // constant-velocity anchor, from that step minus the anchor's own first
  // step (so a vehicle keeping its speed starts at 0, not at twice it).
  auto first = step.select(2, -1);  // [B, N, 2]
  if (anchor_ == zoo::nn::FutureAnchor::kConstantVelocity) {
    auto last = last_observed(batch).position;  // [B, N, 2]
    first = first - (anchor.select(2, stride_.stride - 1) - last) / position_scale_;
  }
  auto steps = net_->forward(features, A, first.reshape({B * N, 2}),
                             stride_.future_steps(F));                     // [B N, S, 2]
  auto relative = stride_.upsample(steps.cumsum(1), F) * position_scale_;  // [B N, F, 2]
  return anchor + relative.view({B, N, F, 2});
}

Prediction GripModel::predict(const Batch& batch, const PredictOptions&) {
  c10::InferenceMode inference;  // no autograd bookkeeping: fewer costs per op
  zoo::nn::EvalScope eval(*net_);
  auto keep = (batch.agent_mask & last_observed(batch).seen).to(batch.history.scalar_type());
  Prediction p;
  p.point = forward(batch) * keep.unsqueeze(-1).unsqueeze(-1);  // [B, N, F, 2]
  return p;
}

// Squared distance (m^2) over the observed future frames of the covered
// agents (every observed agent, or the target only).
LossTerms GripModel::loss(const Batch& batch) {
  const int64_t N = batch.history.size(1);
  auto covered = batch.agent_mask & last_observed(batch).seen;  // [B, N]
  if (!all_agents_) covered = covered & (torch::arange(N, batch.maneuver.options()) == 0);
  auto mask = batch.future_mask & covered.unsqueeze(-1);        // [B, N, F]
  auto error = (forward(batch) - batch.future).pow(2).sum(-1);  // [B, N, F]
  auto count = mask.sum().clamp_min(1).to(error.scalar_type());
  auto mse = torch::where(mask, error, torch::zeros({}, error.options())).sum() / count;
  return {{"total", mse}, {"mse", mse}};
}

ZOO_REGISTER(models, GripModel, "grip",
             "GRIP: graph convolution over the window's agents, GRU seq2seq for every agent");

}  // namespace zoo::baselines
