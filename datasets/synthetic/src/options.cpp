#include <zoo/datasets/synthetic/options.h>

#include <cmath>
#include <sstream>
#include <string>

#include <zoo/error.h>

namespace zoo::data::synthetic {
namespace {

// Throws "synthetic option NAME must be WHAT (got VALUE)" unless ok.
void require(bool ok, const std::string& name, const std::string& what, double value) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream msg;
  msg << "synthetic option " << name << " must be " << what << " (got " << value << ")";
  throw Error(msg.str());
}

void validate_class(const ClassDistribution& d, const std::string& prefix) {
  auto range = [&](const char* name, double lo, double hi) {
    require(lo > 0.0, prefix + name + "_min", "> 0", lo);
    require(hi >= lo, prefix + name + "_max", ">= " + prefix + name + "_min", hi);
  };
  auto normal = [&](const char* name, double mean, double sd) {
    require(sd >= 0.0, prefix + name + "_sd", ">= 0", sd);
    require(mean - 2.0 * sd > 0.0, prefix + name + "_mean", "> 2 * " + prefix + name + "_sd", mean);
  };
  range("length", d.length_min, d.length_max);
  range("width", d.width_min, d.width_max);
  normal("desired_speed", d.desired_speed_mean, d.desired_speed_sd);
  normal("time_headway", d.time_headway_mean, d.time_headway_sd);
  range("min_gap", d.min_gap_min, d.min_gap_max);
  normal("max_accel", d.max_accel_mean, d.max_accel_sd);
  normal("comfort_decel", d.comfort_decel_mean, d.comfort_decel_sd);
  require(d.politeness_min >= 0.0, prefix + "politeness_min", ">= 0", d.politeness_min);
  require(d.politeness_max >= d.politeness_min, prefix + "politeness_max",
          ">= " + prefix + "politeness_min", d.politeness_max);
}

}  // namespace

void validate(const SimulationOptions& o) {
  require(o.lanes >= 1 && o.lanes <= 12, "lanes", "in [1, 12]", o.lanes);
  require(o.length >= 100.0, "length", ">= 100 m", o.length);
  require(o.lane_width > 0.0, "lane_width", "> 0", o.lane_width);
  require(o.minutes > 0.0, "minutes", "> 0", o.minutes);
  require(o.warmup >= 0.0, "warmup", ">= 0", o.warmup);
  require(o.step > 0.0 && o.step <= 0.1, "step", "in (0, 0.1] s", o.step);
  require(o.frame_rate > 0.0, "frame_rate", "> 0", o.frame_rate);
  const double steps_per_frame = 1.0 / (o.frame_rate * o.step);
  require(steps_per_frame >= 1.0 - 1e-9 &&
              std::abs(steps_per_frame - std::round(steps_per_frame)) < 1e-6,
          "frame_rate", "such that 1/frame_rate is a whole multiple of step", o.frame_rate);
  require(o.inflow >= 0.0, "inflow", ">= 0 vehicles/h/lane", o.inflow);
  require(o.max_pending >= 0, "max_pending", ">= 0", o.max_pending);
  require(o.truck_fraction >= 0.0 && o.truck_fraction <= 1.0, "truck_fraction", "in [0, 1]",
          o.truck_fraction);
  validate_class(o.car, "car.");
  validate_class(o.truck, "truck.");
  require(o.idm_exponent > 0.0, "idm_exponent", "> 0", o.idm_exponent);
  require(o.lane_change_threshold >= 0.0, "lane_change_threshold", ">= 0", o.lane_change_threshold);
  require(o.keep_right_bias >= 0.0, "keep_right_bias", ">= 0", o.keep_right_bias);
  require(o.safe_decel > 0.0, "safe_decel", "> 0", o.safe_decel);
  require(o.lane_change_duration >= 1.0, "lane_change_duration", ">= 1 s", o.lane_change_duration);
  require(o.lane_change_cooldown >= 0.0, "lane_change_cooldown", ">= 0", o.lane_change_cooldown);
  require(o.decision_interval >= o.step, "decision_interval", ">= step", o.decision_interval);
  require(o.entry_hold >= 0.0, "entry_hold", ">= 0 s", o.entry_hold);
  require(o.position_noise >= 0.0, "position_noise", ">= 0", o.position_noise);
  const SlowZone& z = o.slow_zone;
  if (z.enabled) {
    require(z.start >= 0.0, "slow_zone.start", ">= 0", z.start);
    require(z.length > 0.0 && z.start + z.length <= o.length, "slow_zone.length",
            "> 0 with start + length <= length", z.length);
    require(z.speed > 0.0, "slow_zone.speed", "> 0", z.speed);
    require(z.first >= 0.0, "slow_zone.first", ">= 0", z.first);
    require(z.duration > 0.0, "slow_zone.duration", "> 0", z.duration);
    require(z.period >= z.duration, "slow_zone.period", ">= slow_zone.duration", z.period);
  }
}

}  // namespace zoo::data::synthetic
