#pragma once
// RHINO's registered components (torch-free header; the modules live in
// nets.h). README.md lists every key.
#include <memory>
#include <string>
#include <vector>

#include <zoo/config.h>
#include <zoo/encoder.h>
#include <zoo/graph_builder.h>
#include <zoo/model.h>
#include <zoo/registry.h>
#include <zoo/schema.h>

namespace zoo::rhino {

struct HypergraphEncoderNetImpl;
struct RhinoNetImpl;
struct RhinoOptions;

// The keys of RHINO's own sub-tables [model.stage], [model.inputs],
// [model.generator] (schema.cpp; each component's are its static schema()).
Schema stage_schema();
Schema inputs_schema();
Schema generator_schema();

// `scales` of a table (default [2, 3, 5]) with the pairwise scale 0 (J = 2)
// in front; fails on an empty list or a size < 2.
std::vector<int64_t> group_sizes_from(const Options& options);

// "rhino_hypergraph_topology": node embeddings [B, V, D] -> incidence
// [B, V, S1 * V] (scale s, hyperedge owned by node l at column s * V + l),
// edge_mask [B, S1 * V], node_mask [B, V], extras "affinity" [B, V, V] and
// "group_sizes" [S1]. Keys: scales, duplicates.
class HypergraphTopologyBuilder : public GraphBuilder {
 public:
  explicit HypergraphTopologyBuilder(const Config& config);
  static Schema schema();  // schema.cpp
  ~HypergraphTopologyBuilder() override;
  Graph build(const Batch& batch, const at::Tensor& node_embeddings) override;

 private:
  std::vector<int64_t> group_sizes_;
  bool remove_duplicates_;
};

// "rhino_hypergraph_encoder": the hypergraph relational encoder over
// graph->features [B, V, in_features] and graph->node_mask ->
// [B, V, dim * S1].
class HypergraphEncoder : public Encoder {
 public:
  explicit HypergraphEncoder(const Config& config);
  static Schema schema();  // schema.cpp
  ~HypergraphEncoder() override;
  at::Tensor encode(const Batch& batch, const Graph* graph) override;
  int64_t out_features() const override { return out_; }
  std::shared_ptr<torch::nn::Module> module() override;
  // The hypergraph the last encode inferred, for drawing: incidence
  // [B, V, S1 * V], edge_mask, extras "affinity" [B, V, V] and
  // "group_sizes" [S1]; empty before the first encode.
  Graph last_hypergraph() const;

 private:
  int64_t out_ = 0;
  std::shared_ptr<HypergraphEncoderNetImpl> net_;
  std::shared_ptr<Graph> last_;
};

// "rhino": a GIRAFFE stage proposes L/K/R candidates; the historical and the
// future relational encoders, the posterior distribution learner and the
// residual motion generator draw K futures per agent.
class RhinoModel : public Model {
 public:
  RhinoModel(const Config& config, const BuildContext& context);
  static Schema schema();  // schema.cpp
  ~RhinoModel() override;
  std::string name() const override { return "rhino"; }
  Prediction predict(const Batch& batch, const PredictOptions& options) override;
  LossTerms loss(const Batch& batch) override;
  bool trainable() const override { return true; }
  // latent: where Z is drawn at inference ("posterior" on GIRAFFE's
  // candidates, "prior" p(Z | V_T), or "none" without the PDL); point rule.
  std::map<std::string, std::string> notes() const override;
  // w/o PDL (latent = false): K equal samples, the same for every seed.
  std::map<std::string, std::string> check_exceptions() const override;
  std::shared_ptr<torch::nn::Module> module() override;

  struct Parts;  // the stage, graph builders and encoders (rhino.cpp)

 private:
  std::unique_ptr<RhinoOptions> options_;
  std::unique_ptr<Parts> parts_;
  std::shared_ptr<RhinoNetImpl> net_;
};

}  // namespace zoo::rhino
