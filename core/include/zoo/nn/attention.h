#pragma once
// Multi-head scaled dot-product attention with a mask over absent keys and
// an optional additive bias on the logits, shared by STDAN (spatial and
// temporal attention), GaVa (the visual-sector attention), GameFormer and
// MultiPath++. This header includes torch; the SDK's other headers do not.
#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

namespace zoo::nn {

struct AttentionInputs {
  torch::Tensor query;  // [R, Q, h, d]
  torch::Tensor key;    // [R, S, h, d]
  torch::Tensor value;  // [R, S, h, d]
  torch::Tensor mask;   // [R, S] or [R, Q, S] bool, true = may attend; undefined: all
  torch::Tensor bias;   // [R, S] or [R, Q, S] added to q.k / sqrt(d); undefined: none
};

struct AttentionOutputs {
  torch::Tensor output;   // [R, Q, h, d]
  torch::Tensor weights;  // [R, h, Q, S]; zero on masked keys, all zero for a query with none
};

// softmax(q.k / sqrt(d) + bias) over the keys the mask allows, times v. A
// query with no allowed key gets zero weights and a zero output (finite
// gradients too: masked logits are -1e9, not -inf).
AttentionOutputs masked_attention(const AttentionInputs& in);

// norm(x) with x in fp32: under zoo::PrecisionScope a product hands bf16 to
// the layer norm, which on the CPU takes only its weights' type. In fp32
// the same as norm(x).
torch::Tensor layer_norm_fp32(torch::nn::LayerNorm& norm, const torch::Tensor& x);

// Splits the last dimension into heads: [R, S, h d] -> [R, S, h, d].
torch::Tensor split_heads(const torch::Tensor& x, int64_t heads);

// Gated linear unit, Dauphin et al. 2017: a(x) * sigmoid(g(x)).
struct GatedLinearUnitImpl : torch::nn::Module {
  GatedLinearUnitImpl(int64_t in, int64_t out);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Linear value{nullptr}, gate{nullptr};
};
TORCH_MODULE(GatedLinearUnit);

}  // namespace zoo::nn
