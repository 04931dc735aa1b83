#include "check_scenes.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <zoo/slots.h>

namespace zoo::check {
namespace {

constexpr double kLane = 3.66;  // m
constexpr int kLanes = 3;

// One agent's motion in the target's frame at t (t = 0 is the last history frame).
struct Motion {
  double x0 = 0, y0 = 0;      // position at t
  double v = 25, a = 0;       // speed and acceleration along x
  double lane_change = 0;     // lateral metres over the future (+ = left), quintic over 4 s
  int64_t first_seen = 0;     // history frames before this one are unobserved
  std::vector<int64_t> gaps;  // further unobserved history frames
};

double position_x(const Motion& m, double t) {
  // Braking stops at rest.
  const double stop = m.a < 0 ? -m.v / m.a : 1e30;
  const double s = std::min(t, stop);
  return m.x0 + m.v * s + 0.5 * m.a * s * s;
}

double position_y(const Motion& m, double t) {
  const double tau = std::clamp((t - 0.5) / 4.0, 0.0, 1.0);
  return m.y0 + m.lane_change * tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
}

// Writes agent `slot` of window `w`: history (backward-difference
// velocities), masks and the future.
void put(Batch& b, int64_t w, int slot, const Motion& m, const SceneShape& s) {
  auto h = b.history.accessor<float, 4>();
  auto hm = b.history_mask.accessor<bool, 3>();
  auto fu = b.future.accessor<float, 4>();
  auto fm = b.future_mask.accessor<bool, 3>();
  const int64_t T = s.history, F = s.future;
  b.agent_mask[w][slot] = true;
  for (int64_t i = 0; i < T + F; ++i) {
    const double t = static_cast<double>(i - (T - 1)) * s.dt;
    const auto x = static_cast<float>(position_x(m, t)), y = static_cast<float>(position_y(m, t));
    if (i >= T) {
      fu[w][slot][i - T][0] = x, fu[w][slot][i - T][1] = y, fm[w][slot][i - T] = true;
      continue;
    }
    if (i < m.first_seen || std::count(m.gaps.begin(), m.gaps.end(), i)) continue;
    h[w][slot][i][0] = x, h[w][slot][i][1] = y, hm[w][slot][i] = true;
  }
  // Velocities: the difference to the previous observed frame, the first
  // observed frame to the next one.
  int64_t previous = -1;
  for (int64_t f = 0; f < T; ++f) {
    if (!hm[w][slot][f]) continue;
    int64_t a = previous, c = f;
    if (a < 0) {
      a = f, c = f + 1;
      while (c < T && !hm[w][slot][c])
        ++c;
    }
    previous = f;
    if (c >= T) continue;
    const float seconds = static_cast<float>(static_cast<double>(c - a) * s.dt);
    h[w][slot][f][2] = (h[w][slot][c][0] - h[w][slot][a][0]) / seconds;
    h[w][slot][f][3] = (h[w][slot][c][1] - h[w][slot][a][1]) / seconds;
  }
}

// Lateral and longitudinal place of each slot: lane offset (+1 = left) and
// the sign of x (0 = alongside).
struct Place {
  int lane;
  int ahead;
};
constexpr Place kPlaces[kNumSlots] = {{0, 0},  {0, 1},  {0, -1}, {1, 1},  {1, 0},
                                      {1, -1}, {-1, 1}, {-1, 0}, {-1, -1}};

// The motion of slot n around a target in `lane` (0 = leftmost) at `speed`.
Motion neighbour(int n, double speed, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Motion m;
  const Place p = kPlaces[n];
  m.y0 = p.lane * kLane + (u(rng) - 0.5) * 0.4;
  m.x0 = p.ahead == 0 ? (u(rng) - 0.5) * 6.0 : p.ahead * (12.0 + 50.0 * u(rng));
  m.v = std::max(0.0, speed + (u(rng) - 0.5) * 8.0);
  m.a = (u(rng) - 0.5) * 1.0;
  return m;
}

void set_lane(Batch& b, int64_t w, int lane) {
  b.lane_feasible[w][0][static_cast<int>(Maneuver::kLeft)] = lane > 0;
  b.lane_feasible[w][0][static_cast<int>(Maneuver::kRight)] = lane < kLanes - 1;
  for (int n = 1; n < kNumSlots; ++n) {
    const int own = lane - kPlaces[n].lane;  // lanes count to the right
    b.lane_feasible[w][n][static_cast<int>(Maneuver::kLeft)] = own > 0;
    b.lane_feasible[w][n][static_cast<int>(Maneuver::kRight)] = own < kLanes - 1;
  }
}

bool slot_has_lane(int n, int lane) {
  const int own = lane - kPlaces[n].lane;
  return own >= 0 && own < kLanes;
}

}  // namespace

Batch scene_batch(int64_t B, const SceneShape& shape, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Batch b = Batch::empty(B, shape.history, shape.future, shape.dt);
  for (int64_t w = 0; w < B; ++w) {
    const int lane = static_cast<int>(rng() % kLanes);
    Motion target;
    target.v = 15.0 + 15.0 * u(rng);
    target.a = (u(rng) - 0.5) * 1.5;
    if (u(rng) < 0.125) {  // a lane change to a side that has a lane
      const bool left = lane > 0 && (lane == kLanes - 1 || u(rng) < 0.5);
      target.lane_change = left ? kLane : -kLane;
      b.maneuver[w][0] = static_cast<int64_t>(left ? Maneuver::kLeft : Maneuver::kRight);
    }
    put(b, w, 0, target, shape);
    for (int n = 1; n < kNumSlots; ++n) {
      if (!slot_has_lane(n, lane) || u(rng) > 0.6) continue;
      Motion m = neighbour(n, target.v, rng);
      if (u(rng) < 0.2)
        m.first_seen = static_cast<int64_t>(u(rng) * static_cast<double>(shape.history - 1));
      put(b, w, n, m, shape);
    }
    set_lane(b, w, lane);
  }
  b.validate();
  return b;
}

std::vector<EdgeScene> edge_scenes(const SceneShape& shape) {
  std::mt19937_64 rng(7);
  // A target at `speed` in `lane`, with a vehicle in every slot that has a
  // lane when `neighbours`.
  auto scene = [&](const std::string& name, int lane, double speed, bool neighbours) {
    EdgeScene e{name, Batch::empty(1, shape.history, shape.future, shape.dt)};
    Motion target;
    target.v = speed;
    put(e.batch, 0, 0, target, shape);
    for (int n = 1; n < kNumSlots && neighbours; ++n)
      if (slot_has_lane(n, lane)) put(e.batch, 0, n, neighbour(n, speed, rng), shape);
    set_lane(e.batch, 0, lane);
    return e;
  };
  std::vector<EdgeScene> out;
  out.push_back(scene("target alone", 1, 25.0, false));
  EdgeScene still = scene("stationary target", 1, 0.0, false);
  Motion queue;  // a stopped vehicle 8 m ahead
  queue.x0 = 8.0, queue.v = 0.0;
  put(still.batch, 0, static_cast<int>(Slot::kPreceding), queue, shape);
  out.push_back(std::move(still));
  out.push_back(scene("leftmost lane", 0, 25.0, true));
  out.push_back(scene("rightmost lane", kLanes - 1, 25.0, true));
  out.push_back(scene("every slot filled", 1, 25.0, true));
  EdgeScene gaps{"history with gaps", Batch::empty(1, shape.history, shape.future, shape.dt)};
  for (int n = 0; n < kNumSlots; ++n) {
    Motion m = n == 0 ? Motion{} : neighbour(n, 25.0, rng);
    // Every third frame missing (the target keeps its last one); slot 5
    // misses its last five frames, t included.
    for (int64_t f = 0; f < shape.history; ++f) {
      if (n == 0 && f == shape.history - 1) continue;
      if ((f + n) % 3 == 0 || (n == 5 && f >= shape.history - 5)) m.gaps.push_back(f);
    }
    put(gaps.batch, 0, n, m, shape);
  }
  set_lane(gaps.batch, 0, 1);
  out.push_back(std::move(gaps));
  for (EdgeScene& e : out)
    e.batch.validate();
  return out;
}

}  // namespace zoo::check
