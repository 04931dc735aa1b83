#include "highd_resample.h"

#include <cmath>
#include <cstddef>

namespace zoo::data::highd {
namespace {

// An output time within this many recorded frames of a recorded frame is
// that frame (k * in_rate / out_rate is not exact for every rate pair).
constexpr double kSnap = 1e-6;

double lerp(double a, double b, double w) {
  return a + w * (b - a);
}

// Appends sample i of `in` blended with sample j (weight w of j); the lane
// and the neighbours are those of `nearest`.
void append(Track& out, const Track& in, std::size_t i, std::size_t j, double w,
            std::size_t nearest, int64_t frame) {
  out.frame.push_back(frame);
  out.x.push_back(lerp(in.x[i], in.x[j], w));
  out.y.push_back(lerp(in.y[i], in.y[j], w));
  out.vx.push_back(lerp(in.vx[i], in.vx[j], w));
  out.vy.push_back(lerp(in.vy[i], in.vy[j], w));
  out.lane.push_back(in.lane[nearest]);
  out.neighbours.push_back(in.neighbours[nearest]);
}

}  // namespace

void fill_isolated_frames(Track& track) {
  const std::size_t n = track.size();
  std::size_t holes = 0;
  for (std::size_t i = 1; i < n; ++i)
    holes += track.frame[i] - track.frame[i - 1] == 2;
  if (holes == 0) return;
  Track out;
  out.id = track.id;
  out.length = track.length;
  out.width = track.width;
  out.reserve(n + holes, true);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && track.frame[i] - track.frame[i - 1] == 2)
      append(out, track, i - 1, i, 0.5, i - 1, track.frame[i] - 1);
    append(out, track, i, i, 0.0, i, track.frame[i]);
  }
  track = std::move(out);
}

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
  const double last = static_cast<double>(in.frame.back() - 1);
  const auto k0 = static_cast<int64_t>(std::ceil(first / step - kSnap));
  const auto k1 = static_cast<int64_t>(std::floor(last / step + kSnap));
  out.reserve(static_cast<std::size_t>(k1 - k0 + 1), true);
  std::size_t i = 0;
  for (int64_t k = k0; k <= k1; ++k) {
    double u = static_cast<double>(k) * step + 1.0;  // as a recorded frame number
    if (std::abs(u - std::round(u)) < kSnap) u = std::round(u);
    while (i + 1 < n && static_cast<double>(in.frame[i + 1]) <= u)
      ++i;
    std::size_t j = i + 1 < n ? i + 1 : i;
    const double span = static_cast<double>(in.frame[j] - in.frame[i]);
    const double w = span > 0 ? (u - static_cast<double>(in.frame[i])) / span : 0.0;
    if (w < 0 || (span > 1 && w > 0)) continue;  // before the track (rounding) or in a gap
    const std::size_t nearest = w <= 0.5 ? i : j;
    const double x = lerp(in.x[i], in.x[j], w);
    if (!(x >= min_x && x <= max_x)) continue;
    append(out, in, i, j, w, nearest, k);
  }
  return out;
}

}  // namespace zoo::data::highd
