#pragma once
// Drawing a new vehicle's class, size and driver parameters.
#include <zoo/datasets/synthetic/options.h>

#include "random.h"
#include "traffic.h"

namespace zoo::data::synthetic {

// Trucks are kept off lane 0 (the leftmost) when there are 3 lanes or more.
bool truck_may_use(const SimulationOptions& options, int lane);

// A vehicle arriving in `lane` (position and id are set by the caller).
Vehicle draw_vehicle(const SimulationOptions& options, int lane, Rng& rng);

}  // namespace zoo::data::synthetic
