#pragma once
// VanillaLstmModel ("vlstm"): the V-LSTM baseline. Each agent's own history
// goes through an LSTM encoder, an LSTM decoder rolls out the future; no
// agent sees another (no interaction). The torch module, VanillaLstmImpl,
// lives in vlstm.cpp so that this header stays free of torch.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/model.h>
#include <zoo/nn/rollout.h>
#include <zoo/schema.h>

namespace zoo::baselines {

struct VanillaLstmImpl;  // the torch module, defined in vlstm.cpp

class VanillaLstmModel : public Model {
 public:
  // Keys (all optional; README.md has the details): embedding (32),
  // encoder_hidden (64), decoder_hidden (128), layers (1), dropout (0.0),
  // output ("mse" | "gaussian"), loss_agents ("target" | "all"),
  // position_scale (10.0 m), velocity_scale (10.0 m/s).
  explicit VanillaLstmModel(const Config& config);
  static Schema schema();
  ~VanillaLstmModel() override;

  std::string name() const override { return "vlstm"; }
  Prediction predict(const Batch& batch, const PredictOptions& options) override;
  LossTerms loss(const Batch& batch) override;
  bool trainable() const override { return true; }
  std::map<std::string, std::string> notes() const override {
    return {{"point", gaussian_ ? "Gaussian mean" : "the regressed trajectory (one mode)"}};
  }
  std::shared_ptr<torch::nn::Module> module() override;

 private:
  // The rollout of the S agents selected by `rows` ([B, N] bool), in metres
  // in the window's frame.
  struct Rollout {
    at::Tensor seen;   // [B, N] bool, agent observed at least once
    at::Tensor index;  // [S] int64, the rows b * N + n; the rest is undefined if S = 0
    at::Tensor mean;   // [S, F, 2] last observed position + displacement
    at::Tensor sigma;  // [S, F, 2] metres (gaussian output only)
    at::Tensor rho;    // [S, F]    (gaussian output only)
  };
  Rollout forward(const Batch& batch, const at::Tensor& rows);

  bool gaussian_;                 // output = "gaussian"
  bool all_agents_;               // loss_agents = "all"
  double position_scale_;         // metres per input / output unit
  zoo::nn::FutureAnchor anchor_;  // where the decoded displacements start
  double velocity_scale_;         // metres per second per input unit
  std::shared_ptr<VanillaLstmImpl> net_;
};

}  // namespace zoo::baselines
