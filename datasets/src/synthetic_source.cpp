#include "zoo/datasets/synthetic_source.h"

#include <zoo/datasets/synthetic/simulator.h>
#include <zoo/error.h>

namespace zoo::data {
namespace {

// Every key of [dataset.simulation] and [dataset.simulation.slow_zone];
// defaults are the simulator's (datasets/synthetic/README.md).
synthetic::SimulationOptions read_options(const Config& c, double frame_rate) {
  synthetic::SimulationOptions o;
  o.name = c.get_string("name", o.name);
  o.seed = static_cast<uint64_t>(c.get_int("seed", static_cast<int64_t>(o.seed)));
  o.lanes = static_cast<int>(c.get_int("lanes", o.lanes));
  o.length = c.get_double("length", o.length);
  o.lane_width = c.get_double("lane_width", o.lane_width);
  o.minutes = c.get_double("minutes", o.minutes);
  o.warmup = c.get_double("warmup", o.warmup);
  o.step = c.get_double("step", o.step);
  o.inflow = c.get_double("inflow", o.inflow);
  o.truck_fraction = c.get_double("truck_fraction", o.truck_fraction);
  o.position_noise = c.get_double("position_noise", o.position_noise);
  o.lane_change_threshold = c.get_double("lane_change_threshold", o.lane_change_threshold);
  o.keep_right_bias = c.get_double("keep_right_bias", o.keep_right_bias);
  o.safe_decel = c.get_double("safe_decel", o.safe_decel);
  o.lane_change_duration = c.get_double("lane_change_duration", o.lane_change_duration);
  o.lane_change_cooldown = c.get_double("lane_change_cooldown", o.lane_change_cooldown);
  Config z = c.table("slow_zone");
  o.slow_zone.enabled = z.get_bool("enabled", o.slow_zone.enabled);
  o.slow_zone.start = z.get_double("start", o.slow_zone.start);
  o.slow_zone.length = z.get_double("length", o.slow_zone.length);
  o.slow_zone.speed = z.get_double("speed", o.slow_zone.speed);
  o.slow_zone.first = z.get_double("first", o.slow_zone.first);
  o.slow_zone.period = z.get_double("period", o.slow_zone.period);
  o.slow_zone.duration = z.get_double("duration", o.slow_zone.duration);
  o.frame_rate = frame_rate;
  try {
    synthetic::validate(o);
  } catch (const Error& e) {
    c.fail("", e.what());
  }
  return o;
}

}  // namespace

void check_synthetic_config(const Config& simulation) {
  read_options(simulation, 10.0);
}

std::vector<Recording> simulate_recordings(const Config& simulation, double frame_rate) {
  return {synthetic::simulate(read_options(simulation, frame_rate))};
}

}  // namespace zoo::data
