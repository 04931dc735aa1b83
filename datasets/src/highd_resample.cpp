#include "highd_resample.h"

#include <cmath>
#include <cstddef>

namespace zoo::data::highd {
namespace {

// An output time within this many recorded frames of a recorded frame is
// that frame (k * in_rate / out_rate is not exact for every rate pair).
constexpr double kSnap = 1e-6;

// Sample i of `in` with its position moved on by `s` recorded intervals
// along the backward difference of samples i - 1 and i (s = 0: as recorded).
struct Moved {
  double x, y;
};
Moved moved_on(const Track& in, std::size_t i, double s) {
  if (s <= 0) return {in.x[i], in.y[i]};
  const double span = static_cast<double>(in.frame[i] - in.frame[i - 1]);
  return {in.x[i] + s * (in.x[i] - in.x[i - 1]) / span,
          in.y[i] + s * (in.y[i] - in.y[i - 1]) / span};
}

}  // namespace

Track resample(const Track& in, double in_rate, double out_rate, double min_x, double max_x) {
  Track out;
  out.id = in.id;
  out.length = in.length;
  out.width = in.width;
  const std::size_t n = in.size();
  if (n == 0) return out;
  // Recorded frames per output frame (>= 1); recorded frame f is at u = f - 1
  // on the shared clock counted in recorded frames.
  const double step = in_rate / out_rate;
  const double first = static_cast<double>(in.frame.front() - 1);
  const double end = static_cast<double>(in.frame.back());  // one interval after the last frame
  out.reserve(static_cast<std::size_t>((end - first) / step) + 2, true);
  std::size_t i = 0;
  for (auto k = static_cast<int64_t>(std::ceil(first / step - kSnap));; ++k) {
    double u = static_cast<double>(k) * step + 1.0;  // as a recorded frame number
    if (std::abs(u - std::round(u)) < kSnap) u = std::round(u);
    if (u >= end + 1.0 - kSnap) break;
    while (i + 1 < n && static_cast<double>(in.frame[i + 1]) <= u)
      ++i;
    const double s = u - static_cast<double>(in.frame[i]);  // recorded intervals since frame i
    if (s < 0 || s >= 1.0 - kSnap || (s > 0 && i == 0)) continue;
    const Moved p = moved_on(in, i, s);
    if (!(p.x >= min_x && p.x <= max_x)) continue;
    out.frame.push_back(k);
    out.x.push_back(p.x);
    out.y.push_back(p.y);
    out.vx.push_back(in.vx[i]);  // vx, vy, lane and neighbours of frame i
    out.vy.push_back(in.vy[i]);
    out.lane.push_back(in.lane[i]);
    out.neighbours.push_back(in.neighbours[i]);
  }
  return out;
}

}  // namespace zoo::data::highd
