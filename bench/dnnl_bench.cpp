// oneDNN beside zoo's hand-written kernels (core/src/nn/packed_gemm.h) at
// the shapes zoo's models run: the table of docs/kernels.md comes from it.
//   build/bench/zoo_dnnl_bench [--threads N] [--benchmark_filter=...]
// Both sides get their best case: the weight packed once before the loop
// (oneDNN: weights in the layout its primitive asks for, format_tag::any,
// reordered once), the primitive made once. bf16: zoo's kernels read fp32
// rows and round them to bf16 inside; oneDNN's matmul wants bf16 rows, so
// its figure includes a reorder of A to bf16 (dnnl_bf16) or not
// (dnnl_bf16_rows_ready: activations already bf16). Products accumulate in
// fp32 on both sides; C is fp32.
// Reported counter: GFLOP/s (2 m k n a product; the GRU step: 2 R (I + H) 3H).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <ATen/Parallel.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <dnnl.hpp>

#include "../core/src/nn/onednn_matmul.h"
#include "../core/src/nn/packed_gemm.h"
#include "zoo/cpu.h"

namespace {

using dt = dnnl::memory::data_type;
using tag = dnnl::memory::format_tag;
namespace kz = zoo::nn::kernel;

dnnl::engine& engine() {
  static dnnl::engine e(dnnl::engine::kind::cpu, 0);
  return e;
}

void set_rate(benchmark::State& state, double flops) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(1e-9 * flops, benchmark::Counter::kIsIterationInvariantRate);
}

bool zoo_kernels(benchmark::State& state, bool bf16) {
  if (kz::packed_products_supported(bf16)) return true;
  state.SkipWithError("this CPU has no AVX-512 (BF16)");
  return false;
}

// Forward: C [m, n] = A [m, k] W^T (oneDNN: + bias, inside its product), W [n, k] row-major (a
// layer's weight as torch stores it).
void zoo_forward(benchmark::State& state, bool bf16, bool pack_each_call = false) {
  if (!zoo_kernels(state, bf16)) return;
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}), w = torch::randn({n, k});
  auto c = torch::empty({m, n});
  auto b = kz::pack_matrix(w.data_ptr<float>(), k, n, 1, k, bf16);
  for (auto _ : state) {
    if (pack_each_call) b = kz::pack_matrix(w.data_ptr<float>(), k, n, 1, k, bf16);
    at::parallel_for(0, m, kz::rows_per_task(2 * k * n), [&](int64_t begin, int64_t end) {
      kz::packed_gemm(a.data_ptr<float>(), k, b, c.data_ptr<float>(), n, false, begin, end);
    });
    benchmark::DoNotOptimize(c.data_ptr());
  }
  set_rate(state, 2.0 * m * k * n);
}

// plain: W read in place at every call (layout "ba", no reorder), as a
// layer whose weight changes at every step (training) would be.
void dnnl_forward(benchmark::State& state, bool bf16, bool convert_rows, bool plain = false) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  const dt in = bf16 ? dt::bf16 : dt::f32;
  auto& eng = engine();
  dnnl::stream s(eng);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), bias = torch::randn({n});
  auto c = torch::empty({m, n});
  dnnl::memory::desc a_md({m, k}, in, tag::ab), w_md({k, n}, in, plain ? tag::ba : tag::any),
      bias_md({1, n}, dt::f32, tag::ab), c_md({m, n}, dt::f32, tag::ab);
  dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(a_md, w_md, bias_md, c_md), eng);
  dnnl::matmul product(pd);
  // W^T [k, n] is W's memory read as layout "ba".
  dnnl::memory w_user({{k, n}, dt::f32, tag::ba}, eng, w.data_ptr<float>());
  dnnl::memory w_packed = plain ? w_user : dnnl::memory(pd.weights_desc(), eng);
  if (!plain) dnnl::reorder(w_user, w_packed).execute(s, w_user, w_packed);
  dnnl::memory a_f32({{m, k}, dt::f32, tag::ab}, eng, a.data_ptr<float>());
  dnnl::memory a_in = bf16 ? dnnl::memory(a_md, eng) : a_f32;
  dnnl::reorder to_bf16;
  if (bf16) {
    to_bf16 = dnnl::reorder(a_f32, a_in);
    to_bf16.execute(s, a_f32, a_in);
  }
  dnnl::memory bias_m(bias_md, eng, bias.data_ptr<float>()), c_m(c_md, eng, c.data_ptr<float>());
  for (auto _ : state) {
    if (bf16 && convert_rows) to_bf16.execute(s, a_f32, a_in);
    product.execute(s, {{DNNL_ARG_SRC, a_in},
                        {DNNL_ARG_WEIGHTS, w_packed},
                        {DNNL_ARG_BIAS, bias_m},
                        {DNNL_ARG_DST, c_m}});
    s.wait();
    benchmark::DoNotOptimize(c.data_ptr());
  }
  state.SetLabel(pd.impl_info_str());
  set_rate(state, 2.0 * m * k * n);
}

// Backward of the same layer, for training: dA [m, k] = dC [m, n] W, and
// dW [n, k] += dC^T A (zoo: packed W for the first, sum_outer_products for
// the second, as zoo::nn::linear's backward). fp32.
void zoo_backward(benchmark::State& state) {
  if (!zoo_kernels(state, false)) return;
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), dc = torch::randn({m, n});
  auto da = torch::empty({m, k}), dw = torch::zeros({n, k});
  const auto wp = kz::pack_matrix(w.data_ptr<float>(), n, k, k, 1, false);
  for (auto _ : state) {
    at::parallel_for(0, m, kz::rows_per_task(2 * k * n), [&](int64_t begin, int64_t end) {
      kz::packed_gemm(dc.data_ptr<float>(), n, wp, da.data_ptr<float>(), k, false, begin, end);
    });
    kz::sum_outer_products(dc.data_ptr<float>(), n, a.data_ptr<float>(), k, m, n, k,
                           dw.data_ptr<float>(), k);
    benchmark::DoNotOptimize(dw.data_ptr());
  }
  set_rate(state, 4.0 * m * k * n);
}

void dnnl_backward(benchmark::State& state) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto& eng = engine();
  dnnl::stream s(eng);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), dc = torch::randn({m, n});
  auto da = torch::empty({m, k}), dw = torch::zeros({n, k});
  // dA = dC W: W [n, k] as weights in the primitive's layout.
  dnnl::memory::desc dc_md({m, n}, dt::f32, tag::ab), w_md({n, k}, dt::f32, tag::any),
      da_md({m, k}, dt::f32, tag::ab);
  dnnl::matmul::primitive_desc data_pd(dnnl::matmul::desc(dc_md, w_md, da_md), eng);
  dnnl::matmul data_product(data_pd);
  dnnl::memory w_user({{n, k}, dt::f32, tag::ab}, eng, w.data_ptr<float>());
  dnnl::memory w_packed(data_pd.weights_desc(), eng);
  dnnl::reorder(w_user, w_packed).execute(s, w_user, w_packed);
  // dW = dC^T A: dC read transposed ([n, m] as "ba"), accumulated (sum post-op).
  dnnl::memory::desc dct_md({n, m}, dt::f32, tag::ba), a_md({m, k}, dt::f32, tag::ab),
      dw_md({n, k}, dt::f32, tag::ab);
  dnnl::post_ops accumulate;
  accumulate.append_sum(1.0f);
  dnnl::primitive_attr attr;
  attr.set_post_ops(accumulate);
  dnnl::matmul::primitive_desc weight_pd(dnnl::matmul::desc(dct_md, a_md, dw_md), attr, eng);
  dnnl::matmul weight_product(weight_pd);
  dnnl::memory dc_m(dc_md, eng, dc.data_ptr<float>()), dct_m(dct_md, eng, dc.data_ptr<float>());
  dnnl::memory da_m(da_md, eng, da.data_ptr<float>()), a_m(a_md, eng, a.data_ptr<float>());
  dnnl::memory dw_m(dw_md, eng, dw.data_ptr<float>());
  for (auto _ : state) {
    data_product.execute(
        s, {{DNNL_ARG_SRC, dc_m}, {DNNL_ARG_WEIGHTS, w_packed}, {DNNL_ARG_DST, da_m}});
    weight_product.execute(s,
                           {{DNNL_ARG_SRC, dct_m}, {DNNL_ARG_WEIGHTS, a_m}, {DNNL_ARG_DST, dw_m}});
    s.wait();
    benchmark::DoNotOptimize(dw.data_ptr());
  }
  state.SetLabel(weight_pd.impl_info_str());
  set_rate(state, 4.0 * m * k * n);
}

// One GRU step of R rows, input I = H (torch's GRU, linear before reset):
// zoo: gi = x W_ih^T by packed_gemm (b_ih added in the gate pass), then gru_rows_packed
// (h W_hh^T and the gates in one sweep); oneDNN: lbr_gru_forward, T = 1.
void zoo_gru_step(benchmark::State& state, bool bf16) {
  if (!zoo_kernels(state, bf16)) return;
  const int64_t R = state.range(0), H = state.range(1), I = H;
  auto x = torch::randn({R, I}), h = torch::randn({R, H}), out = torch::empty({R, H});
  auto w_ih = torch::randn({3 * H, I}) * 0.1, w_hh = torch::randn({3 * H, H}) * 0.1;
  auto b_ih = torch::randn({3 * H}), b_hh = torch::randn({3 * H}), gi = torch::empty({R, 3 * H});
  const auto wi = kz::pack_matrix(w_ih.data_ptr<float>(), I, 3 * H, 1, I, bf16);
  const auto wh = kz::pack_gru_weight(w_hh.data_ptr<float>(), H, bf16);
  kz::GruRows g;
  g.rows = R, g.hidden = H, g.gi = gi.data_ptr<float>(), g.gi_stride = 3 * H;
  g.b_ih = b_ih.data_ptr<float>(), g.b_hh = b_hh.data_ptr<float>();
  g.h = h.data_ptr<float>(), g.h_stride = H;
  g.out = out.data_ptr<float>(), g.out_stride = H;
  const int64_t grain = kz::rows_per_task(6 * H * (I + H));
  for (auto _ : state) {
    at::parallel_for(0, R, grain, [&](int64_t begin, int64_t end) {
      kz::packed_gemm(x.data_ptr<float>(), I, wi, gi.data_ptr<float>(), 3 * H, false, begin, end);
      kz::gru_rows_packed(g, wh, begin, end);
    });
    benchmark::DoNotOptimize(out.data_ptr());
  }
  set_rate(state, 6.0 * R * H * (I + H));
}

void dnnl_gru_step(benchmark::State& state, bool bf16) {
  const int64_t R = state.range(0), H = state.range(1), I = H;
  const dt in = bf16 ? dt::bf16 : dt::f32;
  auto& eng = engine();
  dnnl::stream s(eng);
  dnnl::memory::desc x_md({1, R, I}, in, tag::tnc), h_md({1, 1, R, H}, in, tag::ldnc),
      wi_md({1, 1, I, 3, H}, in, tag::any), wh_md({1, 1, H, 3, H}, in, tag::any),
      b_md({1, 1, 4, H}, dt::f32, tag::ldgo), out_md({1, R, H}, in, tag::tnc);
  dnnl::lbr_gru_forward::desc d(dnnl::prop_kind::forward_inference,
                                dnnl::rnn_direction::unidirectional_left2right, x_md, h_md, wi_md,
                                wh_md, b_md, out_md, dnnl::memory::desc());
  dnnl::lbr_gru_forward::primitive_desc pd(d, eng);
  dnnl::lbr_gru_forward step(pd);
  // Weights from torch's layout ([3H, I], gates r, z, n) to oneDNN's ldigo
  // with gates u (z), r, n (oneDNN's GRU order), once.
  auto w_ih = torch::randn({3 * H, I}) * 0.1, w_hh = torch::randn({3 * H, H}) * 0.1;
  auto to_ldigo = [&](const torch::Tensor& w, int64_t in_ch) {
    auto g = w.view({3, H, in_ch});
    return torch::stack({g[1], g[0], g[2]}).permute({2, 0, 1}).contiguous();  // [in, 3, H]
  };
  auto wi = to_ldigo(w_ih, I), wh = to_ldigo(w_hh, H);
  auto make_packed = [&](const torch::Tensor& w, int64_t in_ch, const dnnl::memory::desc& want) {
    dnnl::memory user({{1, 1, in_ch, 3, H}, dt::f32, tag::ldigo}, eng, w.data_ptr<float>());
    dnnl::memory packed(want, eng);
    dnnl::reorder(user, packed).execute(s, user, packed);
    return packed;
  };
  auto wi_m = make_packed(wi, I, pd.weights_layer_desc());
  auto wh_m = make_packed(wh, H, pd.weights_iter_desc());
  auto bias = torch::randn({4, H});
  dnnl::memory b_m(b_md, eng, bias.data_ptr<float>());
  dnnl::memory x_m(x_md, eng), h_m(h_md, eng), out_m(out_md, eng);
  dnnl::memory ws(pd.workspace_desc(), eng), scratch(pd.scratchpad_desc(), eng);
  for (auto _ : state) {
    step.execute(s, {{DNNL_ARG_SRC_LAYER, x_m},
                     {DNNL_ARG_SRC_ITER, h_m},
                     {DNNL_ARG_WEIGHTS_LAYER, wi_m},
                     {DNNL_ARG_WEIGHTS_ITER, wh_m},
                     {DNNL_ARG_BIAS, b_m},
                     {DNNL_ARG_DST_LAYER, out_m},
                     {DNNL_ARG_WORKSPACE, ws},
                     {DNNL_ARG_SCRATCHPAD, scratch}});
    s.wait();
    benchmark::DoNotOptimize(out_m.get_data_handle());
  }
  state.SetLabel(pd.impl_info_str());
  set_rate(state, 6.0 * R * H * (I + H));
}

// The GRU backward's two products a block of kGruBlock rows at a time, as
// gru_projected.cpp runs them while the block is in a thread's cache:
// d h_{t-1} [48, H] += dgh [48, 3H] W_hh [3H, H], and the thread's own
// dW_hh [3H, H] += dgh^T h_{t-1}. zoo: packed_gemm and sum_outer_products;
// oneDNN: a matmul primitive each, accumulating (sum post-op), made once,
// W_hh reordered once, run on each OpenMP thread with its own stream and
// scratchpad. fp32; R a multiple of 48 (blocks of the whole rows, shared
// by both).
constexpr int64_t kGruBlock = 48;

void zoo_gru_backward_blocks(benchmark::State& state) {
  if (!zoo_kernels(state, false)) return;
  const int64_t R = state.range(0), H = state.range(1), G = 3 * H;
  auto dgh = torch::randn({R, G}), h = torch::randn({R, H}), next = torch::zeros({R, H});
  auto w_hh = torch::randn({G, H});
  const auto wp = kz::pack_matrix(w_hh.data_ptr<float>(), G, H, H, 1, false);
  auto sums = torch::zeros({at::get_num_threads(), G, H});
  for (auto _ : state) {
    at::parallel_for(0, R / kGruBlock, 1, [&](int64_t b, int64_t e) {
      float* sum = sums[at::get_thread_num()].data_ptr<float>();
      for (int64_t r0 = b * kGruBlock; r0 < e * kGruBlock; r0 += kGruBlock) {
        const float* d = dgh.data_ptr<float>() + r0 * G;
        kz::packed_gemm(d, G, wp, next.data_ptr<float>() + r0 * H, H, true, 0, kGruBlock);
        kz::sum_outer_products(d, G, h.data_ptr<float>() + r0 * H, H, kGruBlock, G, H, sum, H);
      }
    });
    benchmark::DoNotOptimize(sums.data_ptr());
  }
  set_rate(state, 4.0 * R * G * H);
}

void dnnl_gru_backward_blocks(benchmark::State& state) {
  const int64_t R = state.range(0), H = state.range(1), G = 3 * H, B = kGruBlock;
  auto& eng = engine();
  auto dgh = torch::randn({R, G}), h = torch::randn({R, H}), next = torch::zeros({R, H});
  auto w_hh = torch::randn({G, H});
  const int threads = at::get_num_threads();
  auto sums = torch::zeros({threads, G, H});
  dnnl::post_ops accumulate;
  accumulate.append_sum(1.0f);
  dnnl::primitive_attr attr;
  attr.set_post_ops(accumulate);
  // The caller's scratchpads, one a thread: with oneDNN's own the same
  // calls ran 1.8x slower (docs/kernels.md).
  attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  const dnnl::memory::desc dgh_md({B, G}, dt::f32, tag::ab), dght_md({G, B}, dt::f32, tag::ba),
      w_md({G, H}, dt::f32, tag::any), rows_md({B, H}, dt::f32, tag::ab),
      sum_md({G, H}, dt::f32, tag::ab);
  dnnl::matmul::primitive_desc data_pd(dnnl::matmul::desc(dgh_md, w_md, rows_md), attr, eng);
  dnnl::matmul::primitive_desc weight_pd(dnnl::matmul::desc(dght_md, rows_md, sum_md), attr, eng);
  dnnl::matmul data_product(data_pd), weight_product(weight_pd);
  dnnl::stream once(eng);
  dnnl::memory w_user({{G, H}, dt::f32, tag::ab}, eng, w_hh.data_ptr<float>());
  dnnl::memory w_packed(data_pd.weights_desc(), eng);
  dnnl::reorder(w_user, w_packed).execute(once, w_user, w_packed);
  once.wait();
  // Per thread: a stream, and memory objects whose data handles move block by block.
  struct Thread {
    dnnl::stream s;
    dnnl::memory dgh, dght, h, next, sum, data_scratch, weight_scratch;
  };
  std::vector<Thread> t;
  for (int i = 0; i < threads; ++i)
    t.push_back({dnnl::stream(eng), dnnl::memory(dgh_md, eng, nullptr),
                 dnnl::memory(dght_md, eng, nullptr), dnnl::memory(rows_md, eng, nullptr),
                 dnnl::memory(rows_md, eng, nullptr),
                 dnnl::memory(sum_md, eng, sums[i].data_ptr<float>()),
                 dnnl::memory(data_pd.scratchpad_desc(), eng),
                 dnnl::memory(weight_pd.scratchpad_desc(), eng)});
  for (auto _ : state) {
    at::parallel_for(0, R / B, 1, [&](int64_t b, int64_t e) {
      Thread& m = t[at::get_thread_num()];
      for (int64_t r0 = b * B; r0 < e * B; r0 += B) {
        float* d = dgh.data_ptr<float>() + r0 * G;
        m.dgh.set_data_handle(d), m.dght.set_data_handle(d);
        m.h.set_data_handle(h.data_ptr<float>() + r0 * H);
        m.next.set_data_handle(next.data_ptr<float>() + r0 * H);
        data_product.execute(m.s, {{DNNL_ARG_SRC, m.dgh},
                                   {DNNL_ARG_WEIGHTS, w_packed},
                                   {DNNL_ARG_DST, m.next},
                                   {DNNL_ARG_SCRATCHPAD, m.data_scratch}});
        weight_product.execute(m.s, {{DNNL_ARG_SRC, m.dght},
                                     {DNNL_ARG_WEIGHTS, m.h},
                                     {DNNL_ARG_DST, m.sum},
                                     {DNNL_ARG_SCRATCHPAD, m.weight_scratch}});
      }
      m.s.wait();
    });
    benchmark::DoNotOptimize(sums.data_ptr());
  }
  state.SetLabel(weight_pd.impl_info_str());
  set_rate(state, 4.0 * R * G * H);
}

void zoo_fp32(benchmark::State& s) {
  zoo_forward(s, false);
}
void zoo_bf16(benchmark::State& s) {
  zoo_forward(s, true);
}
void dnnl_fp32(benchmark::State& s) {
  dnnl_forward(s, false, false);
}
// zoo::nn::linear's product as it runs it (core/src/nn/onednn_matmul.h):
// the weight read in place, or reordered at the call from 256 rows.
void zoo_linear_onednn(benchmark::State& state) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), bias = torch::randn({n});
  auto c = torch::empty({m, n});
  zoo::nn::onednn::Product p;
  p.m = m, p.k = k, p.n = n, p.a = a.data_ptr<float>(), p.b = w.data_ptr<float>();
  p.b_layout = zoo::nn::onednn::Layout::kColumns, p.bias = bias.data_ptr<float>();
  p.c = c.data_ptr<float>();
  for (auto _ : state) {
    zoo::nn::onednn::matmul(p);
    benchmark::DoNotOptimize(c.data_ptr());
  }
  set_rate(state, 2.0 * m * k * n);
}
// LibTorch's own product (OpenBLAS for fp32), W^T read in place.
void torch_fp32(benchmark::State& state) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), bias = torch::randn({n});
  auto c = torch::empty({m, n});
  for (auto _ : state) {
    torch::addmm_out(c, bias, a, w.t());
    benchmark::DoNotOptimize(c.data_ptr());
  }
  set_rate(state, 2.0 * m * k * n);
}
void zoo_fp32_pack_each_call(benchmark::State& s) {
  zoo_forward(s, false, true);
}
void dnnl_fp32_plain(benchmark::State& s) {
  dnnl_forward(s, false, false, true);
}
// zoo's dot products (no packing: few rows or n <= 16), as zoo::nn::linear runs them.
void zoo_dot(benchmark::State& state) {
  if (!zoo_kernels(state, false)) return;
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), bias = torch::randn({n});
  auto c = torch::empty({m, n});
  const int64_t per_task = std::max<int64_t>(8, (int64_t{1} << 17) / (2 * m * k));
  for (auto _ : state) {
    at::parallel_for(0, n, per_task, [&](int64_t begin, int64_t end) {
      kz::dot_products(a.data_ptr<float>(), k, w.data_ptr<float>() + begin * k, k,
                       bias.data_ptr<float>() + begin, k, end - begin, c.data_ptr<float>() + begin,
                       n, 0, m);
    });
    benchmark::DoNotOptimize(c.data_ptr());
  }
  set_rate(state, 2.0 * m * k * n);
}
void dnnl_bf16(benchmark::State& s) {
  try {
    dnnl_forward(s, true, true);
  } catch (const dnnl::error& e) {
    s.SkipWithError(e.what());
  }
}
void dnnl_bf16_rows_ready(benchmark::State& s) {
  try {
    dnnl_forward(s, true, false);
  } catch (const dnnl::error& e) {
    s.SkipWithError(e.what());
  }
}
void zoo_gru_fp32(benchmark::State& s) {
  zoo_gru_step(s, false);
}
void zoo_gru_bf16(benchmark::State& s) {
  zoo_gru_step(s, true);
}
void dnnl_gru_fp32(benchmark::State& s) {
  dnnl_gru_step(s, false);
}
void dnnl_gru_bf16(benchmark::State& s) {
  try {
    dnnl_gru_step(s, true);
  } catch (const dnnl::error& e) {  // no bf16 GRU below AVX-512 (ZOO_CPU_FEATURES=avx2)
    s.SkipWithError(e.what());
  }
}

// m x k x n, as zoo_gemm_bench: GIRAFFE's decoder step product at b 64 and
// b 1 (1728 / 27 rows, 128 -> 384), RHINO's second-stage GRU step (11520 /
// 180 rows, 64 -> 192), a per-frame output layer (86400 rows), RHINO's
// feed-forward layers at b 1.
void products(benchmark::internal::Benchmark* b) {
  b->Args({1728, 128, 384})
      ->Args({27, 128, 384})
      ->Args({11520, 64, 192})
      ->Args({180, 64, 192})
      ->Args({86400, 128, 128})
      ->Args({9, 768, 128})
      ->Args({108, 128, 512})
      ->Unit(benchmark::kMicrosecond);
}
// Where zoo::nn::linear takes dot products: a few rows (RHINO's layers at
// b 1) or a narrow output (a per-frame output of 5 values at b 64 / 1).
void few_rows_or_narrow(benchmark::internal::Benchmark* b) {
  b->Args({9, 768, 128})
      ->Args({9, 2048, 128})
      ->Args({12, 256, 64})
      ->Args({86400, 128, 5})
      ->Args({1350, 128, 5})
      ->Unit(benchmark::kMicrosecond);
}
// Rows x hidden of a GRU step: GIRAFFE's decoder (b 64 / 1), RHINO's second stage.
void gru_steps(benchmark::internal::Benchmark* b) {
  b->Args({1728, 128})
      ->Args({27, 128})
      ->Args({11520, 64})
      ->Args({180, 64})
      ->Unit(benchmark::kMicrosecond);
}
// Rows x hidden of the GRU backward: RHINO's second stage at b 64 and b 1,
// GIRAFFE's GRUs at b 64 (rows a multiple of 48).
void gru_backward_blocks(benchmark::internal::Benchmark* b) {
  b->Args({11520, 64})->Args({192, 64})->Args({1728, 128})->Unit(benchmark::kMicrosecond);
}
BENCHMARK(zoo_fp32)->Apply(products);
BENCHMARK(dnnl_fp32)->Apply(products);
BENCHMARK(torch_fp32)->Apply(products);
BENCHMARK(zoo_linear_onednn)->Apply(products);
BENCHMARK(zoo_linear_onednn)->Apply(few_rows_or_narrow);
BENCHMARK(torch_fp32)->Apply(few_rows_or_narrow);
BENCHMARK(zoo_fp32_pack_each_call)->Apply(products);
BENCHMARK(dnnl_fp32_plain)->Apply(products);
BENCHMARK(zoo_dot)->Apply(few_rows_or_narrow);
BENCHMARK(dnnl_fp32)->Apply(few_rows_or_narrow);
BENCHMARK(dnnl_fp32_plain)->Apply(few_rows_or_narrow);
BENCHMARK(zoo_bf16)->Apply(products);
BENCHMARK(dnnl_bf16)->Apply(products);
BENCHMARK(dnnl_bf16_rows_ready)->Apply(products);
BENCHMARK(zoo_backward)->Apply(products);
BENCHMARK(dnnl_backward)->Apply(products);
BENCHMARK(zoo_gru_fp32)->Apply(gru_steps);
BENCHMARK(dnnl_gru_fp32)->Apply(gru_steps);
BENCHMARK(zoo_gru_bf16)->Apply(gru_steps);
BENCHMARK(dnnl_gru_bf16)->Apply(gru_steps);
BENCHMARK(zoo_gru_backward_blocks)->Apply(gru_backward_blocks);
BENCHMARK(dnnl_gru_backward_blocks)->Apply(gru_backward_blocks);

}  // namespace

// --threads N (default 2): LibTorch's intra-op threads and oneDNN's (both OpenMP).
int main(int argc, char** argv) {
  zoo::cpu::apply_environment();  // ZOO_CPU_FEATURES=avx2: the AVX2 paths (zoo/cpu.h)
  int threads = 2;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && i + 1 < argc && std::strcmp(argv[i], "--threads") == 0) {
      threads = std::atoi(argv[++i]);
      continue;
    }
    rest.push_back(argv[i]);
  }
  torch::set_num_threads(threads > 0 ? threads : 1);
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
