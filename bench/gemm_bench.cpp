// The matrix-product throughput this machine reaches with LibTorch's BLAS
// (OpenBLAS for fp32, oneDNN for bf16) and with zoo's packed kernels
// (core/src/nn/packed_gemm.h: the weight packed once, as a GRU's recurrence
// and zoo::nn::linear use it), at the shapes zoo's models run and at a
// large square one: the ceiling each model's profile is held against (zoo
// bench --profile-ops prints a model's FLOPs and GFLOP/s).
//   build/bench/zoo_gemm_bench [--threads N] [--benchmark_filter=...]
// Reported counter: GFLOP/s (2 m k n per product).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <ATen/Parallel.h>

#include <cstdlib>
#include <cstring>

#include "../core/src/nn/packed_gemm.h"
#include "zoo/cpu.h"

namespace {

void product(benchmark::State& state, torch::ScalarType type) {
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}).to(type), b = torch::randn({k, n}).to(type);
  auto bias = torch::randn({n}).to(type);
  auto out = torch::empty({m, n}, a.options());
  for (auto _ : state) {
    torch::addmm_out(out, bias, a, b);
    benchmark::DoNotOptimize(out.data_ptr());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2e-9 * static_cast<double>(m * k * n),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void fp32(benchmark::State& state) {
  product(state, torch::kFloat);
}
void bf16(benchmark::State& state) {
  product(state, torch::kBFloat16);
}

// C = A W^T on a weight packed before the loop (or at every product:
// `each_call`, as zoo::nn::linear does), rows over the threads.
void packed(benchmark::State& state, bool bf16, bool each_call = false) {
  if (!zoo::nn::kernel::packed_products_supported(bf16)) {
    state.SkipWithError("this CPU has no AVX-512 (BF16)");
    return;
  }
  const int64_t m = state.range(0), k = state.range(1), n = state.range(2);
  auto a = torch::randn({m, k}), w = torch::randn({n, k}), out = torch::empty({m, n});
  auto b = zoo::nn::kernel::pack_matrix(w.data_ptr<float>(), k, n, 1, k, bf16);
  for (auto _ : state) {
    if (each_call) b = zoo::nn::kernel::pack_matrix(w.data_ptr<float>(), k, n, 1, k, bf16);
    at::parallel_for(0, m, 48, [&](int64_t begin, int64_t end) {
      zoo::nn::kernel::packed_gemm(a.data_ptr<float>(), k, b, out.data_ptr<float>(), n, false,
                                   begin, end);
    });
    benchmark::DoNotOptimize(out.data_ptr());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2e-9 * static_cast<double>(m * k * n),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
void packed_fp32(benchmark::State& state) {
  packed(state, false);
}
void packed_bf16(benchmark::State& state) {
  packed(state, true);
}
void packed_fp32_each_call(benchmark::State& state) {
  packed(state, false, true);
}

// m x k x n: a large square product; GIRAFFE's decoder step at b 64 (1728
// rows, hidden 128 -> 3 gates); RHINO's second-stage GRU step (11520 rows of
// K 20 x 576 agents, hidden 64); the same at b 1 (27 and 180 rows); a
// per-frame output layer (86400 rows).
void shapes(benchmark::internal::Benchmark* b) {
  b->Args({1024, 1024, 1024})
      ->Args({1728, 128, 384})
      ->Args({11520, 64, 192})
      ->Args({27, 128, 384})
      ->Args({180, 64, 192})
      ->Args({86400, 128, 128})
      ->Unit(benchmark::kMicrosecond);
}
// Feed-forward layers of RHINO at b 1 (9 agents, 27 behaviour nodes, 108
// hyperedge rows, 180 samples): the small products LibTorch runs there.
void small_shapes(benchmark::internal::Benchmark* b) {
  b->Args({9, 768, 128})
      ->Args({9, 2048, 128})
      ->Args({27, 259, 384})
      ->Args({108, 128, 512})
      ->Args({180, 64, 100})
      ->Unit(benchmark::kMicrosecond);
}
BENCHMARK(fp32)->Apply(shapes);
BENCHMARK(bf16)->Apply(shapes);
BENCHMARK(packed_fp32)->Apply(shapes);
BENCHMARK(packed_bf16)->Apply(shapes);
BENCHMARK(fp32)->Apply(small_shapes);
BENCHMARK(packed_fp32)->Apply(small_shapes);
BENCHMARK(packed_fp32_each_call)->Apply(small_shapes);

}  // namespace

// --threads N (default 2): LibTorch's intra-op threads, as zoo bench --threads.
int main(int argc, char** argv) {
  zoo::cpu::apply_environment();  // ZOO_CPU_FEATURES=avx2: the AVX2 paths (zoo/cpu.h)
  int threads = 2;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--threads") == 0) threads = std::atoi(argv[i + 1]);
  torch::set_num_threads(threads > 0 ? threads : 1);
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::strcmp(argv[i], "--threads") == 0) {
      ++i;
      continue;
    }
    rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
