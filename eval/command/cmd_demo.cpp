// zoo demo MODEL.toml: one prediction on a hand-made three-vehicle scene,
// to see a model run before any data is at hand (and to smoke-test a plugin).
#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>
#include <iostream>

#include <zoo/error.h>
#include <zoo/slots.h>

#include "commands.h"

namespace zoo::cli {
namespace {

struct Vehicle {
  Slot slot;
  double x0, y0, v0, a;  // position, speed and acceleration at t = 0
};

// A target braking gently at 0.5 m/s^2 from 25 m/s, a slower car 30 m
// ahead and a faster car alongside in the left lane; T = 30, F = 50 at 10 Hz.
Batch demo_batch() {
  const int64_t T = 30, F = 50;
  const double dt = 0.1;
  const Vehicle vehicles[] = {{Slot::kTarget, 0.0, 0.0, 25.0, -0.5},
                              {Slot::kPreceding, 30.0, 0.0, 24.0, 0.0},
                              {Slot::kLeftAlongside, 2.0, 3.7, 27.0, 0.0}};
  Batch b = Batch::empty(1, T, F, dt);
  auto h = b.history.accessor<float, 4>();
  auto f = b.future.accessor<float, 4>();
  for (const Vehicle& v : vehicles) {
    const int n = static_cast<int>(v.slot);
    b.agent_mask[0][n] = true;
    for (int64_t i = 0; i < T + F; ++i) {
      double t = static_cast<double>(i - (T - 1)) * dt;
      double x = v.x0 + v.v0 * t + 0.5 * v.a * t * t;
      if (i < T) {
        h[0][n][i][0] = static_cast<float>(x);
        h[0][n][i][1] = static_cast<float>(v.y0);
        h[0][n][i][2] = static_cast<float>(v.v0 + v.a * t);
        h[0][n][i][3] = 0.0f;
      } else {
        f[0][n][i - T][0] = static_cast<float>(x);
        f[0][n][i - T][1] = static_cast<float>(v.y0);
      }
    }
    b.history_mask[0][n] = true;
    b.future_mask[0][n] = true;
  }
  b.lane_feasible[0][0][2] = false;  // the target drives in the rightmost lane
  return b;
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string file;
  po::options_description desc("options");
  desc.add_options()("model", po::value<std::string>(&file)->required(), "model config (TOML)");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("model", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  apply_runtime(common);
  torch::manual_seed(common.seed);
  Session session(common);
  Config config = session.load_config(file, common);
  Batch batch = demo_batch();
  WindowSpec window;
  window.history = batch.history_frames(), window.future = batch.future_frames();
  window.frame_rate = 1.0 / batch.dt;
  auto model = session.registries.create_model(config, window);
  config.check_unused();

  batch.validate();
  Prediction p = model->predict(batch, PredictOptions{});
  p.validate(batch);
  auto point = p.point.accessor<float, 4>();
  auto truth = batch.future.accessor<float, 4>();
  std::cout << fmt::format("model '{}' on the demo scene (target braking at 0.5 m/s^2):\n",
                           model->name());
  std::cout << "horizon   predicted x, y (m)    true x, y (m)    error (m)\n";
  for (int64_t h = 10; h <= batch.future_frames(); h += 10) {
    int64_t i = h - 1;
    double ex = point[0][0][i][0] - truth[0][0][i][0], ey = point[0][0][i][1] - truth[0][0][i][1];
    std::cout << fmt::format("  {:.1f} s   {:8.2f} {:6.2f}      {:8.2f} {:6.2f}     {:6.3f}\n",
                             static_cast<double>(h) * batch.dt, point[0][0][i][0],
                             point[0][0][i][1], truth[0][0][i][0], truth[0][0][i][1],
                             std::hypot(ex, ey));
  }
  return kExitOk;
}

}  // namespace

Command demo_command() {
  return make_command("demo", "MODEL.toml", "predict a hand-made three-vehicle scene with a model",
                      run);
}

}  // namespace zoo::cli
