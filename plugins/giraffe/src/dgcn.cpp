// The DGCN interaction encoder: a GRU over each agent's history, then two
// diffusion-convolution branches (observed graph -> H~_T, predicted future
// graph -> H~_F), concatenated into H~.
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/nn/linear.h>
#include <zoo/registry.h>

#include "components.h"
#include "nets.h"

namespace zoo::giraffe {

namespace {
constexpr int64_t kFeatures = 7;  // rel x, y; vx, vy; observed; x, y in the window frame
}

DiffusionConvImpl::DiffusionConvImpl(int64_t in, int64_t out, int64_t order_, bool chebyshev_)
    : order(order_), chebyshev(chebyshev_) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(in * 2 * (order + 1)));
  for (int64_t k = 0; k <= order; ++k) {
    w_forward.push_back(register_parameter(fmt::format("forward_{}", k),
                                           torch::empty({in, out}).uniform_(-bound, bound)));
    w_backward.push_back(register_parameter(fmt::format("backward_{}", k),
                                            torch::empty({in, out}).uniform_(-bound, bound)));
  }
  bias = register_parameter("bias", torch::zeros({out}));
}

// eq. DGCN: Z = sum_k T_k(P_f) X W_f,k + T_k(P_b) X W_b,k + b
torch::Tensor DiffusionConvImpl::forward(const torch::Tensor& x, const torch::Tensor& p_forward,
                                         const torch::Tensor& p_backward) {
  auto terms = diffusion_terms(x, p_forward, order, chebyshev);  // K + 1 x [B, V, C_in]
  auto tb = diffusion_terms(x, p_backward, order, chebyshev);    // K + 1 x [B, V, C_in]
  terms.insert(terms.end(), tb.begin(), tb.end());
  std::vector<torch::Tensor> weights(w_forward.begin(), w_forward.end());
  weights.insert(weights.end(), w_backward.begin(), w_backward.end());
  // The 2 (K + 1) products as one: [T_0 X, ..., T_K X (forward), the same
  // backward] [B, V, 2 (K + 1) C_in] x the weights stacked [2 (K + 1) C_in, C_out].
  return torch::addmm(bias, torch::cat(terms, -1).flatten(0, 1), torch::cat(weights, 0))
      .view({x.size(0), x.size(1), bias.size(0)});  // [B, V, C_out]
}

DgcnEncoderNetImpl::DgcnEncoderNetImpl(const GiraffeOptions& options) : o(options) {
  embed = register_module("embed", torch::nn::Linear(kFeatures, o.embedding));
  gru = register_module(
      "gru", torch::nn::GRU(torch::nn::GRUOptions(o.embedding, o.hidden).batch_first(true)));
  pair1 = register_module("pair1", torch::nn::Linear(2 * o.hidden, o.hidden));
  pair2 = register_module("pair2", torch::nn::Linear(o.hidden, 1));
  history_conv =
      register_module("history_conv", DiffusionConv(o.hidden, o.hidden, o.order, o.chebyshev));
  future_conv =
      register_module("future_conv", DiffusionConv(o.hidden, o.hidden, o.order, o.chebyshev));
}

Encoding DgcnEncoderNetImpl::forward(const Batch& batch, const torch::Tensor& adjacency) {
  const auto& h = batch.history;  // [B, N, T, 4]
  const int64_t B = h.size(0), N = h.size(1), T = h.size(2);
  auto [last, seen] = last_positions(batch);                             // [B, N, 2], [B, N]
  auto present = (batch.agent_mask & seen).to(h.scalar_type());          // [B, N]
  auto observed = batch.history_mask.unsqueeze(-1).to(h.scalar_type());  // [B, N, T, 1]
  auto xy = h.slice(-1, 0, 2) / o.position_scale;                        // [B, N, T, 2]
  auto relative = xy - last.unsqueeze(2) / o.position_scale;             // [B, N, T, 2]
  auto velocity = h.slice(-1, 2, 4) / o.velocity_scale;                  // [B, N, T, 2]
  auto features =
      torch::cat({torch::cat({relative, velocity}, -1) * observed, observed, xy * observed},
                 -1);  // [B, N, T, 7]

  // History encoding: every slot runs, absent ones are zeroed after.
  auto e = torch::leaky_relu(embed(features.view({B * N, T, kFeatures})), 0.1);  // [BN, T, E]
  auto h_last = zoo::nn::gru_last_hidden(*gru, e).view({B, N, o.hidden}) *
                present.unsqueeze(-1);  // [B, N, H] H_T, the history branch input

  // eq. H~_T: diffusion over the observed agent graph.
  auto [pf, pb] = transition_matrices(adjacency);
  auto h_t = torch::relu(history_conv(h_last, pf, pb));  // [B, N, H]

  // Future branch: A^F_ij = sigmoid(MLP([H_i; H_j])) among present agents.
  auto hi = h_last.unsqueeze(2).expand({B, N, N, o.hidden});
  auto hj = h_last.unsqueeze(1).expand({B, N, N, o.hidden});
  auto logits =
      pair2(zoo::nn::linear(*pair1, torch::cat({hi, hj}, -1)).relu_()).squeeze(-1);  // [B, N, N]
  auto eye = torch::eye(N, h.options()).unsqueeze(0);
  auto pair = present.unsqueeze(2) * present.unsqueeze(1) * (1.0 - eye);  // [B, N, N]
  auto a_f = torch::sigmoid(logits) * pair;                               // [B, N, N]
  // eq. H~_F: diffusion over the predicted future graph.
  auto [ff, fb] = transition_matrices(a_f);
  auto h_f = torch::relu(future_conv(h_last, ff, fb));  // [B, N, H]

  // eq. H~ = [H~_T ; H~_F], absent slots zero.
  return {torch::cat({h_t, h_f}, -1) * present.unsqueeze(-1), a_f};  // [B, N, 2H], [B, N, N]
}

// ---- components ----

DiffusionConvEncoder::DiffusionConvEncoder(const Config& config) {
  const GiraffeOptions o = parse_options(config, DiffusionConvEncoder::schema());
  const Options keys(config, DiffusionConvEncoder::schema());
  const int64_t in = keys.integer("in_features");
  const int64_t out = keys.integer("out_features");
  out_ = out;
  net_ = DiffusionConv(in, out, o.order, o.chebyshev).ptr();
}
DiffusionConvEncoder::~DiffusionConvEncoder() = default;
std::shared_ptr<torch::nn::Module> DiffusionConvEncoder::module() {
  return net_;
}

at::Tensor DiffusionConvEncoder::encode(const Batch&, const Graph* graph) {
  if (graph == nullptr || !graph->adjacency.defined() || !graph->features.defined())
    throw zoo::Error("giraffe_diffusion_conv: needs a graph with adjacency and features");
  auto [pf, pb] = transition_matrices(graph->adjacency);
  return net_->forward(graph->features, pf, pb);  // [B, V, out_features]
}

DgcnEncoder::DgcnEncoder(const Config& config)
    : options_(std::make_unique<GiraffeOptions>(parse_options(config, DgcnEncoder::schema()))) {
  net_ = DgcnEncoderNet(*options_).ptr();
}
DgcnEncoder::~DgcnEncoder() = default;
int64_t DgcnEncoder::out_features() const {
  return 2 * options_->hidden;
}
std::shared_ptr<torch::nn::Module> DgcnEncoder::module() {
  return net_;
}

at::Tensor DgcnEncoder::encode(const Batch& batch, const Graph* graph) {
  if (graph != nullptr && graph->adjacency.defined())
    return net_->forward(batch, graph->adjacency).h;
  return net_->forward(batch, agent_adjacency(batch, *options_)).h;  // [B, N, 2H]
}

ZOO_REGISTER(encoders, DiffusionConvEncoder, "giraffe_diffusion_conv",
             "one DGCN layer over a graph's adjacency and node features (Graph::features)");
ZOO_REGISTER(encoders, DgcnEncoder, "giraffe_dgcn",
             "GIRAFFE's DGCN interaction encoder: history GRU, observed and future branches");

}  // namespace zoo::giraffe
