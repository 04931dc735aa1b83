#pragma once
// GIRAFFE's torch modules and tensor functions (internal to the plugin; the
// component headers in components.h stay free of torch). Shapes: B windows,
// N agent slots, T history frames, F future frames, M = 3 modes (L, K, R).
#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include <zoo/batch.h>
#include <zoo/config.h>
#include <zoo/nn/eval_scope.h>
#include <zoo/nn/gru.h>
#include <zoo/nn/rollout.h>

namespace zoo::giraffe {

// Every GIRAFFE key of a [model] table (README.md lists them).
struct GiraffeOptions {
  // agent graph
  double graph_radius = 60.0;  // m: no edge between agents farther apart
  double graph_scale = 20.0;   // m: weight exp(-d / graph_scale)
  // encoder
  int64_t embedding = 32;  // per-frame input embedding
  int64_t hidden = 128;    // GRU history encoder and each DGCN branch
  int64_t order = 2;       // K: diffusion order
  bool chebyshev = false;  // basis = "chebyshev" (else "diffusion": powers of P)
  // intention predictor and decoder
  int64_t latent = 64;           // intention latent
  int64_t decoder_hidden = 128;  // GRU decoder
  double position_scale = 10.0;  // m per network unit
  double velocity_scale = 10.0;  // m/s per network unit
  // where each mode's decoded displacements start (future_anchor)
  zoo::nn::FutureAnchor anchor = zoo::nn::FutureAnchor::kConstantVelocity;
  // loss
  bool nll = true;         // pred_loss = "nll" (else "mse")
  bool all_agents = true;  // loss_agents = "all" (else "target")
  double w_pred = 1.0, w_int = 1.0, w_fut = 1.0;
};
// The options a component's schema declares (schema.cpp), the others at
// their defaults.
GiraffeOptions parse_options(const Config& config, const Schema& schema);

// ---- the agent graph (graph.cpp) -------------------------------------------

// Each agent's position at its last observed history frame [B, N, 2] (zeros
// if never seen) and whether it was seen [B, N]: zoo::last_observed.
inline std::pair<torch::Tensor, torch::Tensor> last_positions(const Batch& batch) {
  LastObserved lo = last_observed(batch);
  return {lo.position, lo.seen};
}
// Distance-based weights among present agents: A_ij = exp(-d_ij / scale) for
// i != j, both present and d_ij <= radius, else 0. positions [B, N, 2],
// present [B, N] bool -> [B, N, N].
torch::Tensor distance_adjacency(const torch::Tensor& positions, const torch::Tensor& present,
                                 double radius, double scale);
// The agent graph of a window: distance_adjacency over the agents present
// at their last observed frame [B, N, N].
torch::Tensor agent_adjacency(const Batch& batch, const GiraffeOptions& o);
// The future interaction graph used as H_F's ground truth: the mean over
// future frames of distance_adjacency, where both agents are observed.
// Returns the weights [B, N, N] and the pairs that have a value [B, N, N].
std::pair<torch::Tensor, torch::Tensor> future_adjacency(const Batch& batch, double radius,
                                                         double scale);
// DGCN transition matrices: P_f = D_out^-1 A, P_b = D_in^-1 A^T (rows with
// no edge stay zero). A [B, V, V] -> {P_f, P_b} [B, V, V].
std::pair<torch::Tensor, torch::Tensor> transition_matrices(const torch::Tensor& adjacency);
// The K + 1 diffusion terms of x [B, V, C] over P [B, V, V]: P^k x, or the
// Chebyshev recursion T_0 = x, T_1 = P x, T_k = 2 P T_{k-1} - T_{k-2}.
std::vector<torch::Tensor> diffusion_terms(const torch::Tensor& x, const torch::Tensor& p,
                                           int64_t order, bool chebyshev);

// ---- modules (dgcn.cpp, decoder.cpp) ---------------------------------------

// One DGCN layer (eq. DGCN): sum_k T_k(P_f) X W_f,k + T_k(P_b) X W_b,k + b,
// separate weights per direction and order. Parameters forward_k and
// backward_k [C_in, C_out], bias [C_out].
struct DiffusionConvImpl : torch::nn::Module {
  DiffusionConvImpl(int64_t in, int64_t out, int64_t order, bool chebyshev);
  // x [B, V, C_in], p_forward / p_backward [B, V, V] -> [B, V, C_out]
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& p_forward,
                        const torch::Tensor& p_backward);
  int64_t order;
  bool chebyshev;
  std::vector<torch::Tensor> w_forward, w_backward;
  torch::Tensor bias;
};
TORCH_MODULE(DiffusionConv);

// What the DGCN interaction encoder returns.
struct Encoding {
  torch::Tensor h;               // [B, N, 2H]  H~ = [H~_T ; H~_F]
  torch::Tensor future_weights;  // [B, N, N]   predicted future interaction graph A^F
};

// History GRU per agent, then the two DGCN branches: H~_T over the observed
// agent graph and H~_F over the predicted future graph A^F.
struct DgcnEncoderNetImpl : torch::nn::Module {
  explicit DgcnEncoderNetImpl(const GiraffeOptions& o);
  // adjacency [B, N, N] of the agent graph (distance_adjacency)
  Encoding forward(const Batch& batch, const torch::Tensor& adjacency);
  GiraffeOptions o;
  torch::nn::Linear embed{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Linear pair1{nullptr}, pair2{nullptr};  // A^F = sigmoid(MLP([h_i; h_j]))
  DiffusionConv history_conv{nullptr}, future_conv{nullptr};
};
TORCH_MODULE(DgcnEncoderNet);

// Intention predictor and multi-modal decoder: H~ [B, N, D] -> M^ and
// per-mode bivariate Gaussians. decode() runs any set of (agent, mode) rows,
// so the loss decodes only the rows it scores.
struct MultiModalDecoderImpl : torch::nn::Module {
  MultiModalDecoderImpl(int64_t in, const GiraffeOptions& o);
  struct Output {
    torch::Tensor mode_prob;  // [B, N, 3]    M^ (exactly 0 for infeasible modes)
    torch::Tensor gaussian;   // [B, N, 3, F, 5] mu_x, mu_y, sigma_x, sigma_y, rho (metres)
  };
  // Every agent and mode; with `target_only` the modes of slot 0 alone
  // (the other slots' Gaussians zeros).
  Output forward(const torch::Tensor& h, const Batch& batch, bool target_only = false);
  // The intention predictor alone: h [B, N, D] -> M^ [B, N, 3].
  torch::Tensor intention(const torch::Tensor& h, const Batch& batch);
  // R rows: h [R, D], the mode's probability p [R], mode [R] (long), the
  // agent's anchor [R, F, 2] (zoo::nn::future_anchor) -> Gaussians [R, F, 5].
  torch::Tensor decode(const torch::Tensor& h, const torch::Tensor& p, const torch::Tensor& mode,
                       const torch::Tensor& anchor);
  GiraffeOptions o;
  torch::nn::Linear int1{nullptr}, int2{nullptr}, lateral{nullptr};
  torch::Tensor w_map;  // [3, D]
  zoo::nn::ProjectedGru gru{nullptr};
  torch::nn::Linear out1{nullptr}, out2{nullptr};
};
TORCH_MODULE(MultiModalDecoder);

// The Prediction fields from the decoder output; absent slots are zeros.
struct PredictionTensors {
  torch::Tensor modes, mode_prob, point, gaussian;
};
PredictionTensors to_prediction(const MultiModalDecoderImpl::Output& out, const Batch& batch);

// The (agent, mode) rows a loss scores: the loss agents with their
// ground-truth lateral mode.
struct LossRows {
  torch::Tensor index;  // [R] long, b * N + i
  torch::Tensor label;  // [R] long, the maneuver (0 L, 1 K, 2 R)
};
LossRows loss_rows(const Batch& batch, const GiraffeOptions& o);
// The ground-truth mode's Gaussians of the rows: gaussian [B, N, 3, F, 5] -> [R, F, 5].
torch::Tensor label_gaussians(const torch::Tensor& gaussian, const LossRows& rows);
// L_pred (NLL or MSE of the ground-truth mode's Gaussian, g [R, F, 5]) and
// L_int (cross entropy of the maneuver over the feasible modes).
std::pair<torch::Tensor, torch::Tensor> prediction_losses(const torch::Tensor& mode_prob,
                                                          const torch::Tensor& g,
                                                          const LossRows& rows, const Batch& batch,
                                                          const GiraffeOptions& o);

// The Agent-Behavior graph's node features (behavior_graph.cpp):
// v_{i,m} = [H~_i; m^_{i,m}; x^{m,i}] with the candidate x^{m,i} relative to
// the agent's last observed position, in position_scale units, flattened.
// h [B, N, D], mode_prob [B, N, 3], modes [B, N, 3, F, 2] -> [B, N, 3, D + 1 + 2F]
torch::Tensor behavior_features(const torch::Tensor& h, const torch::Tensor& mode_prob,
                                const torch::Tensor& modes, const Batch& batch,
                                const GiraffeOptions& o);

using zoo::nn::EvalScope;

}  // namespace zoo::giraffe
