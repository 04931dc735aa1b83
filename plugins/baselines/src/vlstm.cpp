#include "vlstm.h"

#include <cmath>
#include <tuple>

#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/loss_weight.h>
#include <zoo/nn/eval_scope.h>
#include <zoo/nn/gaussian.h>
#include <zoo/registry.h>
#include <zoo/select.h>

namespace zoo::baselines {

namespace {

constexpr int64_t kFeatures = 5;  // x, y, vx, vy (relative, scaled) and the observed flag

struct VanillaLstmOptions {
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t decoder_hidden = 128;
  int64_t layers = 1;
  double dropout = 0.0;
  int64_t outputs = 2;  // per future step: dx, dy (+ log sigma_x, log sigma_y, rho)
};

torch::nn::LSTMOptions lstm_options(int64_t in, int64_t hidden, const VanillaLstmOptions& o) {
  // LSTM's own dropout acts between stacked layers only; one layer takes none.
  return torch::nn::LSTMOptions(in, hidden)
      .num_layers(o.layers)
      .batch_first(true)
      .dropout(o.layers > 1 ? o.dropout : 0.0);
}

}  // namespace

// Embedding (linear + leaky ReLU) -> LSTM encoder -> its last hidden state,
// fed to the LSTM decoder at each of the F future steps -> linear head.
struct VanillaLstmImpl : torch::nn::Module {
  explicit VanillaLstmImpl(const VanillaLstmOptions& o)
      : embed(register_module("embed", torch::nn::Linear(kFeatures, o.embedding))),
        drop(register_module("drop", torch::nn::Dropout(o.dropout))),
        encoder(register_module("encoder",
                                torch::nn::LSTM(lstm_options(o.embedding, o.encoder_hidden, o)))),
        decoder(register_module(
            "decoder", torch::nn::LSTM(lstm_options(o.encoder_hidden, o.decoder_hidden, o)))),
        head(register_module("head", torch::nn::Linear(o.decoder_hidden, o.outputs))) {}

  // features [S, T, 5] -> per-step outputs [S, F, outputs]
  torch::Tensor forward(const torch::Tensor& features, int64_t future_frames) {
    const int64_t S = features.size(0);
    auto e = drop(torch::leaky_relu(embed(features), 0.1));  // [S, T, E]
    auto encoded = std::get<0>(std::get<1>(encoder(e)));     // h_n [layers, S, He]
    auto context = drop(encoded[-1]);                        // [S, He]
    auto repeated = context.unsqueeze(1).expand({S, future_frames, context.size(-1)}).contiguous();
    auto decoded = std::get<0>(decoder(repeated));  // [S, F, Hd]
    return head(decoded);                           // [S, F, outputs]
  }

  torch::nn::Linear embed;
  torch::nn::Dropout drop;
  torch::nn::LSTM encoder, decoder;
  torch::nn::Linear head;
};
TORCH_MODULE(VanillaLstm);

Schema VanillaLstmModel::schema() {
  return Schema()
      .integer("embedding", 32, 1, 4096, "input embedding width")
      .integer("encoder_hidden", 64, 1, 4096, "encoder LSTM hidden size")
      .integer("decoder_hidden", 128, 1, 4096, "decoder LSTM hidden size")
      .integer("layers", 1, 1, 32, "stacked layers in each LSTM")
      .non_negative("dropout", 0.0,
                    "below 1: on the embedding and the encoding, and between stacked LSTM layers; "
                    "training mode only")
      .choice("output", {"mse", "gaussian"}, "mse",
              "\"mse\" (point, MSE loss) or \"gaussian\" (bivariate Gaussian per step, NLL loss, "
              "M = 1)")
      .choice("loss_agents", {"target", "all"}, "target",
              "\"target\": slot 0 only; \"all\": every agent in the window")
      .positive("position_scale", 10.0,
                "metres per network unit (relative inputs, displacements, sigmas)")
      .extend(zoo::nn::future_anchor_schema())
      .positive("velocity_scale", 10.0, "m/s per network unit");
}

VanillaLstmModel::VanillaLstmModel(const Config& config) {
  const Options in(config, schema());
  VanillaLstmOptions o;
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.decoder_hidden = in.integer("decoder_hidden");
  o.layers = in.integer("layers");
  o.dropout = in.number("dropout");
  if (!(o.dropout < 1.0))
    config.fail("dropout", fmt::format("expected a number in [0, 1), got {}", o.dropout));
  gaussian_ = in.choice("output") == "gaussian";
  all_agents_ = in.choice("loss_agents") == "all";
  position_scale_ = in.number("position_scale");
  anchor_ = zoo::nn::future_anchor_from_config(config);
  velocity_scale_ = in.number("velocity_scale");
  o.outputs = gaussian_ ? 5 : 2;
  net_ = VanillaLstm(o).ptr();
}

VanillaLstmModel::~VanillaLstmModel() = default;

std::shared_ptr<torch::nn::Module> VanillaLstmModel::module() {
  return net_;
}

// Inputs per agent and frame: (x, y) minus the agent's last observed
// position, over position_scale; (vx, vy) over velocity_scale; frames not
// observed are zeros; a fifth channel is 1 where observed. Every selected
// agent's sequence runs through the network in one batch of S rows, each
// row independent of the others.
VanillaLstmModel::Rollout VanillaLstmModel::forward(const Batch& batch, const at::Tensor& rows) {
  const auto& h = batch.history;  // [B, N, T, 4]
  const int64_t B = h.size(0), N = h.size(1), T = h.size(2), F = batch.future_frames();
  const LastObserved lo = last_observed(batch);
  auto observed = batch.history_mask.unsqueeze(-1).to(h.scalar_type());              // [B, N, T, 1]
  auto relative = (h.slice(-1, 0, 2) - lo.position.unsqueeze(2)) / position_scale_;  // [B, N, T, 2]
  auto velocity = h.slice(-1, 2, 4) / velocity_scale_;                               // [B, N, T, 2]
  auto features = torch::cat({torch::cat({relative, velocity}, -1) * observed, observed},
                             -1);  // [B, N, T, 5]

  Rollout out;
  out.seen = lo.seen;
  out.index = rows.flatten().nonzero().squeeze(-1);  // [S]
  if (out.index.numel() == 0) return out;
  auto selected = features.reshape({B * N, T, kFeatures}).index_select(0, out.index);  // [S, T, 5]
  auto raw = net_->forward(selected, F);  // [S, F, outputs]
  auto start =
      zoo::nn::future_anchor(batch, anchor_).reshape({B * N, F, 2}).index_select(0, out.index);
  // Per-step displacements, summed, on the anchor: the position after f + 1 steps.
  out.mean = start + (raw.slice(-1, 0, 2) * position_scale_).cumsum(1);  // [S, F, 2]
  if (gaussian_) {
    out.sigma = raw.slice(-1, 2, 4).clamp(-10.0, 10.0).exp() * position_scale_;  // [S, F, 2]
    out.rho = 0.999 * torch::tanh(raw.select(-1, 4));                            // [S, F]
  }
  return out;
}

Prediction VanillaLstmModel::predict(const Batch& batch, const PredictOptions& options) {
  torch::NoGradGuard no_grad;
  zoo::nn::EvalScope eval(*net_);
  const int64_t B = batch.batch_size(), N = batch.history.size(1);
  // Every slot runs (with target_only, slot 0 of every window), so that the
  // rows (and the floating-point results of each) do not depend on which
  // other slots hold agents; the slots without an observed agent are zeroed
  // after.
  auto rows = torch::ones_like(batch.agent_mask);  // [B, N]
  if (options.target_only) rows = rows & (torch::arange(N, batch.maneuver.options()) == 0);
  Rollout r = forward(batch, rows);
  auto keep = (batch.agent_mask & r.seen).to(batch.history.scalar_type());  // [B, N]
  Prediction p;
  p.point = scatter_rows(r.mean, r.index, B, N) * keep.view({B, N, 1, 1});  // [B, N, F, 2]
  if (gaussian_) {
    p.modes = p.point.unsqueeze(2);                                   // [B, N, 1, F, 2]
    p.mode_prob = keep.unsqueeze(-1);                                 // [B, N, 1]
    auto g = torch::cat({r.mean, r.sigma, r.rho.unsqueeze(-1)}, -1);  // [S, F, 5]
    p.gaussian = scatter_rows(g, r.index, B, N).unsqueeze(2) *
                 keep.view({B, N, 1, 1, 1});  // [B, N, 1, F, 5]
  }
  return p;
}

// Mean over the selected agents' observed future frames. "mse" is the
// squared distance in m^2; "nll" the bivariate Gaussian negative log
// likelihood in position_scale units (gaussian output only).
LossTerms VanillaLstmModel::loss(const Batch& batch) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1), F = batch.future_frames();
  // The agents the loss covers: only those, observed at least once, run.
  auto rows = batch.agent_mask & last_observed(batch).seen;  // [B, N]
  if (!all_agents_) rows = rows & (torch::arange(N, rows.options().dtype(torch::kLong)) == 0);
  Rollout r = forward(batch, rows);
  if (r.index.numel() == 0) {
    auto zero = net_->head->bias.sum() * 0.0;  // keeps the graph: backward() still works
    LossTerms none{{"total", zero}, {"mse", zero}, {kLossWeightTerm, zero.detach()}};
    if (gaussian_) none["nll"] = zero;
    return none;
  }
  auto future = batch.future.reshape({B * N, F, 2}).index_select(0, r.index);  // [S, F, 2]
  auto mask = batch.future_mask.reshape({B * N, F}).index_select(0, r.index);  // [S, F]
  auto count = mask.sum().clamp_min(1).to(future.scalar_type());
  auto zeros = torch::zeros({}, future.options());
  auto error = future - r.mean;  // [S, F, 2]
  auto mse = torch::where(mask, error.pow(2).sum(-1), zeros).sum() / count;
  const auto weight = count.detach();  // a mean over frames, not windows (loss_weight.h)
  if (!gaussian_) return {{"total", mse}, {"mse", mse}, {kLossWeightTerm, weight}};

  auto nll = zoo::nn::bivariate_nll(error / position_scale_, r.sigma / position_scale_,
                                    r.rho);  // [S, F]
  auto mean_nll = torch::where(mask, nll, zeros).sum() / count;
  return {{"total", mean_nll}, {"nll", mean_nll}, {"mse", mse.detach()}, {kLossWeightTerm, weight}};
}

ZOO_REGISTER(models, VanillaLstmModel, "vlstm",
             "V-LSTM: LSTM encoder-decoder over each agent's own history (no interaction)");

}  // namespace zoo::baselines
