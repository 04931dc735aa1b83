#pragma once
// GIRAFFE's registered components (torch-free header; the modules live in
// nets.h). Each declares its keys in a Schema (schema.cpp), which the
// registry checks the table against before the constructor reads it.
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/encoder.h>
#include <zoo/generator.h>
#include <zoo/graph_builder.h>
#include <zoo/model.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

namespace zoo::giraffe {

struct GiraffeOptions;

struct DiffusionConvImpl;
struct DgcnEncoderNetImpl;
struct MultiModalDecoderImpl;
struct GiraffeNetImpl;

// "giraffe_agent_graph": the agent graph of a window. adjacency [B, N, N]
// distance-based among present agents, node_mask [B, N], extras "forward"
// and "backward" (the DGCN transition matrices).
class AgentGraphBuilder : public GraphBuilder {
 public:
  explicit AgentGraphBuilder(const Config& config);
  static Schema schema();  // schema.cpp
  ~AgentGraphBuilder() override;
  Graph build(const Batch& batch, const at::Tensor& node_embeddings) override;

 private:
  double radius_, scale_;
};

// "giraffe_behavior_graph": the Agent-Behavior graph. node_embeddings
// [B, N, 3, D] are v_{i,m} = [H~_i; m^_{i,m}; x^{m,i}]; adjacency [B, 3N, 3N]
// = A^a (x) Lambda (node i*3+m), node_mask [B, 3N] (present agent and
// feasible behaviour), features [B, 3N, D] and extras "agent_adjacency".
class BehaviorGraphBuilder : public GraphBuilder {
 public:
  explicit BehaviorGraphBuilder(const Config& config);
  static Schema schema();  // schema.cpp
  ~BehaviorGraphBuilder() override;
  Graph build(const Batch& batch, const at::Tensor& node_embeddings) override;

 private:
  double radius_, scale_;
  bool full_;  // behavior_relation: "full" (Lambda = 1 1^T) or "same" (Lambda = I)
};

// "giraffe_diffusion_conv": one DGCN layer over any pairwise graph, reading
// the node features from graph->features [B, V, in_features].
class DiffusionConvEncoder : public Encoder {
 public:
  explicit DiffusionConvEncoder(const Config& config);
  static Schema schema();  // schema.cpp
  ~DiffusionConvEncoder() override;
  at::Tensor encode(const Batch& batch, const Graph* graph) override;
  int64_t out_features() const override { return out_; }
  std::shared_ptr<torch::nn::Module> module() override;

 private:
  int64_t out_ = 0;
  std::shared_ptr<DiffusionConvImpl> net_;
};

// "giraffe_dgcn": the DGCN interaction encoder, batch (+ agent graph; built
// here when null) -> H~ [B, N, 2 * hidden].
class DgcnEncoder : public Encoder {
 public:
  explicit DgcnEncoder(const Config& config);
  static Schema schema();  // schema.cpp
  ~DgcnEncoder() override;
  at::Tensor encode(const Batch& batch, const Graph* graph) override;
  int64_t out_features() const override;
  std::shared_ptr<torch::nn::Module> module() override;

 private:
  std::unique_ptr<GiraffeOptions> options_;
  std::shared_ptr<DgcnEncoderNetImpl> net_;
};

// "giraffe_decoder": intention predictor + multi-modal decoder, embeddings
// [B, N, in_features] -> modes, mode_prob, gaussian, point; loss L_pred + L_int.
class GiraffeGenerator : public Generator {
 public:
  explicit GiraffeGenerator(const Config& config);
  static Schema schema();  // schema.cpp
  ~GiraffeGenerator() override;
  Prediction generate(const at::Tensor& embeddings, const Batch& batch) override;
  LossTerms loss(const Prediction& prediction, const Batch& batch) override;
  std::shared_ptr<torch::nn::Module> module() override;

 private:
  std::unique_ptr<GiraffeOptions> options_;
  std::shared_ptr<MultiModalDecoderImpl> net_;
};

// "giraffe": agent graph -> DGCN encoder -> intention predictor and decoder;
// loss w_pred L_pred + w_int L_int + w_fut L_fut.
class GiraffeModel : public Model {
 public:
  GiraffeModel(const Config& config, const WindowSpec& window);
  static Schema schema();  // schema.cpp
  ~GiraffeModel() override;
  std::string name() const override { return "giraffe"; }
  Prediction predict(const Batch& batch, const PredictOptions& options) override;
  LossTerms loss(const Batch& batch) override;
  bool trainable() const override { return true; }
  std::map<std::string, std::string> notes() const override {
    return {{"point", "the most probable of the L/K/R modes"}};
  }
  // embeddings [2 hidden], behavior_features [3, 2 hidden + 1 + 2 F].
  std::map<std::string, std::vector<int64_t>> offered_extras() const override;
  std::shared_ptr<torch::nn::Module> module() override;

 private:
  std::unique_ptr<GiraffeOptions> options_;
  std::shared_ptr<GiraffeNetImpl> net_;
  WindowSpec window_;
};

}  // namespace zoo::giraffe
