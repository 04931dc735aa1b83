// The CUDA path (issue 21): where LibTorch has CUDA and a GPU is visible,
// a model trains with --device cuda, its checkpoint scores the same on the
// GPU and on the CPU, and zoo bench times the GPU. Elsewhere skipped
// (`zoo plugins --device cuda` says whether CUDA is there, so this file
// needs no torch header).
#include <gtest/gtest.h>

#include <zoo/json.h>

#include "cli_runner.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::Tiny;

namespace {

bool cuda_available() {
  return zoo::test::run_zoo("plugins --device cuda --quiet").code == 0;
}

double rmse_at(const std::string& json, const std::string& h) {
  return zoo::parse_json(json, "eval").at("rmse", "eval").at(h, "eval").number;
}

}  // namespace

TEST(Cuda, TrainEvaluateAndBenchOnTheGpu) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device, or a CPU-only LibTorch";
  Tiny t;
  const fs::path out = t.dir.path / "gpu";
  auto trained = t.zoo("train " + t.vlstm.string() + " --data " + t.dataset.string() + " --out " +
                       out.string() + " --device cuda");
  ASSERT_EQ(trained.code, 0) << trained.err;
  const std::string eval = "eval " + t.vlstm.string() + " --data " + t.dataset.string() +
                           " --checkpoint " + (out / "checkpoint" / "best.pt").string() + " --json";
  auto gpu = t.zoo(eval + " --device cuda"), cpu = t.zoo(eval);
  ASSERT_EQ(gpu.code, 0) << gpu.err;
  ASSERT_EQ(cpu.code, 0) << cpu.err;
  for (const char* h : {"10", "50"})  // float sums in another order, nothing more
    EXPECT_NEAR(rmse_at(gpu.out, h), rmse_at(cpu.out, h), 1e-4 * rmse_at(cpu.out, h)) << h;
  auto bench = t.zoo("bench " + t.vlstm.string() + " --device cuda --batch 1,8 --json");
  ASSERT_EQ(bench.code, 0) << bench.err;
  EXPECT_EQ(zoo::parse_json(bench.out, "bench").at("device", "bench").string, "cuda");
}
