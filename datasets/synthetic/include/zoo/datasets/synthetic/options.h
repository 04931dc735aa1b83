#pragma once
// Options of the synthetic highway (see datasets/synthetic/README.md for
// every option, its default and its unit).
#include <cstdint>
#include <string>

namespace zoo::data::synthetic {

// Seeded distribution of one vehicle class. "mean, sd" pairs are normal
// draws clipped to mean +- 2 sd; "min, max" pairs are uniform draws.
struct ClassDistribution {
  double length_min = 4.0, length_max = 5.0;                 // m
  double width_min = 1.7, width_max = 2.0;                   // m
  double desired_speed_mean = 33.0, desired_speed_sd = 4.5;  // m/s (IDM v0)
  double time_headway_mean = 1.3, time_headway_sd = 0.25;    // s (IDM T)
  double min_gap_min = 1.5, min_gap_max = 2.5;               // m (IDM s0)
  double max_accel_mean = 1.5, max_accel_sd = 0.25;          // m/s^2 (IDM a)
  double comfort_decel_mean = 2.0, comfort_decel_sd = 0.3;   // m/s^2 (IDM b)
  double politeness_min = 0.0, politeness_max = 0.3;         // MOBIL p

  static ClassDistribution cars();
  static ClassDistribution trucks();
};

// A temporary speed restriction downstream (the congestion mechanism): while
// active, vehicles in [start, start + length] may drive at most `speed`, and
// approach it along their comfortable braking curve. Active for `duration`
// seconds every `period` seconds from `first` (seconds of simulated time,
// warm-up included).
struct SlowZone {
  bool enabled = true;
  double start = 550.0;    // m
  double length = 100.0;   // m
  double speed = 4.0;      // m/s
  double first = 90.0;     // s
  double period = 300.0;   // s
  double duration = 40.0;  // s
};

struct SimulationOptions {
  std::string name = "synthetic";  // Recording::name
  std::uint64_t seed = 1;
  // Road: a straight one-way highway towards +x.
  int lanes = 3;
  double length = 800.0;       // m
  double lane_width = 3.6576;  // m (12 ft)
  // Time.
  double minutes = 10.0;     // recorded duration
  double warmup = 60.0;      // s simulated before the first recorded frame
  double step = 0.02;        // s, internal time step
  double frame_rate = 25.0;  // Hz of the output; 1/frame_rate must be a multiple of step
  // Demand: Poisson arrivals per lane at the upstream end.
  double inflow = 1200.0;  // vehicles per hour and lane
  int max_pending = 20;    // arrivals waiting for a safe gap per lane; more are dropped
  double truck_fraction = 0.15;
  ClassDistribution car = ClassDistribution::cars();
  ClassDistribution truck = ClassDistribution::trucks();
  double idm_exponent = 4.0;  // IDM delta
  // MOBIL lane changes.
  double lane_change_threshold = 0.05;  // m/s^2, Delta a_th
  double keep_right_bias = 0.3;         // m/s^2, added for moves right, subtracted for left
  double safe_decel = 4.0;              // m/s^2, b_safe
  double lane_change_duration = 4.0;    // s, quintic lateral profile
  double lane_change_cooldown = 2.0;    // s after a change before the next decision
  double decision_interval = 0.2;       // s between two decisions of one driver
  double entry_hold = 4.0;              // s a new vehicle keeps its entry lane
  SlowZone slow_zone;
  // Sensor noise on the OUTPUT positions only (x and y), not the dynamics.
  double position_noise = 0.03;  // m, standard deviation
};

// Throws zoo::Error with one line naming the first bad option.
void validate(const SimulationOptions& options);

}  // namespace zoo::data::synthetic
