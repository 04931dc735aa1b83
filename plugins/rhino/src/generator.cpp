// The posterior distribution learner and the two-stage residual motion
// generator (paper §3.3).
#include <zoo/nn/linear.h>

#include "components.h"
#include "nets.h"

namespace zoo::rhino {

namespace {
// x through the layers of `mlp` (their parameters and names as torch's
// Sequential keeps them), its Linear layers' products on zoo::nn::linear.
torch::Tensor run_mlp(torch::nn::Sequential& mlp, torch::Tensor x) {
  for (auto& layer : *mlp) {
    if (auto* l = layer.ptr()->as<torch::nn::Linear>())
      x = zoo::nn::linear(*l, x);
    else
      x = layer.forward(x);
  }
  return x;
}
torch::nn::Sequential mlp(int64_t in, int64_t width, int64_t layers) {
  torch::nn::Sequential s;
  for (int64_t i = 0; i < layers; ++i) {
    s->push_back(torch::nn::Linear(i == 0 ? in : width, width));
    s->push_back(torch::nn::ReLU());
  }
  return s;
}
// B[f, i-1] = C(d, i) s^i (1 - s)^(d - i), s = (f + 1) / F, i = 1..d: a
// Bezier curve whose control point 0 is the anchor (0), so the future starts
// where the agent is and bends smoothly (no frame-to-frame zig-zag).
torch::Tensor bernstein_basis(int64_t F, int64_t d) {
  auto s = torch::arange(1, F + 1, torch::kDouble).unsqueeze(1) / static_cast<double>(F);  // [F, 1]
  auto i = torch::arange(1, d + 1, torch::kDouble).unsqueeze(0);                           // [1, d]
  auto log_choose = std::lgamma(static_cast<double>(d) + 1) - torch::lgamma(i + 1) -
                    torch::lgamma(static_cast<double>(d) - i + 1);
  auto b =
      (log_choose + i * s.log() + (static_cast<double>(d) - i) * torch::log1p(-s + 1e-12)).exp();
  return b.to(torch::kFloat);  // [F, d]
}
}  // namespace

PosteriorDistributionLearnerImpl::PosteriorDistributionLearnerImpl(int64_t future_in,
                                                                   int64_t history_in,
                                                                   const GeneratorOptions& o) {
  const int64_t w = o.latent_width, z = o.latent_dim;
  post = register_module("post", mlp(future_in + history_in, w, o.latent_layers));
  mu = register_module("mu", torch::nn::Linear(w, z));
  logvar = register_module("logvar", torch::nn::Linear(w, z));
  if (o.from_prior) {
    pri = register_module("prior", mlp(history_in, w, o.latent_layers));
    prior_mu = register_module("prior_mu", torch::nn::Linear(w, z));
    prior_logvar = register_module("prior_logvar", torch::nn::Linear(w, z));
  }
}

// eq. posterior: mu = F_mu([V_F, V_T]), log sigma^2 = F_sigma([V_F, V_T])
PosteriorDistributionLearnerImpl::Gaussian PosteriorDistributionLearnerImpl::posterior(
    const torch::Tensor& v_f, const torch::Tensor& v_t) {
  auto h = run_mlp(post, torch::cat({v_f, v_t}, -1));                                // [A, w]
  return {zoo::nn::linear(*mu, h), zoo::nn::linear(*logvar, h).clamp(-10.0, 10.0)};  // [A, Z] each
}

PosteriorDistributionLearnerImpl::Gaussian PosteriorDistributionLearnerImpl::prior(
    const torch::Tensor& v_t) {
  auto h = run_mlp(pri, v_t);
  return {zoo::nn::linear(*prior_mu, h), zoo::nn::linear(*prior_logvar, h).clamp(-10.0, 10.0)};
}

ResidualStageImpl::ResidualStageImpl(int64_t sample_width, int64_t agent_width,
                                     int64_t past_features, const GeneratorOptions& options)
    : o(options) {
  const int64_t H = o.hidden;
  gru = register_module("gru",
                        torch::nn::GRU(torch::nn::GRUOptions(past_features, H).batch_first(true)));
  if (sample_width > 0)
    sample_in = register_module(
        "sample_in", torch::nn::Linear(torch::nn::LinearOptions(sample_width, 2 * H).bias(false)));
  agent_in = register_module("agent_in", torch::nn::Linear(agent_width, 2 * H));
  past_in =
      register_module("past_in", torch::nn::Linear(torch::nn::LinearOptions(H, 2 * H).bias(false)));
  const int64_t outputs = o.curve_degree > 0 ? o.curve_degree : o.future_frames;
  future_out = register_module("future_out", torch::nn::Linear(H, 2 * outputs));
  if (o.curve_degree > 0)
    curve = register_buffer("curve", bernstein_basis(o.future_frames, o.curve_degree));
  past_out = register_module("past_out", torch::nn::Linear(H, 2 * o.history_frames));
}

torch::Tensor ResidualStageImpl::encode(const torch::Tensor& past) {
  return zoo::nn::gru_last_hidden(*gru, past);  // [R, H]
}

std::pair<torch::Tensor, torch::Tensor> ResidualStageImpl::heads(const Code& code,
                                                                 const torch::Tensor& encoding,
                                                                 int64_t K) {
  const int64_t A = code.agent.size(0), H = o.hidden;
  auto pre = zoo::nn::linear(*agent_in, code.agent).unsqueeze(1) +
             zoo::nn::linear(*past_in, encoding);  // [A, 1 or K, 2H]
  if (code.sample.defined()) pre = pre + zoo::nn::linear(*sample_in, code.sample);  // [A, K, 2H]
  auto hidden = torch::relu(pre);
  const int64_t rows = hidden.size(1);  // 1: the same for every sample, computed once
  torch::Tensor future;                 // [A, rows, 2 F]
  if (o.curve_degree > 0) {
    // The curve at every frame of the control points P = W h + b [d, 2]:
    // B P = (B W) h + B b, one layer of the folded weight [2 F, H] (one
    // product of inner width H instead of two, the second of width d).
    const int64_t d = o.curve_degree;
    auto w = torch::einsum("fi,ich->fch", {curve, future_out->weight.view({d, 2, H})});
    auto b = torch::mm(curve, future_out->bias.view({d, 2}));  // [F, 2]
    future = zoo::nn::linear(hidden.narrow(-1, 0, H), w.reshape({-1, H}), b.reshape({-1}));
  } else {
    future = zoo::nn::linear(*future_out, hidden.narrow(-1, 0, H));
  }
  future = future.view({A, rows, o.future_frames, 2});
  auto past =
      zoo::nn::linear(*past_out, hidden.narrow(-1, H, H)).view({A, rows, o.history_frames, 2});
  return {future.expand({A, K, o.future_frames, 2}), past.expand({A, K, o.history_frames, 2})};
}

MotionGeneratorImpl::MotionGeneratorImpl(int64_t sample_width, int64_t agent_width,
                                         const GeneratorOptions& o) {
  first = register_module("first", ResidualStage(sample_width, agent_width, 3, o));
  second = register_module("second", ResidualStage(sample_width, agent_width, 3, o));
}

MotionGeneratorImpl::Output MotionGeneratorImpl::forward(const Code& code,
                                                         const torch::Tensor& past, int64_t K) {
  const int64_t A = code.agent.size(0), T = past.size(1);
  // Without a per-sample code every sample is the same: generate one, expand.
  const int64_t k = code.sample.defined() ? K : 1;
  // Stage 1 encodes the observed past: the same for every sample, so once per agent.
  auto [f1, p1] = first->heads(code, first->encode(past).unsqueeze(1), k);  // [A, k, F|T, 2]
  // Stage 2 encodes, per sample, what stage 1 did not reconstruct.
  auto observed = past.narrow(-1, 2, 1).unsqueeze(1).expand({A, k, T, 1});  // [A, k, T, 1]
  auto residual = (past.narrow(-1, 0, 2).unsqueeze(1) - p1) * observed;     // [A, k, T, 2]
  auto encoding =
      second->encode(torch::cat({residual, observed}, -1).view({A * k, T, 3})).view({A, k, -1});
  auto [f2, p2] = second->heads(code, encoding, k);
  // eq. Y^ = Y^_1 + Y^_2, X^ = X^_1 + X^_2
  return {(f1 + f2).expand({A, K, f1.size(2), 2}), (p1 + p2).expand({A, K, T, 2})};
}

}  // namespace zoo::rhino
