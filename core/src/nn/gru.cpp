#include "zoo/nn/gru.h"
#include "zoo/nn/linear.h"

#include <cmath>
#include <vector>

#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <torch/torch.h>

#include "gru_cell_kernel.h"
#include "gru_internal.h"
#include "step_weight.h"
#include "zoo/cpu.h"

namespace zoo::nn {

using internal::cpu_rows;
using internal::records_any_grad;
using internal::records_grad;
using internal::SerialWhenSmall;
using internal::step_weight;

namespace {

// The fused kernel takes CPU rows whose values are contiguous: float or bf16
// gates (both the same), a float state.
bool fusable(const torch::Tensor& gi, const torch::Tensor& gh, const torch::Tensor& h) {
  const auto type = gi.scalar_type();
  return zoo::cpu::features().zoo_kernels && cpu_rows(gi) && cpu_rows(gh) && cpu_rows(h) &&
         gh.scalar_type() == type && (type == torch::kFloat || type == torch::kBFloat16) &&
         h.scalar_type() == torch::kFloat && !records_grad(gi) && !records_grad(gh) &&
         !records_grad(h);
}

}  // namespace

torch::Tensor gru_cell(const torch::Tensor& gi_in, const torch::Tensor& gh_in,
                       const torch::Tensor& h, const torch::Tensor& b_ih,
                       const torch::Tensor& b_hh) {
  const int64_t H = h.size(1);
  if (!fusable(gi_in, gh_in, h) || !internal::kernel_bias(b_ih) ||
      !internal::kernel_bias(b_hh)) {  // the differentiable path
    auto gi = b_ih.defined() ? gi_in + b_ih : gi_in;
    auto gh = b_hh.defined() ? gh_in + b_hh : gh_in;
    auto rz = torch::sigmoid(gi.narrow(1, 0, 2 * H) + gh.narrow(1, 0, 2 * H));
    auto r = rz.narrow(1, 0, H), z = rz.narrow(1, H, H);
    auto n = torch::tanh(gi.narrow(1, 2 * H, H) + r * gh.narrow(1, 2 * H, H));
    return n + z * (h - n);  // (1 - z) n + z h
  }
  // Named in op profiles (zoo bench --profile-ops) as an op of its own.
  RECORD_FUNCTION("zoo::gru_cell", std::vector<c10::IValue>{});
  auto out = torch::empty({h.size(0), H}, h.options());
  kernel::GruRows g;
  g.rows = h.size(0), g.hidden = H;
  g.gi = gi_in.data_ptr(), g.gh = gh_in.data_ptr();
  g.gi_stride = gi_in.stride(0), g.gh_stride = gh_in.stride(0);
  g.bf16 = gi_in.scalar_type() == torch::kBFloat16;
  if (b_ih.defined()) g.b_ih = b_ih.data_ptr<float>();
  if (b_hh.defined()) g.b_hh = b_hh.data_ptr<float>();
  g.h = h.data_ptr<float>(), g.h_stride = h.stride(0);
  g.out = out.data_ptr<float>();
  const int64_t grain = std::max<int64_t>(1, at::internal::GRAIN_SIZE / (4 * H));
  at::parallel_for(0, g.rows, grain,
                   [&](int64_t begin, int64_t end) { kernel::gru_rows(g, begin, end); });
  return out;
}

torch::Tensor gru_last_hidden(torch::nn::GRUImpl& gru, const torch::Tensor& x) {
  const auto& o = gru.options;
  const auto weights = gru.all_weights();  // w_ih, w_hh, b_ih, b_hh
  if (o.num_layers() != 1 || o.bidirectional() || !o.batch_first() || !o.bias() || x.dim() != 3 ||
      !x.device().is_cpu())
    return std::get<1>(gru.forward(x))[-1];
  const int64_t R = x.size(0), T = x.size(1), I = x.size(2), H = o.hidden_size();
  auto w_ih = weights[0].t();
  torch::Tensor w_hh;  // W_hh^T, cast for autocast when first needed
  if (records_any_grad({x, weights[0], weights[1], weights[2], weights[3]})) {  // training
    // bf16 x (a layer under bf16 autocast) takes LibTorch's input product
    // and gru_sequence. Handing the projected node x.to(float) instead made
    // GIRAFFE's bf16 step 1.54 -> 1.33 ms a window, but RHINO's full-bf16
    // training on US-101 then stopped 4 times in about 70 epochs with
    // std::bad_alloc inside LibTorch's bf16 matmul (oneDNN 2.6.3
    // brgemm_kernel_create), against none in 100 without it. (The ETH fold
    // stops without it too: plugins/rhino/README.md, "Training in bf16".)
    if (internal::projected_fits(x, weights)) return internal::gru_projected_last(x, weights);
    auto x_steps = x.transpose(0, 1).reshape({T * R, I});  // time-major
    auto gi = torch::addmm(weights[2], x_steps, w_ih).view({T, R, 3 * H});
    auto h0 = torch::zeros({R, H}, x.options().dtype(torch::kFloat));
    if (!internal::sequence_fits(gi, h0, weights[1], weights[3]))
      return std::get<1>(gru.forward(x))[-1];
    return internal::gru_sequence(gi, h0, weights[1], weights[3]).last;  // [R, H]
  }
  // The inputs of all steps projected in one product, unless that is more
  // than 16 MB: then step by step, so the projection is still in cache when
  // the step reads it (RHINO's second stage: 11520 rows x 30 steps of 3H =
  // 192 would be 265 MB, written and read back from memory), inside the
  // packed step where it applies (a [11520, 3] x [3, 192] product on its
  // own runs at 9 GFLOP/s: it writes and reads 8.8 MB for 4 MFLOP).
  // So is a narrow input's (I <= 16: RHINO's residual pasts, I = 3), whose
  // product of its own is memory-bound at any size.
  const bool all_steps = R * T * 3 * H * 4 <= (int64_t{16} << 20);
  if ((!all_steps || I <= 16) && internal::projected_fits(x, weights))
    return internal::gru_projected_inference(x, weights);  // [R, H]
  torch::Tensor gi_all;
  if (all_steps)  // time-major: a step's rows are one block
    gi_all =
        linear(x.transpose(0, 1).reshape({T * R, I}), weights[0], weights[2]).view({T, R, 3 * H});
  auto h = torch::zeros({R, H}, x.options().dtype(torch::kFloat));
  const auto packed = internal::packed_recurrent_weight(weights[1]);
  if (!all_steps) w_ih = step_weight(weights[0]);
  SerialWhenSmall serial(R * 3 * H, !packed);
  for (int64_t t = 0; t < T; ++t) {
    const auto gi = all_steps ? gi_all[t] : torch::mm(x.select(1, t), w_ih);  // [R, 3H]
    const auto b_ih = all_steps ? torch::Tensor() : weights[2];
    if (packed && internal::packed_step_fits(gi, h, b_ih, weights[3])) {
      auto next = torch::empty({R, H}, h.options());
      internal::packed_step(gi, h, *packed, b_ih, weights[3], next.data_ptr<float>(), H, nullptr,
                            t == 0);
      h = next;  // [R, H]
    } else {
      if (!w_hh.defined()) w_hh = step_weight(weights[1]);
      h = gru_cell(gi, torch::mm(h, w_hh), h, b_ih, weights[3]);  // [R, H]
    }
  }
  return h;
}

ProjectedGruImpl::ProjectedGruImpl(int64_t input_size, int64_t hidden) : hidden_size(hidden) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(hidden));  // torch's default init
  auto uniform = [&](std::vector<int64_t> shape) {
    return torch::empty(shape).uniform_(-bound, bound);
  };
  weight_ih = register_parameter("weight_ih", uniform({3 * hidden, input_size}));
  weight_hh = register_parameter("weight_hh", uniform({3 * hidden, hidden}));
  bias_ih = register_parameter("bias_ih", uniform({3 * hidden}));
  bias_hh = register_parameter("bias_hh", uniform({3 * hidden}));
}

ProjectedGruImpl::Output ProjectedGruImpl::run(const torch::Tensor& gi, const torch::Tensor& h0) {
  const int64_t T = gi.size(0), R = gi.size(1), H = hidden_size;
  torch::Tensor h = h0.defined() ? h0 : torch::zeros({R, H}, weight_hh.options());
  const bool training = records_any_grad({gi, h, weight_hh, bias_hh});
  if (training) {  // one autograd node
    auto h_float = h.to(torch::kFloat);
    if (internal::sequence_fits(gi, h_float, weight_hh, bias_hh)) {
      auto hs = internal::gru_sequence(gi, h_float, weight_hh, bias_hh);  // [T, R, H], [R, H]
      return {hs.all.transpose(0, 1).contiguous(), hs.last};
    }
  }
  // Inference only: the packed step records no gradient (a training call
  // that gru_sequence does not take runs the torch ops below).
  const auto packed = training ? std::nullopt : internal::packed_recurrent_weight(weight_hh);
  SerialWhenSmall serial(R * 3 * H, !packed);
  if (packed && T > 0 && internal::packed_step_fits(gi[0], h, {}, bias_hh)) {
    // Each step writes its state into the outputs, and reads it from there:
    // time-major, so a step's rows are contiguous. (In [R, T, H] its rows
    // were T H apart, 25.6 KiB at GIRAFFE's decoder, a multiple of 1 KiB
    // that maps them onto a fraction of the cache sets: on the Intel box of
    // docs/results that step ran 1.1-1.2x slower, its gate pass 2x.)
    auto all = torch::empty({T, R, H}, h.options());  // [T, R, H]
    for (int64_t t = 0; t < T; ++t) {
      auto out = all[t];
      internal::packed_step(gi[t], h, *packed, {}, bias_hh, out.data_ptr<float>(), H, nullptr,
                            t == 0 && !h0.defined());
      h = out;  // [R, H]
    }
    return {all.transpose(0, 1), h};
  }
  std::vector<torch::Tensor> outputs;
  outputs.reserve(static_cast<std::size_t>(T));
  auto w_hh = step_weight(weight_hh);
  for (int64_t t = 0; t < T; ++t) {
    h = gru_cell(gi[t], torch::mm(h, w_hh), h, {}, bias_hh);  // [R, H]
    outputs.push_back(h);
  }
  return {torch::stack(outputs, 1), h};  // [R, T, H], [R, H]
}

ProjectedGruImpl::Output ProjectedGruImpl::forward(const torch::Tensor& x,
                                                   const torch::Tensor& h0) {
  const int64_t R = x.size(0), T = x.size(1);
  auto x_steps = x.transpose(0, 1).reshape({T * R, x.size(2)});  // time-major
  auto gi = linear(x_steps, weight_ih, bias_ih)
                .view({T, R, 3 * hidden_size});  // [T, R, 3H], one product for all steps
  return run(gi, h0);
}

ProjectedGruImpl::Output ProjectedGruImpl::unroll(const torch::Tensor& x, int64_t steps,
                                                  const torch::Tensor& h0) {
  auto gi = linear(x, weight_ih, bias_ih);  // [R, 3H], once
  return run(gi.unsqueeze(0).expand({steps, x.size(0), 3 * hidden_size}), h0);
}

}  // namespace zoo::nn
