#include "zoo/eval/nll.h"

#include <ATen/ATen.h>
#include <fmt/format.h>

#include <cmath>

#include "target.h"
#include "zoo/error.h"
#include "zoo/eval/horizons.h"

namespace zoo::eval {
namespace {

// log mode_prob of the target: [B, M] double (zeros for a single mode).
at::Tensor log_weights(const Prediction& prediction, int64_t B, int64_t M) {
  if (!prediction.mode_prob.defined()) {
    if (M != 1) {
      throw Error(
          fmt::format("prediction.mode_prob: undefined, but prediction.gaussian has M = {} modes "
                      "(a mixture needs its weights)",
                      M));
    }
    return at::zeros({B, 1}, prediction.gaussian.options().dtype(at::kDouble));
  }
  const at::Tensor p = detail::target_slot(prediction.mode_prob);  // [B, M]
  if (p.size(1) != M) {
    throw Error(
        fmt::format("prediction.mode_prob: expected M = {} modes like prediction.gaussian, "
                    "got {}",
                    M, p.size(1)));
  }
  if (p.numel() > 0 && !(p >= 0).all().item<bool>()) {
    throw Error(fmt::format("prediction.mode_prob: expected probabilities >= 0, got {}",
                            p.min().item<double>()));
  }
  return p.log();
}

void check_parameters(const at::Tensor& g) {  // [B, M, F, 5]
  if (g.numel() == 0) return;
  const at::Tensor sigma = g.slice(-1, 2, 4), rho = g.select(-1, 4);
  if (!(sigma > 0).all().item<bool>()) {
    throw Error(
        fmt::format("prediction.gaussian: expected sigma_x, sigma_y > 0 (channels 2, 3) "
                    "for the target, got {}",
                    sigma.min().item<double>()));
  }
  if (!(rho.abs() < 1).all().item<bool>()) {
    throw Error(
        fmt::format("prediction.gaussian: expected |rho| < 1 (channel 4) for the target, "
                    "got {}",
                    rho.abs().max().item<double>()));
  }
}

}  // namespace

void NllSums::reset() {
  *this = NllSums();
}

void NllSums::add(const Prediction& prediction, const Batch& batch) {
  if (!prediction.gaussian.defined()) {
    throw Error(
        "prediction.gaussian: undefined, but the NLL needs a Gaussian output "
        "[B, N, M, F, 5]");
  }
  prediction.validate(batch);
  const at::Tensor g = detail::target_slot(prediction.gaussian);  // [B, M, F, 5]
  const int64_t B = g.size(0), M = g.size(1), F = g.size(2);
  detail::fit_frames({&sum_, &count_}, F);
  check_parameters(g);
  const at::Tensor log_w = log_weights(prediction, B, M);  // [B, M]
  if (B == 0 || F == 0) return;

  const detail::Target target = detail::target_of(batch);
  const at::Tensor gt = target.future.unsqueeze(1);                   // [B, 1, F, 2]
  const at::Tensor z = (gt - g.slice(-1, 0, 2)) / g.slice(-1, 2, 4);  // [B, M, F, 2]
  const at::Tensor zx = z.select(-1, 0), zy = z.select(-1, 1);        // [B, M, F]
  const at::Tensor rho = g.select(-1, 4), one_m = 1 - rho.square();   // [B, M, F]
  const at::Tensor mahalanobis = (zx.square() + zy.square() - 2 * rho * zx * zy) / one_m;
  const at::Tensor log_density = -std::log(2 * M_PI) - g.select(-1, 2).log() -
                                 g.select(-1, 3).log() - 0.5 * one_m.log() -
                                 0.5 * mahalanobis;                             // [B, M, F]
  const at::Tensor nll = -at::logsumexp(log_density + log_w.unsqueeze(-1), 1);  // [B, F]
  const at::Tensor observed = target.mask;                                      // [B, F]

  const at::Tensor per_frame = at::stack(
      {nll.masked_fill(observed.logical_not(), 0).sum(0), observed.to(at::kDouble).sum(0)});
  const std::vector<double> v = detail::to_doubles(per_frame);  // [2, F]
  detail::accumulate(sum_, v, 0);
  detail::accumulate(count_, v, static_cast<std::size_t>(F));
}

int64_t NllSums::windows_at(int h) const {
  if (count_.empty()) return 0;
  return static_cast<int64_t>(count_[frame_index(h, future_frames())]);
}

double NllSums::nll(int h) const {
  if (count_.empty()) return detail::ratio(0, 0);
  const std::size_t i = frame_index(h, future_frames());
  return detail::ratio(sum_[i], count_[i]);
}

double NllSums::mean() const {
  double s = 0, n = 0;
  for (std::size_t i = 0; i < sum_.size(); ++i)
    s += sum_[i], n += count_[i];
  return detail::ratio(s, n);
}

}  // namespace zoo::eval
