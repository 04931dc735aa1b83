#pragma once
// The cyclic slow zone: the congestion mechanism of the default settings.
#include <zoo/datasets/synthetic/options.h>

namespace zoo::data::synthetic {

bool slow_zone_active(const SlowZone& zone, double t);

// Speed limit at position x and time t for a driver braking comfortably at b:
// the zone's speed inside it, the braking curve sqrt(v_z^2 + 2 b (start - x))
// upstream of it, unlimited (infinity) elsewhere or while inactive.
double slow_zone_limit(const SlowZone& zone, double x, double t, double b);

}  // namespace zoo::data::synthetic
