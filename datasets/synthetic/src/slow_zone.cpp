#include "slow_zone.h"

#include <cmath>
#include <limits>

namespace zoo::data::synthetic {

bool slow_zone_active(const SlowZone& zone, double t) {
  return zone.enabled && t >= zone.first && std::fmod(t - zone.first, zone.period) < zone.duration;
}

double slow_zone_limit(const SlowZone& zone, double x, double t, double b) {
  const double end = zone.start + zone.length;
  if (!slow_zone_active(zone, t) || x > end) return std::numeric_limits<double>::infinity();
  if (x >= zone.start) return zone.speed;
  return std::sqrt(zone.speed * zone.speed + 2.0 * b * (zone.start - x));
}

}  // namespace zoo::data::synthetic
