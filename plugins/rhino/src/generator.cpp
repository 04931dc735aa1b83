// The posterior distribution learner and the two-stage residual motion
// generator (paper §3.3).
#include "components.h"
#include "nets.h"

namespace zoo::rhino {

namespace {
torch::nn::Sequential mlp(int64_t in, int64_t width, int64_t layers) {
  torch::nn::Sequential s;
  for (int64_t i = 0; i < layers; ++i) {
    s->push_back(torch::nn::Linear(i == 0 ? in : width, width));
    s->push_back(torch::nn::ReLU());
  }
  return s;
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
  auto h = post->forward(torch::cat({v_f, v_t}, -1));  // [A, w]
  return {mu(h), logvar(h).clamp(-10.0, 10.0)};        // [A, Z] each
}

PosteriorDistributionLearnerImpl::Gaussian PosteriorDistributionLearnerImpl::prior(
    const torch::Tensor& v_t) {
  auto h = pri->forward(v_t);
  return {prior_mu(h), prior_logvar(h).clamp(-10.0, 10.0)};
}

ResidualStageImpl::ResidualStageImpl(int64_t code, int64_t past_features,
                                     const GeneratorOptions& options)
    : o(options) {
  const int64_t H = o.hidden;
  gru = register_module("gru",
                        torch::nn::GRU(torch::nn::GRUOptions(past_features, H).batch_first(true)));
  code_in = register_module("code_in", torch::nn::Linear(code, 2 * H));
  past_in =
      register_module("past_in", torch::nn::Linear(torch::nn::LinearOptions(H, 2 * H).bias(false)));
  future_out = register_module("future_out", torch::nn::Linear(H, 2 * o.future_frames));
  past_out = register_module("past_out", torch::nn::Linear(H, 2 * o.history_frames));
}

torch::Tensor ResidualStageImpl::encode(const torch::Tensor& past) {
  return std::get<1>(gru(past))[-1];  // [R, H]
}

std::pair<torch::Tensor, torch::Tensor> ResidualStageImpl::heads(const torch::Tensor& code,
                                                                 const torch::Tensor& encoding) {
  const int64_t A = code.size(0), K = code.size(1), H = o.hidden;
  auto hidden = torch::relu(code_in(code) + past_in(encoding));  // [A, K, 2H]
  auto future = future_out(hidden.narrow(-1, 0, H)).view({A, K, o.future_frames, 2});
  auto past = past_out(hidden.narrow(-1, H, H)).view({A, K, o.history_frames, 2});
  return {future, past};
}

MotionGeneratorImpl::MotionGeneratorImpl(int64_t code, const GeneratorOptions& o) {
  first = register_module("first", ResidualStage(code, 3, o));
  second = register_module("second", ResidualStage(code, 3, o));
}

MotionGeneratorImpl::Output MotionGeneratorImpl::forward(const torch::Tensor& code,
                                                         const torch::Tensor& past) {
  const int64_t A = code.size(0), K = code.size(1), T = past.size(1);
  // Stage 1 encodes the observed past: the same for every sample, so once per agent.
  auto [f1, p1] = first->heads(code, first->encode(past).unsqueeze(1));  // [A, K, F|T, 2]
  // Stage 2 encodes what stage 1 did not reconstruct, per sample.
  auto observed = past.narrow(-1, 2, 1).unsqueeze(1).expand({A, K, T, 1});  // [A, K, T, 1]
  auto residual = (past.narrow(-1, 0, 2).unsqueeze(1) - p1) * observed;     // [A, K, T, 2]
  auto encoding =
      second->encode(torch::cat({residual, observed}, -1).view({A * K, T, 3})).view({A, K, -1});
  auto [f2, p2] = second->heads(code, encoding);
  return {f1 + f2, p1 + p2};  // eq. Y^ = Y^_1 + Y^_2, X^ = X^_1 + X^_2
}

}  // namespace zoo::rhino
