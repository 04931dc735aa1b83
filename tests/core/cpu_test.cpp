// ZOO_CPU_FEATURES and ZOO_KERNELS (zoo/cpu.h): bad values are refused
// naming the variable, the AVX2 cap turns the AVX-512 paths off, and every
// path of a GRU step gives the same numbers.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <string>

#include <zoo/cpu.h>
#include <zoo/error.h>
#include <zoo/nn/gru.h>
#include <zoo/nn/linear.h>
#include <zoo/precision.h>

#include "../../core/src/nn/packed_gemm.h"
#include "ops_run.h"

namespace {

// Each test starts and ends with both variables unset (and read again).
class CpuFeatures : public ::testing::Test {
 protected:
  void SetUp() override { clear(); }
  void TearDown() override {
    clear();
    unsetenv("ATEN_CPU_CAPABILITY");
    unsetenv("ONEDNN_MAX_CPU_ISA");
    unsetenv("DNNL_MAX_CPU_ISA");
  }
  static void clear() {
    unsetenv("ZOO_CPU_FEATURES");
    unsetenv("ZOO_KERNELS");
    zoo::cpu::reload();
  }
  static void set(const char* name, const char* value) {
    setenv(name, value, 1);
    zoo::cpu::reload();
  }
  static bool native_avx512() {
    zoo::cpu::reload();
    return zoo::cpu::features().isa == zoo::cpu::Isa::kAvx512;
  }
};

std::string error_of(const char* name, const char* value) {
  setenv(name, value, 1);
  try {
    zoo::cpu::reload();
  } catch (const zoo::Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(CpuFeatures, BadValuesAreRefusedNamingTheVariableAndValue) {
  const std::string isa = error_of("ZOO_CPU_FEATURES", "avx3");
  EXPECT_NE(isa.find("ZOO_CPU_FEATURES"), std::string::npos) << isa;
  EXPECT_NE(isa.find("\"avx3\""), std::string::npos) << isa;
  EXPECT_NE(isa.find("\"avx2\""), std::string::npos) << isa;  // what it expected
  unsetenv("ZOO_CPU_FEATURES");
  const std::string kernels = error_of("ZOO_KERNELS", "cudnn");
  EXPECT_NE(kernels.find("ZOO_KERNELS"), std::string::npos) << kernels;
  EXPECT_NE(kernels.find("\"cudnn\""), std::string::npos) << kernels;
}

TEST_F(CpuFeatures, Avx2CapTurnsOffTheAvx512PathsOnly) {
  if (!native_avx512()) GTEST_SKIP() << "no AVX-512 to cap";
  ASSERT_TRUE(zoo::nn::kernel::packed_products_supported(false));
  set("ZOO_CPU_FEATURES", "avx2");
  EXPECT_EQ(zoo::cpu::features().isa, zoo::cpu::Isa::kAvx2);
  EXPECT_FALSE(zoo::nn::kernel::packed_products_supported(false));
  EXPECT_FALSE(zoo::nn::kernel::packed_products_supported(true));
  EXPECT_FALSE(zoo::cpu_has_bf16());
  EXPECT_TRUE(zoo::cpu::features().zoo_kernels);
  set("ZOO_CPU_FEATURES", "native");
  EXPECT_TRUE(zoo::nn::kernel::packed_products_supported(false));
}

TEST_F(CpuFeatures, ApplyEnvironmentCapsLibrariesUnlessTheUserDid) {
  setenv("ZOO_CPU_FEATURES", "avx2", 1);
  setenv("DNNL_MAX_CPU_ISA", "SSE41", 1);  // the user's own cap stays
  zoo::cpu::apply_environment();
  EXPECT_STREQ(std::getenv("ATEN_CPU_CAPABILITY"), "avx2");
  EXPECT_STREQ(std::getenv("ONEDNN_MAX_CPU_ISA"), "AVX2");
  EXPECT_STREQ(std::getenv("DNNL_MAX_CPU_ISA"), "SSE41");
}

// A GRU of hidden 32 over 6 steps at inference (input 24: step by step,
// on packed products where AVX-512 is on) under each setting: the ops it
// ran and its last state.
struct Step {
  std::set<std::string> ops;
  torch::Tensor out;
};
Step gru_step() {
  torch::manual_seed(5);
  torch::nn::GRU gru(torch::nn::GRUOptions(24, 32).batch_first(true));
  auto x = torch::randn({64, 6, 24});
  torch::NoGradGuard no_grad;
  Step s;
  s.ops = zoo::testing::ops_run([&] { s.out = zoo::nn::gru_last_hidden(*gru, x); });
  return s;
}

// A layer's product: oneDNN's, or LibTorch's under ZOO_KERNELS=torch.
TEST_F(CpuFeatures, TorchKernelsTakeLayersOffOneDnn) {
  torch::manual_seed(6);
  torch::nn::Linear layer(64, 130);
  auto x = torch::randn({100, 64});
  torch::NoGradGuard no_grad;
  torch::Tensor ours, theirs;
  const auto ops = zoo::testing::ops_run([&] { ours = zoo::nn::linear(*layer, x); });
  EXPECT_TRUE(ops.count("zoo::onednn_mm"));
  set("ZOO_KERNELS", "torch");
  const auto torch_ops = zoo::testing::ops_run([&] { theirs = zoo::nn::linear(*layer, x); });
  EXPECT_FALSE(torch_ops.count("zoo::onednn_mm"));
  EXPECT_TRUE(theirs.equal(layer(x)));
  EXPECT_TRUE(torch::allclose(ours, theirs, 1e-5, 1e-5));
}

TEST_F(CpuFeatures, EveryPathGivesTheSameGruStep) {
  const Step native = gru_step();
  set("ZOO_KERNELS", "torch");
  const Step torch_only = gru_step();
  for (const auto& op : torch_only.ops)
    EXPECT_NE(op.rfind("zoo::", 0), 0u) << "a zoo kernel ran under ZOO_KERNELS=torch: " << op;
  EXPECT_TRUE(torch::allclose(native.out, torch_only.out, 1e-5, 1e-5));
  if (!native_avx512()) return;
  EXPECT_TRUE(native.ops.count("zoo::gru_packed_step")) << "AVX-512: the packed step";
  set("ZOO_KERNELS", "zoo");
  set("ZOO_CPU_FEATURES", "avx2");
  const Step avx2 = gru_step();
  EXPECT_FALSE(avx2.ops.count("zoo::gru_packed_step"));
  EXPECT_TRUE(avx2.ops.count("zoo::gru_cell")) << "AVX2: the fused gates on LibTorch's products";
  EXPECT_TRUE(torch::allclose(native.out, avx2.out, 1e-5, 1e-5));
}

}  // namespace
