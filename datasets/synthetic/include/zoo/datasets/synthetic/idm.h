#pragma once
// Intelligent Driver Model (Treiber, Hennecke, Helbing 2000).
#include <limits>

namespace zoo::data::synthetic {

struct IdmParams {
  double desired_speed = 33.0;  // v0, m/s
  double time_headway = 1.3;    // T, s
  double min_gap = 2.0;         // s0, m
  double max_accel = 1.5;       // a, m/s^2
  double comfort_decel = 2.0;   // b, m/s^2
  double exponent = 4.0;        // delta
};

constexpr double kNoLeader = std::numeric_limits<double>::infinity();

// IDM acceleration of a vehicle at speed v behind a leader `gap` metres ahead
// (bumper to bumper; kNoLeader for a free road) driving at lead_speed, with
// the desired speed capped at v0 (a speed limit may lower it below
// params.desired_speed).
double idm_acceleration(const IdmParams& params, double v, double v0, double gap,
                        double lead_speed);

}  // namespace zoo::data::synthetic
