#include "traffic.h"

#include <algorithm>

namespace zoo::data::synthetic {
namespace {

struct AheadFirst {
  const std::vector<Vehicle>* vehicles;
  bool operator()(int a, int b) const {
    const Vehicle& va = (*vehicles)[a];
    const Vehicle& vb = (*vehicles)[b];
    return va.x != vb.x ? va.x > vb.x : va.id < vb.id;
  }
};

// First position in `order` whose vehicle is at or behind x.
std::vector<int>::const_iterator first_not_ahead(const std::vector<Vehicle>& vehicles,
                                                 const std::vector<int>& order, double x) {
  return std::partition_point(order.begin(), order.end(), [&](int i) { return vehicles[i].x > x; });
}

}  // namespace

void LaneIndex::rebuild(const std::vector<Vehicle>& vehicles, int lanes) {
  lanes_.assign(lanes, {});
  for (int i = 0; i < static_cast<int>(vehicles.size()); ++i) {
    lanes_[vehicles[i].lane].push_back(i);
    if (vehicles[i].changing()) lanes_[vehicles[i].from_lane].push_back(i);
  }
  for (auto& order : lanes_)
    std::sort(order.begin(), order.end(), AheadFirst{&vehicles});
}

void LaneIndex::insert(const std::vector<Vehicle>& vehicles, int vehicle, int lane) {
  auto& order = lanes_[lane];
  order.insert(std::upper_bound(order.begin(), order.end(), vehicle, AheadFirst{&vehicles}),
               vehicle);
}

int LaneIndex::leader(const std::vector<Vehicle>& vehicles, int lane, double x, int self) const {
  const auto& order = lanes_[lane];
  auto it = first_not_ahead(vehicles, order, x);
  for (; it != order.begin(); --it) {
    if (*(it - 1) != self) return *(it - 1);
  }
  return -1;
}

int LaneIndex::follower(const std::vector<Vehicle>& vehicles, int lane, double x, int self) const {
  const auto& order = lanes_[lane];
  for (auto it = first_not_ahead(vehicles, order, x); it != order.end(); ++it) {
    if (*it != self) return *it;
  }
  return -1;
}

int LaneIndex::last(int lane) const {
  return lanes_[lane].empty() ? -1 : lanes_[lane].back();
}

}  // namespace zoo::data::synthetic
