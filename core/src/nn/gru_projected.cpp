// gru_projected_last (gru_internal.h): a GRU's last hidden state for
// training with the input projection inside the node, step by step, and
// every weight gradient summed step by step while the step's values are in
// cache. What it saves against projecting all steps first (gru_sequence):
// the [T, R, 3H] input products and their gradient, written and read back
// from memory (RHINO's second stage: 11520 rows x 30 steps x 192 gates, 265
// MB each, read by two products of inner width 3 in the backward).
#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <c10/core/impl/LocalDispatchKeySet.h>
#include <torch/torch.h>

#include "gru_cell_kernel.h"
#include "gru_internal.h"

namespace zoo::nn::internal {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

// Rows a thread takes through all the stages of a step at a time: their
// values stay in its cache between the stages.
constexpr int64_t kBlock = 48;

// One backward step's operands (all float, rows contiguous).
struct BackwardStep {
  int64_t T = 0, I = 0, H = 0;
  const float* carry = nullptr;                // d h_t [R, H] from the later steps
  const float* saved = nullptr;                // [R, 4H]: r, z, n, gh_n + b_hh_n
  const float* h_prev = nullptr;               // [R, H]
  const float* x_t = nullptr;                  // [R, I], rows T I apart
  float* next = nullptr;                       // d h_{t-1} [R, H]
  float* dx_t = nullptr;                       // [R, I] rows T I apart, or null: no input gradient
  const kernel::PackedMatrix* w_hh = nullptr;  // W_hh [3H, H] as B
  const kernel::PackedMatrix* w_ih = nullptr;  // W_ih [3H, I] as B (a wide input)
  const float* w_ih_t = nullptr;               // W_ih^T [I, 3H] rows (a narrow input)
  bool first = false;  // step 0: h_{t-1} is the zero state (no d h_{t-1}, no W_hh term)
};

// Each thread's sums over its rows of the weight and bias gradients: W_hh's
// [3H, H], W_ih's transposed [I, 3H], the biases' [4H] (GruRowsGrad::
// bias_sums); added up once after the last step.
struct GradientSums {
  std::vector<torch::Tensor> w_hh, w_ih_t, bias;
  GradientSums(int threads, int64_t I, int64_t H, const torch::TensorOptions& opts) {
    for (int i = 0; i < threads; ++i) {
      w_hh.push_back(torch::zeros({3 * H, H}, opts));
      w_ih_t.push_back(torch::zeros({I, 3 * H}, opts));
      bias.push_back(torch::zeros({4 * H}, opts));
    }
  }
};

// Rows [b, e) of a backward step, a block of kBlock rows at a time through
// every stage while the block is in cache: the gate pass (and the bias
// sums), d h_{t-1} = dh_direct + dgh W_hh, the sums dgh^T h_{t-1} and
// x_t^T dgi (W_ih's gradient transposed: I rows of 3H lanes keep the lanes
// busy where I is small), d x_t = dgi W_ih.
void backward_rows(const BackwardStep& s, GradientSums& sums, int tid, int64_t b, int64_t e) {
  const int64_t H = s.H, I = s.I, T = s.T;
  std::vector<float> dgi(static_cast<std::size_t>(kBlock * 3 * H)), dgh(dgi.size());
  for (int64_t r0 = b; r0 < e; r0 += kBlock) {
    const int64_t rows = std::min(kBlock, e - r0);
    kernel::GruRowsGrad g;
    g.rows = rows, g.hidden = H;
    g.g_carry = s.carry + r0 * H;
    g.saved = s.saved + r0 * 4 * H, g.saved_stride = 4 * H;
    g.h = s.h_prev + r0 * H, g.h_stride = H;
    g.dgi = dgi.data(), g.dgi_stride = 3 * H;
    g.dgh = dgh.data();
    g.dh_direct = s.next + r0 * H;
    g.bias_sums = sums.bias[tid].data_ptr<float>();
    kernel::gru_rows_backward(g, 0, rows);
    if (!s.first) {
      kernel::packed_gemm(dgh.data(), 3 * H, *s.w_hh, s.next + r0 * H, H, true, 0, rows);
      kernel::sum_outer_products(dgh.data(), 3 * H, g.h, H, rows, 3 * H, H,
                                 sums.w_hh[tid].data_ptr<float>(), H);
    }
    kernel::sum_outer_products(s.x_t + r0 * T * I, T * I, dgi.data(), 3 * H, rows, I, 3 * H,
                               sums.w_ih_t[tid].data_ptr<float>(), 3 * H);
    if (!s.dx_t) continue;
    if (s.w_ih_t)
      kernel::dot_products(dgi.data(), 3 * H, s.w_ih_t, 3 * H, nullptr, 3 * H, I,
                           s.dx_t + r0 * T * I, T * I, 0, rows);
    else
      kernel::packed_gemm(dgi.data(), 3 * H, *s.w_ih, s.dx_t + r0 * T * I, T * I, false, 0, rows);
  }
}

// Inputs this narrow (RHINO's residual stages: I = 3) are projected inside
// the gate pass in fp32 (GruRows::x), not into a gi block first: the
// [48, I] x [I, 3H] product of a block is mostly the tile's loads and
// stores, and its 36 KiB gi block (H 64) does not fit a 32 KiB L1 beside
// the step's other operands. Same values either way (packed_gemm_test).
constexpr int64_t kFusedInputs = 8;

// A GRU's weights as the projected steps read them: W_hh packed for the
// fused step (bf16 under bf16 autocast), B = W_ih^T [I, 3H] packed in the
// same precision, or its rows as they are for a narrow fp32 input
// (w_ih_t, kFusedInputs), the biases contiguous.
struct ProjectedWeights {
  kernel::PackedMatrix w_ih, w_hh;
  torch::Tensor w_ih_t, b_ih, b_hh;
  bool fused() const { return w_ih_t.defined(); }
};
ProjectedWeights pack_projected(const torch::Tensor& w_ih, const torch::Tensor& w_hh,
                                const torch::Tensor& b_ih, const torch::Tensor& b_hh) {
  auto packed_hh = packed_recurrent_weight(w_hh);
  TORCH_CHECK(packed_hh, "zoo: the GRU's projected steps need the packed kernels (projected_fits)");
  const auto wi = w_ih.detach().contiguous();
  const int64_t I = wi.size(1), H = w_hh.size(1);
  ProjectedWeights w;
  if (!packed_hh->bf16 && I <= kFusedInputs)
    w.w_ih_t = wi.t().contiguous();  // [I, 3H]
  else
    w.w_ih = kernel::pack_matrix(wi.data_ptr<float>(), I, 3 * H, 1, I, packed_hh->bf16);
  w.w_hh = std::move(*packed_hh);
  w.b_ih = b_ih.detach().contiguous(), w.b_hh = b_hh.detach().contiguous();
  return w;
}

// Step t of the GRU over x [R, T, I] (contiguous float): each block of rows'
// inputs projected (x_t W_ih^T, into a block the step reads from cache, or
// in the gate pass for a narrow input), then stepped from h_in [R, H] into
// out [R, H]; r, z, n, gh_n + b_hh_n into keep [R, 4H] when given (for the
// backward). h_in null: a zero state (the first step).
void projected_step(const torch::Tensor& x, int64_t t, const ProjectedWeights& w, const float* h_in,
                    float* out, float* keep) {
  const int64_t R = x.size(0), T = x.size(1), I = x.size(2), H = w.w_hh.n / 3;
  const float* x_t = x.data_ptr<float>() + t * I;  // rows T I apart
  at::parallel_for(0, R, kernel::rows_per_task(6 * H * (H + I)), [&](int64_t b, int64_t e) {
    std::vector<float> gi(w.fused() ? 0 : static_cast<std::size_t>(kBlock * 3 * H));  // x_t W_ih^T
    for (int64_t r0 = b; r0 < e; r0 += kBlock) {
      const int64_t rows = std::min(kBlock, e - r0);
      kernel::GruRows g;
      g.rows = rows, g.hidden = H;
      if (w.fused()) {
        g.x = x_t + r0 * T * I, g.x_stride = T * I, g.inputs = I;
        g.w_ih_t = w.w_ih_t.data_ptr<float>();
      } else {
        kernel::packed_gemm(x_t + r0 * T * I, T * I, w.w_ih, gi.data(), 3 * H, false, 0, rows);
        g.gi = gi.data(), g.gi_stride = 3 * H;
      }
      g.b_ih = w.b_ih.data_ptr<float>(), g.b_hh = w.b_hh.data_ptr<float>();
      if (h_in) g.h = h_in + r0 * H, g.h_stride = H;
      g.out = out + r0 * H, g.out_stride = H;
      if (keep) g.saved = keep + r0 * 4 * H, g.saved_stride = 4 * H;
      kernel::gru_rows_packed(g, w.w_hh, 0, rows);
    }
  });
}

struct GruProjected : torch::autograd::Function<GruProjected> {
  // x [R, T, I], w_ih [3H, I], w_hh [3H, H], b_ih, b_hh [3H] -> the last state [R, H]
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x_in,
                               const torch::Tensor& w_ih, const torch::Tensor& w_hh,
                               const torch::Tensor& b_ih, const torch::Tensor& b_hh) {
    // x and w_hh give op profiles the node's shapes and FLOPs.
    RECORD_FUNCTION("zoo::gru_projected", std::vector<c10::IValue>({x_in, w_hh}));
    const auto x = x_in.contiguous();
    const int64_t R = x.size(0), T = x.size(1), H = w_hh.size(1);
    const auto w = pack_projected(w_ih, w_hh, b_ih, b_hh);
    auto opts = x.options();
    auto hs = torch::empty({T, R, H}, opts);
    auto saved = torch::empty({T, R, 4 * H}, opts);  // r, z, n, gh_n + b_hh_n
    SerialWhenSmall serial(R * 3 * H);
    for (int64_t t = 0; t < T; ++t)
      projected_step(x, t, w, t > 0 ? hs[t - 1].data_ptr<float>() : nullptr,
                     hs[t].data_ptr<float>(), saved[t].data_ptr<float>());
    ctx->save_for_backward({x, w_ih, w_hh, hs, saved});
    return hs[T - 1].clone();
  }

  // d last [R, H] -> d x, d w_ih, d w_hh, d b_ih, d b_hh
  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    const auto v = ctx->get_saved_variables();
    RECORD_FUNCTION("zoo::gru_projected_backward", std::vector<c10::IValue>({v[0], v[2]}));
    c10::impl::ExcludeDispatchKeyGuard float_products(c10::DispatchKey::AutocastCPU);
    const auto &x = v[0], &hs = v[3], &saved = v[4];
    const auto w_ih = v[1].contiguous(), w_hh = v[2].contiguous();
    const int64_t T = hs.size(0), R = hs.size(1), H = hs.size(2), I = x.size(2);
    auto opts = hs.options();
    const bool want_x = ctx->needs_input_grad(0);
    auto dx = want_x ? torch::empty({R, T, I}, opts) : torch::Tensor();
    torch::Tensor next_carry[2] = {torch::empty({R, H}, opts), torch::empty({R, H}, opts)};
    const auto h0 = torch::zeros({R, H}, opts);
    // d h_{t-1} += dgh W_hh (B = W_hh [3H, H] as stored); d x_t = dgi W_ih:
    // packed for a wide input, one dot product a value for a narrow one
    // (RHINO's second stage: I = 3), from W_ih^T's rows.
    const auto packed_hh = kernel::pack_matrix(w_hh.data_ptr<float>(), 3 * H, H, H, 1, false);
    const bool narrow = I <= 16;
    const auto w_ih_t = w_ih.t().contiguous();  // [I, 3H]
    const auto packed_ih = narrow
                               ? kernel::PackedMatrix()
                               : kernel::pack_matrix(w_ih.data_ptr<float>(), 3 * H, I, I, 1, false);
    torch::Tensor carry = grads[0].to(torch::kFloat).contiguous();  // d last [R, H]
    SerialWhenSmall serial(R * 3 * H);
    const int threads = at::get_num_threads();
    GradientSums sums(threads, I, H, opts);
    BackwardStep s;
    s.T = T, s.I = I, s.H = H, s.w_hh = &packed_hh;
    if (narrow)
      s.w_ih_t = w_ih_t.data_ptr<float>();
    else
      s.w_ih = &packed_ih;
    for (int64_t t = T - 1; t >= 0; --t) {
      auto& next = next_carry[t % 2];  // d h_{t-1}
      s.carry = carry.data_ptr<float>(), s.next = next.data_ptr<float>();
      s.saved = saved[t].data_ptr<float>();
      s.h_prev = (t > 0 ? hs[t - 1] : h0).data_ptr<float>();
      s.first = t == 0;
      s.x_t = x.data_ptr<float>() + t * I;
      s.dx_t = want_x ? dx.data_ptr<float>() + t * I : nullptr;
      at::parallel_for(0, R, kernel::rows_per_task(16 * H * (H + I)), [&](int64_t b, int64_t e) {
        // One chunk a thread (ATen's OpenMP loop), so each sums into its own copy.
        const int tid = at::get_thread_num();
        TORCH_CHECK(tid < threads, "zoo: GRU backward ran on more threads than it counted");
        backward_rows(s, sums, tid, b, e);
      });
      carry = next;
    }
    auto dw_hh = sums.w_hh[0], dw_ih_t = sums.w_ih_t[0], bias = sums.bias[0];
    for (int i = 1; i < threads; ++i)
      dw_hh += sums.w_hh[i], dw_ih_t += sums.w_ih_t[i], bias += sums.bias[i];
    auto db_ih = bias.narrow(0, 0, 3 * H);                                          // [3H]
    auto db_hh = torch::cat({bias.narrow(0, 0, 2 * H), bias.narrow(0, 3 * H, H)});  // [3H]
    return {dx, dw_ih_t.t().contiguous(), dw_hh, db_ih, db_hh};
  }
};

}  // namespace

bool projected_fits(const torch::Tensor& x, const std::vector<torch::Tensor>& w) {
  auto float_cpu = [](const torch::Tensor& t) {
    return t.defined() && t.device().is_cpu() && t.scalar_type() == torch::kFloat;
  };
  if (x.dim() != 3 || x.size(0) == 0 || x.size(1) == 0 || w.size() != 4 || !float_cpu(x))
    return false;
  for (const auto& t : w)
    if (!float_cpu(t)) return false;
  const int64_t H = w[1].dim() == 2 ? w[1].size(1) : 0, I = x.size(2);
  return w[0].dim() == 2 && w[0].size(0) == 3 * H && w[0].size(1) == I && w[2].numel() == 3 * H &&
         w[3].numel() == 3 * H && packed_recurrent_fits(w[1]);
}

torch::Tensor gru_projected_last(const torch::Tensor& x, const std::vector<torch::Tensor>& w) {
  return GruProjected::apply(x, w[0], w[1], w[2], w[3]);
}

torch::Tensor gru_projected_inference(const torch::Tensor& x_in,
                                      const std::vector<torch::Tensor>& w) {
  RECORD_FUNCTION("zoo::gru_projected", std::vector<c10::IValue>({x_in, w[1]}));
  const auto x = x_in.contiguous();
  const int64_t R = x.size(0), T = x.size(1), H = w[1].size(1);
  const auto packed = pack_projected(w[0], w[1], w[2], w[3]);
  torch::Tensor states[2] = {torch::empty({R, H}, x.options()), torch::empty({R, H}, x.options())};
  SerialWhenSmall serial(R * 3 * H);
  for (int64_t t = 0; t < T; ++t)  // from states[t % 2] (zeros at t = 0) into the other
    projected_step(x, t, packed, t > 0 ? states[t % 2].data_ptr<float>() : nullptr,
                   states[(t + 1) % 2].data_ptr<float>(), nullptr);
  return states[T % 2];  // [R, H]
}

}  // namespace zoo::nn::internal
