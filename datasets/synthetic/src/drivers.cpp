#include "drivers.h"

namespace zoo::data::synthetic {

ClassDistribution ClassDistribution::cars() {
  return ClassDistribution{};
}

ClassDistribution ClassDistribution::trucks() {
  ClassDistribution d;
  d.length_min = 12.0, d.length_max = 18.0;
  d.width_min = 2.4, d.width_max = 2.55;
  d.desired_speed_mean = 24.0, d.desired_speed_sd = 1.2;
  d.time_headway_mean = 1.7, d.time_headway_sd = 0.25;
  d.min_gap_min = 2.5, d.min_gap_max = 3.5;
  d.max_accel_mean = 0.7, d.max_accel_sd = 0.1;
  d.comfort_decel_mean = 1.5, d.comfort_decel_sd = 0.2;
  d.politeness_min = 0.1, d.politeness_max = 0.5;
  return d;
}

bool truck_may_use(const SimulationOptions& options, int lane) {
  return options.lanes < 3 || lane > 0;
}

Vehicle draw_vehicle(const SimulationOptions& options, int lane, Rng& rng) {
  Vehicle v;
  const bool truck_draw = rng.uniform() < options.truck_fraction;
  v.truck = truck_draw && truck_may_use(options, lane);
  const ClassDistribution& d = v.truck ? options.truck : options.car;
  v.length = rng.uniform(d.length_min, d.length_max);
  v.width = rng.uniform(d.width_min, d.width_max);
  v.idm.desired_speed = rng.clipped_normal(d.desired_speed_mean, d.desired_speed_sd);
  v.idm.time_headway = rng.clipped_normal(d.time_headway_mean, d.time_headway_sd);
  v.idm.min_gap = rng.uniform(d.min_gap_min, d.min_gap_max);
  v.idm.max_accel = rng.clipped_normal(d.max_accel_mean, d.max_accel_sd);
  v.idm.comfort_decel = rng.clipped_normal(d.comfort_decel_mean, d.comfort_decel_sd);
  v.idm.exponent = options.idm_exponent;
  v.politeness = rng.uniform(d.politeness_min, d.politeness_max);
  v.lane = v.from_lane = lane;
  return v;
}

}  // namespace zoo::data::synthetic
