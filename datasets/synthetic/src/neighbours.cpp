#include <zoo/datasets/synthetic/neighbours.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace zoo::data::synthetic {
namespace {

struct Sample {
  double x;
  double half_length;
  std::int64_t id;
  std::size_t track, index;
};

bool overlaps(const Sample& a, const Sample& b) {
  return std::abs(a.x - b.x) < a.half_length + b.half_length;
}

// Preceding, alongside, following of `me` in another lane's samples (sorted by x).
void side_neighbours(const std::vector<Sample>& lane, const Sample& me, std::int64_t* preceding,
                     std::int64_t* alongside, std::int64_t* following) {
  auto it = std::lower_bound(lane.begin(), lane.end(), me.x,
                             [](const Sample& s, double x) { return s.x < x; });
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](const Sample& s) {
    if (std::abs(s.x - me.x) < best) best = std::abs(s.x - me.x), *alongside = s.id;
  };
  for (auto a = it; a != lane.end(); ++a) {  // ahead (x >= me.x)
    if (!overlaps(*a, me)) {
      *preceding = a->id;
      break;
    }
    consider(*a);
  }
  for (auto b = it; b != lane.begin();) {  // behind (x < me.x)
    --b;
    if (!overlaps(*b, me)) {
      *following = b->id;
      break;
    }
    consider(*b);
  }
}

}  // namespace

void assign_neighbours(Recording& rec) {
  std::int64_t first = std::numeric_limits<std::int64_t>::max();
  std::int64_t last = std::numeric_limits<std::int64_t>::min();
  for (const Track& t : rec.tracks) {
    if (t.size() == 0) continue;
    first = std::min(first, t.frame.front());
    last = std::max(last, t.frame.back());
  }
  for (Track& t : rec.tracks)
    t.neighbours.assign(t.size(), NeighbourIds{});
  if (first > last) return;
  const int lanes = rec.num_lanes;
  // frame -> lane -> samples
  std::vector<std::vector<std::vector<Sample>>> by_frame(static_cast<std::size_t>(last - first + 1),
                                                         std::vector<std::vector<Sample>>(lanes));
  for (std::size_t k = 0; k < rec.tracks.size(); ++k) {
    const Track& t = rec.tracks[k];
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t.lane[i] < 0 || t.lane[i] >= lanes) continue;
      by_frame[t.frame[i] - first][t.lane[i]].push_back({t.x[i], 0.5 * t.length, t.id, k, i});
    }
  }
  for (auto& frame : by_frame) {
    for (auto& lane : frame) {
      std::sort(lane.begin(), lane.end(), [](const Sample& a, const Sample& b) {
        return a.x != b.x ? a.x < b.x : a.id < b.id;
      });
    }
    for (int l = 0; l < lanes; ++l) {
      const auto& lane = frame[l];
      for (std::size_t p = 0; p < lane.size(); ++p) {
        const Sample& me = lane[p];
        NeighbourIds& n = rec.tracks[me.track].neighbours[me.index];
        if (p + 1 < lane.size()) n[0] = lane[p + 1].id;
        if (p > 0) n[1] = lane[p - 1].id;
        if (l > 0) side_neighbours(frame[l - 1], me, &n[2], &n[3], &n[4]);
        if (l + 1 < lanes) side_neighbours(frame[l + 1], me, &n[5], &n[6], &n[7]);
      }
    }
  }
}

}  // namespace zoo::data::synthetic
