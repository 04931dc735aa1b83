#include <zoo/datasets/synthetic/simulator.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include <zoo/datasets/synthetic/lane_change.h>
#include <zoo/datasets/synthetic/mobil.h>
#include <zoo/datasets/synthetic/neighbours.h>

#include "drivers.h"
#include "random.h"
#include "slow_zone.h"
#include "traffic.h"

namespace zoo::data::synthetic {
namespace {

class Simulator {
 public:
  Simulator(const SimulationOptions& options, SimulationStats& stats)
      : o_(options), stats_(stats), rng_(derive_seed(options.seed, 0)) {
    pending_.resize(o_.lanes);
    next_arrival_.assign(o_.lanes, std::numeric_limits<double>::infinity());
    if (o_.inflow > 0.0) {
      for (auto& t : next_arrival_)
        t = rng_.exponential(arrival_rate());
    }
  }

  Recording run() {
    const std::int64_t steps_per_frame = std::llround(1.0 / (o_.frame_rate * o_.step));
    const std::int64_t warm = std::max<std::int64_t>(1, std::llround(o_.warmup / o_.step));
    const std::int64_t frames =
        std::max<std::int64_t>(1, std::llround(o_.minutes * 60.0 * o_.frame_rate));
    const std::int64_t last = warm + (frames - 1) * steps_per_frame;
    for (std::int64_t n = 1; n <= last; ++n) {
      t_ = static_cast<double>(n - 1) * o_.step;
      index_.rebuild(vehicles_, o_.lanes);
      arrivals();
      decide();
      accelerate();
      advance();
      t_ = static_cast<double>(n) * o_.step;
      progress_changes();
      remove_exited();
      if (n >= warm && (n - warm) % steps_per_frame == 0) record((n - warm) / steps_per_frame + 1);
    }
    return finish();
  }

 private:
  double arrival_rate() const { return o_.inflow / 3600.0; }
  double lane_centre(int lane) const { return (o_.lanes - lane - 0.5) * o_.lane_width; }
  int lane_of(double y) const {
    const int lane = static_cast<int>(std::floor((o_.lanes * o_.lane_width - y) / o_.lane_width));
    return std::clamp(lane, 0, o_.lanes - 1);
  }
  double lateral(const Vehicle& c) const {
    const double to = lane_centre(c.lane);
    if (!c.changing()) return to;
    const double from = lane_centre(c.from_lane);
    return from + (to - from) * lane_change_fraction(c.lc_elapsed / o_.lane_change_duration);
  }
  double lateral_speed(const Vehicle& c) const {
    if (!c.changing()) return 0.0;
    const double offset = lane_centre(c.lane) - lane_centre(c.from_lane);
    return offset / o_.lane_change_duration *
           lane_change_rate(c.lc_elapsed / o_.lane_change_duration);
  }
  // v0 capped by the slow zone ahead.
  double desired_speed(const Vehicle& c) const {
    return std::min(c.idm.desired_speed,
                    slow_zone_limit(o_.slow_zone, c.x, t_, c.idm.comfort_decel));
  }
  // IDM acceleration of `me` behind vehicles_[leader] (free road when leader < 0).
  double follow(const Vehicle& me, int leader) const {
    if (leader < 0) return idm_acceleration(me.idm, me.v, desired_speed(me), kNoLeader, 0.0);
    const Vehicle& l = vehicles_[leader];
    return idm_acceleration(me.idm, me.v, desired_speed(me), gap_between(me, l), l.v);
  }

  // Poisson arrivals per lane; the oldest waiting vehicle enters when safe.
  void arrivals() {
    for (int lane = 0; lane < o_.lanes; ++lane) {
      while (next_arrival_[lane] <= t_) {
        Vehicle v = draw_vehicle(o_, lane, rng_);
        if (static_cast<int>(pending_[lane].size()) < o_.max_pending) {
          pending_[lane].push_back(v);
        } else {
          ++stats_.dropped;
        }
        next_arrival_[lane] += rng_.exponential(arrival_rate());
      }
      if (!pending_[lane].empty()) try_insert(lane);
    }
  }

  void try_insert(int lane) {
    Vehicle c = pending_[lane].front();
    c.x = 0.5 * c.length;  // rear bumper at the upstream end
    double v = c.idm.desired_speed;
    const int last = index_.last(lane);
    if (last >= 0) {
      const Vehicle& l = vehicles_[last];
      // Enter at the leader's speed (at most v0) once the IDM equilibrium gap s0 + v T is free.
      const double gap = gap_between(c, l);
      v = std::min(v, l.v);
      if (gap < c.idm.min_gap + v * c.idm.time_headway) return;
    }
    c.v = std::max(0.0, std::min(v, desired_speed(c)));
    c.id = next_id_++;
    // Stagger the drivers' decision instants deterministically.
    c.next_decision =
        t_ + o_.entry_hold + o_.decision_interval * static_cast<double>(c.id % 10) / 10.0;
    pending_[lane].pop_front();
    vehicles_.push_back(c);
    index_.insert(vehicles_, static_cast<int>(vehicles_.size()) - 1, lane);
    ++stats_.inserted;
  }

  void decide() {
    for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
      Vehicle& c = vehicles_[i];
      if (c.changing() || t_ < c.next_decision || c.rear() < 0.0) continue;
      c.next_decision = t_ + o_.decision_interval;
      int best = -1;
      double best_incentive = -std::numeric_limits<double>::infinity();
      for (int target : {c.lane - 1, c.lane + 1}) {
        if (target < 0 || target >= o_.lanes || (c.truck && !truck_may_use(o_, target))) continue;
        double incentive = 0.0;
        if (evaluate(i, target, &incentive) && incentive > best_incentive) {
          best = target;
          best_incentive = incentive;
        }
      }
      if (best >= 0) start_change(i, best);
    }
  }

  // MOBIL for vehicle i moving to `target`; the incentive is returned in *incentive.
  bool evaluate(int i, int target, double* incentive) const {
    const Vehicle& c = vehicles_[i];
    const int nl = index_.leader(vehicles_, target, c.x, i);
    const int nf = index_.follower(vehicles_, target, c.x, i);
    if (nl >= 0 && gap_between(c, vehicles_[nl]) <= 0.0) return false;
    if (nf >= 0 && gap_between(vehicles_[nf], c) <= 0.0) return false;
    const int ol = index_.leader(vehicles_, c.lane, c.x, i);
    const int of = index_.follower(vehicles_, c.lane, c.x, i);
    MobilAccelerations m;
    m.self_before = follow(c, ol);
    m.self_after = follow(c, nl);
    if (nf >= 0) {
      m.new_follower_before = follow(vehicles_[nf], nl);
      m.new_follower_after = follow(vehicles_[nf], i);
    }
    if (of >= 0) {
      m.old_follower_before = follow(vehicles_[of], i);
      m.old_follower_after = follow(vehicles_[of], ol);
    }
    const MobilParams p{c.politeness, o_.lane_change_threshold, o_.keep_right_bias, o_.safe_decel};
    const bool to_right = target > c.lane;
    *incentive = mobil_incentive(p, m, to_right);
    return mobil_accepts(p, m, to_right);
  }

  void start_change(int i, int target) {
    Vehicle& c = vehicles_[i];
    (target < c.lane ? stats_.lane_changes_left : stats_.lane_changes_right) += 1;
    c.from_lane = c.lane;
    c.lane = target;
    c.lc_elapsed = 0.0;
    index_.insert(vehicles_, i, target);  // occupies both lanes from now on
  }

  // The most restrictive IDM acceleration over the occupied lanes.
  void accelerate() {
    for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
      Vehicle& c = vehicles_[i];
      c.leaders[0] = index_.leader(vehicles_, c.lane, c.x, i);
      c.leaders[1] = c.changing() ? index_.leader(vehicles_, c.from_lane, c.x, i) : -1;
      c.acc = follow(c, c.leaders[0]);
      if (c.changing()) c.acc = std::min(c.acc, follow(c, c.leaders[1]));
    }
  }

  // Ballistic update with non-negative speed, front to back, so that each
  // leader has moved before its followers are checked against it.
  void advance() {
    order_.resize(vehicles_.size());
    for (std::size_t i = 0; i < order_.size(); ++i)
      order_[i] = static_cast<int>(i);
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      return vehicles_[a].x != vehicles_[b].x ? vehicles_[a].x > vehicles_[b].x
                                              : vehicles_[a].id < vehicles_[b].id;
    });
    const double dt = o_.step;
    for (int i : order_) {
      Vehicle& c = vehicles_[i];
      if (c.v + c.acc * dt < 0.0) {
        c.x += -c.v * c.v / (2.0 * c.acc);
        c.v = 0.0;
      } else {
        c.x += c.v * dt + 0.5 * c.acc * dt * dt;
        c.v += c.acc * dt;
      }
      for (int leader : c.leaders) {
        if (leader < 0) continue;
        const Vehicle& l = vehicles_[leader];
        const double gap = gap_between(c, l);
        if (gap < 0.0) {  // guard; IDM keeps it from happening
          c.x = l.rear() - 0.5 * c.length;
          c.v = std::min(c.v, l.v);
          ++stats_.safety_clamps;
        }
        stats_.min_gap = std::min(stats_.min_gap, std::max(gap, 0.0));
      }
    }
  }

  void progress_changes() {
    for (Vehicle& c : vehicles_) {
      if (!c.changing()) continue;
      c.lc_elapsed += o_.step;
      if (c.lc_elapsed >= o_.lane_change_duration - 1e-9) {
        c.from_lane = c.lane;
        c.lc_elapsed = -1.0;
        c.next_decision = std::max(c.next_decision, t_ + o_.lane_change_cooldown);
      }
    }
  }

  void remove_exited() {
    vehicles_.erase(std::remove_if(vehicles_.begin(), vehicles_.end(),
                                   [&](const Vehicle& c) { return c.x > o_.length; }),
                    vehicles_.end());
  }

  void record(std::int64_t frame) {
    for (Vehicle& c : vehicles_) {
      if (c.track < 0) {
        c.track = static_cast<std::int64_t>(rec_.tracks.size());
        Track t;
        t.id = c.track + 1;
        t.vehicle = t.id;
        t.length = c.length;
        t.width = c.width;
        rec_.tracks.push_back(std::move(t));
      }
      Track& t = rec_.tracks[c.track];
      const double y = lateral(c);
      t.frame.push_back(frame);
      t.x.push_back(c.x);
      t.y.push_back(y);
      t.vx.push_back(c.v);
      t.vy.push_back(lateral_speed(c));
      t.lane.push_back(lane_of(y));
    }
  }

  Recording finish() {
    rec_.name = o_.name;
    rec_.frame_rate = o_.frame_rate;
    rec_.num_lanes = o_.lanes;
    for (int k = 0; k <= o_.lanes; ++k)
      rec_.lane_markings.push_back((o_.lanes - k) * o_.lane_width);
    assign_neighbours(rec_);  // from the true positions
    if (o_.position_noise > 0.0) {
      Rng noise(derive_seed(o_.seed, 1));
      for (Track& t : rec_.tracks) {
        for (std::size_t i = 0; i < t.size(); ++i) {
          t.x[i] += o_.position_noise * noise.normal();
          t.y[i] += o_.position_noise * noise.normal();
        }
      }
    }
    return std::move(rec_);
  }

  const SimulationOptions& o_;
  SimulationStats& stats_;
  Rng rng_;
  std::vector<Vehicle> vehicles_;
  std::vector<int> order_;
  LaneIndex index_;
  std::vector<std::deque<Vehicle>> pending_;
  std::vector<double> next_arrival_;
  double t_ = 0.0;
  std::int64_t next_id_ = 1;
  Recording rec_;
};

}  // namespace

Recording simulate(const SimulationOptions& options, SimulationStats* stats) {
  validate(options);
  SimulationStats local;
  if (stats) *stats = SimulationStats{};
  Simulator sim(options, stats ? *stats : local);
  return sim.run();
}

}  // namespace zoo::data::synthetic
