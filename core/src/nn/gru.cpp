#include "zoo/nn/gru.h"

#include <cmath>
#include <vector>

#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <omp.h>
#include <torch/torch.h>

#include "gru_cell_kernel.h"

namespace zoo::nn {

namespace {

bool records_grad(const torch::Tensor& t) {
  return torch::GradMode::is_enabled() && t.requires_grad();
}

// The fused kernel takes CPU rows whose values are contiguous: float or bf16
// gates (both the same), a float state.
bool fusable(const torch::Tensor& gi, const torch::Tensor& gh, const torch::Tensor& h) {
  auto rows_ok = [](const torch::Tensor& t) {
    return t.device().is_cpu() && t.dim() == 2 && t.stride(1) == 1;
  };
  const auto type = gi.scalar_type();
  return rows_ok(gi) && rows_ok(gh) && rows_ok(h) && gh.scalar_type() == type &&
         (type == torch::kFloat || type == torch::kBFloat16) && h.scalar_type() == torch::kFloat &&
         !records_grad(gi) && !records_grad(gh) && !records_grad(h);
}

// One thread for the products and gate passes of a recurrent loop whose
// steps are small (batch 1): waking the other threads for a [27, 128] x
// [128, 384] product costs more than it saves (GIRAFFE at batch 1: 6.3 ms
// with two threads, 4.7 ms with one). OpenBLAS and ATen's OpenMP loops read
// the calling thread's OpenMP thread count.
class SerialWhenSmall {
 public:
  explicit SerialWhenSmall(int64_t values_per_step)
      : previous_(omp_get_max_threads()), active_(values_per_step < 32768 && previous_ > 1) {
    if (active_) omp_set_num_threads(1);
  }
  ~SerialWhenSmall() {
    if (active_) omp_set_num_threads(previous_);
  }

 private:
  int previous_;
  bool active_;
};

}  // namespace

torch::Tensor gru_cell(const torch::Tensor& gi_in, const torch::Tensor& gh_in,
                       const torch::Tensor& h, const torch::Tensor& b_ih,
                       const torch::Tensor& b_hh) {
  const int64_t H = h.size(1);
  auto bias_ok = [](const torch::Tensor& b) {
    return !b.defined() || (b.scalar_type() == torch::kFloat && b.is_contiguous() &&
                            !records_grad(b) && b.device().is_cpu());
  };
  if (!fusable(gi_in, gh_in, h) || !bias_ok(b_ih) || !bias_ok(b_hh)) {  // the differentiable path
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
  if ((torch::GradMode::is_enabled() && (x.requires_grad() || weights[0].requires_grad())) ||
      o.num_layers() != 1 || o.bidirectional() || !o.batch_first() || !o.bias() || x.dim() != 3 ||
      !x.device().is_cpu())
    return std::get<1>(gru.forward(x))[-1];
  const int64_t R = x.size(0), T = x.size(1), I = x.size(2), H = o.hidden_size();
  auto w_ih = weights[0].t(), w_hh = weights[1].t();
  // The inputs of all steps projected in one product, unless that is more
  // than 16 MB: then step by step, so the projection is still in cache when
  // the step reads it (RHINO's second stage: 11520 rows x 30 steps of 3H =
  // 192 would be 265 MB, written and read back from memory).
  const bool all_steps = R * T * 3 * H * 4 <= (int64_t{16} << 20);
  torch::Tensor gi_all;
  if (all_steps) gi_all = torch::addmm(weights[2], x.reshape({R * T, I}), w_ih).view({R, T, 3 * H});
  auto h = torch::zeros({R, H}, x.options().dtype(torch::kFloat));
  SerialWhenSmall serial(R * 3 * H);
  for (int64_t t = 0; t < T; ++t) {
    if (all_steps) {
      h = gru_cell(gi_all.select(1, t), torch::mm(h, w_hh), h, {}, weights[3]);  // [R, H]
    } else {
      h = gru_cell(torch::mm(x.select(1, t), w_ih), torch::mm(h, w_hh), h, weights[2], weights[3]);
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

template <class InputAt>
ProjectedGruImpl::Output ProjectedGruImpl::run(int64_t rows, int64_t steps, const torch::Tensor& h0,
                                               InputAt input_at) {
  const int64_t H = hidden_size;
  torch::Tensor h = h0.defined() ? h0 : torch::zeros({rows, H}, weight_hh.options());
  std::vector<torch::Tensor> outputs;
  outputs.reserve(static_cast<std::size_t>(steps));
  auto w_hh = weight_hh.t();
  SerialWhenSmall serial(rows * 3 * H);
  for (int64_t t = 0; t < steps; ++t) {
    const torch::Tensor& gi = input_at(t);                 // [R, 3H]
    h = gru_cell(gi, torch::mm(h, w_hh), h, {}, bias_hh);  // [R, H]
    outputs.push_back(h);
  }
  return {torch::stack(outputs, 1), h};  // [R, T, H], [R, H]
}

ProjectedGruImpl::Output ProjectedGruImpl::forward(const torch::Tensor& x,
                                                   const torch::Tensor& h0) {
  const int64_t R = x.size(0), T = x.size(1);
  auto gi = torch::addmm(bias_ih, x.reshape({R * T, x.size(2)}), weight_ih.t())
                .view({R, T, 3 * hidden_size});  // [R, T, 3H], one product for all steps
  std::vector<torch::Tensor> per_step = gi.unbind(1);
  return run(R, T, h0, [&](int64_t t) -> const torch::Tensor& { return per_step[t]; });
}

ProjectedGruImpl::Output ProjectedGruImpl::unroll(const torch::Tensor& x, int64_t steps,
                                                  const torch::Tensor& h0) {
  auto gi = torch::addmm(bias_ih, x, weight_ih.t());  // [R, 3H], once
  return run(x.size(0), steps, h0, [&](int64_t) -> const torch::Tensor& { return gi; });
}

}  // namespace zoo::nn
