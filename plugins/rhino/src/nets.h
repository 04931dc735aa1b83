#pragma once
// RHINO's torch modules and tensor functions (internal to the plugin; the
// component classes in components.h stay free of torch). Shapes: B windows,
// N agent slots, V nodes (N agents, or 3N agent-behaviour nodes i*3+m),
// S1 = S + 1 scales (scale 0 pairwise, then one per group size), E = S1 * V
// hyperedges (one per node and scale), K samples, T history, F future frames.
#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include <zoo/batch.h>
#include <zoo/nn/gru.h>

namespace zoo::rhino {

// ---- multi-scale hypergraph topology (topology.cpp) -------------------------

struct Topology {
  torch::Tensor incidence;           // [B, V, E] float 0/1, edge l = s * V + owner node
  torch::Tensor edge_mask;           // [B, E] bool: the hyperedge exists
  torch::Tensor affinity;            // [B, V, V] cosine affinity of the embeddings
  std::vector<int64_t> group_sizes;  // J per scale, scale 0 first (2: pairwise)
};

// For each valid node and scale s, the hyperedge of the J^(s) valid nodes
// most affine to it, itself included (scale 0: itself and its most affine
// other node). q [B, V, D] embeddings, mask [B, V] bool: invalid nodes join
// no hyperedge and own none. With remove_duplicates, a hyperedge whose
// member set equals an earlier one of the same scale is dropped.
Topology infer_topology(const torch::Tensor& q, const torch::Tensor& mask,
                        const std::vector<int64_t>& group_sizes, bool remove_duplicates);

// The node mask the SDK implies for V nodes of `batch`: V = N agents present
// at their last observed frame; V = 3N agent-behaviour nodes (present agent
// and feasible behaviour). Throws zoo::Error for any other V.
torch::Tensor node_mask_for(const Batch& batch, int64_t V);

// ---- hypergraph neural message passing (hypergraph.cpp) --------------------

// softmax((logits + g) / tau) over the last dimension, g ~ Gumbel(0, 1) when
// `noise`, else 0.
torch::Tensor gumbel_softmax(const torch::Tensor& logits, double tau, bool noise);

struct HypergraphOptions {
  int64_t in_features = 0;  // node input width
  int64_t dim = 128;        // d
  std::vector<int64_t> scales = {2, 3, 5};
  int64_t categories = 4;          // L interaction categories
  double tau = 1.0;                // Gumbel-softmax temperature
  bool gumbel_at_eval = false;     // draw the Gumbel noise in eval mode too
  int64_t iterations = 1;          // node -> edge -> node rounds
  bool remove_duplicates = false;  // duplicates = "remove" (else "keep")
};

// The hypergraph relational encoder: v = F_in(x), the multi-scale topology of
// v, `iterations` rounds of node-to-hyperedge and hyperedge-to-node message
// passing batched over scales, outputs of all scales concatenated.
struct HypergraphEncoderNetImpl : torch::nn::Module {
  explicit HypergraphEncoderNetImpl(const HypergraphOptions& o);
  // x [B, V, in], mask [B, V] -> [B, V, d * S1]; `topology` receives the
  // hypergraph when not null.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask,
                        Topology* topology = nullptr);
  HypergraphOptions o;
  torch::nn::Linear in1{nullptr}, in2{nullptr};        // F_in (= f_q: the affinity embedding)
  torch::nn::Linear w_node{nullptr}, w_edge{nullptr};  // F_w
  torch::nn::Linear f_r{nullptr}, f_c{nullptr};        // F_r, F_c
  torch::nn::Linear f_l{nullptr};                      // F_l for all L categories
  torch::nn::Linear v1{nullptr}, v2{nullptr};          // F_v
};
TORCH_MODULE(HypergraphEncoderNet);

// ---- posterior distribution learner and motion generator (generator.cpp) ---

struct GeneratorOptions {
  bool latent = true;           // false: RHINO w/o PDL (no Z; K identical samples)
  bool from_prior = false;      // sample_from = "prior": a learned p(Z | V_T)
  int64_t latent_dim = 32;      // Z
  int64_t latent_layers = 1;    // MLP layers before F_mu, F_sigma
  int64_t latent_width = 128;   // their width
  int64_t hidden = 64;          // GRU and MLP width of the motion generator
  int64_t history_frames = 30;  // T
  int64_t future_frames = 50;   // F
  // 0: one output per future frame (the paper); d > 0: each stage's future
  // is a Bezier curve of degree d that starts at the anchor (d control points).
  int64_t curve_degree = 0;
};

// F_mu, F_sigma on [V_F, V_T] (eq. posterior), and the prior p(Z | V_T) when
// sampling from it.
struct PosteriorDistributionLearnerImpl : torch::nn::Module {
  PosteriorDistributionLearnerImpl(int64_t future_in, int64_t history_in,
                                   const GeneratorOptions& o);
  struct Gaussian {
    torch::Tensor mu, logvar;  // [A, Z]
  };
  Gaussian posterior(const torch::Tensor& v_f, const torch::Tensor& v_t);
  Gaussian prior(const torch::Tensor& v_t);
  torch::nn::Sequential post{nullptr}, pri{nullptr};
  torch::nn::Linear mu{nullptr}, logvar{nullptr}, prior_mu{nullptr}, prior_logvar{nullptr};
};
TORCH_MODULE(PosteriorDistributionLearner);

// The generator's input code V^p = [Z, V_T], kept in its two parts so that
// what does not depend on Z is computed once per agent, not once per sample.
struct Code {
  torch::Tensor sample;  // [A, K, Cz] Z (undefined without the PDL)
  torch::Tensor agent;   // [A, Cs]    V_T (without the PDL: [V_F, V_T])
};

// One residual stage: a GRU over a (residual) past and two MLP heads from
// [code; past encoding] to the future and the reconstructed past.
struct ResidualStageImpl : torch::nn::Module {
  ResidualStageImpl(int64_t sample_width, int64_t agent_width, int64_t past_features,
                    const GeneratorOptions& o);
  // past [R, T, P] -> encoding [R, H]
  torch::Tensor encode(const torch::Tensor& past);
  // encoding [A, 1 or K, H] -> future [A, K, F, 2], past [A, K, T, 2]
  std::pair<torch::Tensor, torch::Tensor> heads(const Code& code, const torch::Tensor& encoding,
                                                int64_t K);
  GeneratorOptions o;
  torch::nn::GRU gru{nullptr};
  // First layer of both heads [future | past], one linear map per part of its
  // input [Z; V_T; past encoding] (their sum is the layer on the concatenation).
  torch::nn::Linear sample_in{nullptr}, agent_in{nullptr}, past_in{nullptr};
  torch::nn::Linear future_out{nullptr}, past_out{nullptr};
  torch::Tensor curve;  // [F, d] Bernstein basis b_{i,d}((f+1)/F), i = 1..d (curve_degree > 0)
};
TORCH_MODULE(ResidualStage);

// The two-stage residual motion generator (outputs of the stages summed).
struct MotionGeneratorImpl : torch::nn::Module {
  MotionGeneratorImpl(int64_t sample_width, int64_t agent_width, const GeneratorOptions& o);
  struct Output {
    torch::Tensor future;  // [A, K, F, 2] offsets from the last observed position (scaled)
    torch::Tensor past;    // [A, K, T, 2] reconstructed past, same frame
  };
  // K samples from `code`; past [A, T, 3] (relative x, y, observed) -> Output
  Output forward(const Code& code, const torch::Tensor& past, int64_t K);
  ResidualStage first{nullptr}, second{nullptr};
};
TORCH_MODULE(MotionGenerator);

}  // namespace zoo::rhino
