#include "zoo/window_spec.h"

#include <cmath>

#include <fmt/format.h>

#include "zoo/batch.h"
#include "zoo/error.h"

namespace zoo {

const char* layout_name(Layout layout) {
  return layout == Layout::kLanes ? "lanes" : "nearest";
}
const char* frame_name(WindowFrame frame) {
  return frame == WindowFrame::kTravel ? "travel" : "world";
}
const char* maneuver_rule_name(ManeuverRule r) {
  return r == ManeuverRule::kLanes ? "lanes" : "turn";
}

std::string WindowSpec::describe() const {
  std::string shape = fmt::format("T {}, F {} at {:g} Hz", history, future, frame_rate);
  // The lanes layout in the travel frame says no more: checkpoints trained
  // before layouts existed recorded exactly this and still load.
  if (layout == Layout::kLanes && frame == WindowFrame::kTravel) return shape;
  return fmt::format("{}, {} {} agents, {} frame", shape, layout_name(layout), slots,
                     frame_name(frame));
}

bool WindowSpec::same_shape(const WindowSpec& o) const {
  return history == o.history && future == o.future && slots == o.slots && layout == o.layout &&
         frame == o.frame && std::fabs(frame_rate - o.frame_rate) < 1e-9;
}

void WindowSpec::require_road(const std::string& who) const {
  if (road()) return;
  throw UnsupportedData(fmt::format(
      "{}: reads road context (batch.lanes), which this dataset does not provide (its reader "
      "gives no lane geometry, or [dataset.road] sets polylines or points to 0)",
      who));
}

void WindowSpec::require_lane_slots(const std::string& who) const {
  if (layout == Layout::kLanes) return;
  throw UnsupportedData(fmt::format(
      "{}: needs the nine lane-relative slots ([dataset.windows] layout = \"lanes\"); this "
      "dataset's windows are layout \"{}\" ({} agents, nearest first, no lanes)",
      who, layout_name(layout), slots));
}

void WindowSpec::require_lane_maneuvers(const std::string& who) const {
  if (maneuver && maneuver_rule == ManeuverRule::kLanes && lane_feasible) return;
  throw UnsupportedData(fmt::format(
      "{}: needs lane-change maneuvers and lane feasibility ([dataset.windows] maneuver = "
      "\"lanes\" on a dataset with lanes); this dataset's maneuvers are \"{}\"",
      who, maneuver ? maneuver_rule_name(maneuver_rule) : "none"));
}

void WindowSpec::require_maneuvers(const std::string& who) const {
  if (maneuver) return;
  throw UnsupportedData(
      fmt::format("{}: trains on maneuver labels (batch.maneuver), which this dataset "
                  "does not give",
                  who));
}

void WindowSpec::check_road(const Batch& batch, const std::string& who) const {
  check(batch, who);
  if (!batch.has_road())
    throw Error(fmt::format("{}: reads road context, got a batch without batch.lanes", who));
}

void WindowSpec::check(const Batch& batch, const std::string& who) const {
  const double rate = batch.dt > 0 ? 1.0 / batch.dt : 0.0;
  const int64_t agents = batch.history.defined() ? batch.history.size(1) : -1;
  if (batch.history_frames() == history && batch.future_frames() == future && agents == slots &&
      std::fabs(rate - frame_rate) < 1e-6)
    return;
  throw Error(fmt::format(
      "{}: built for windows of {} ({} agents), got a batch with T {}, F {} at {:g} Hz ({} agents)",
      who, describe(), slots, batch.history_frames(), batch.future_frames(), rate, agents));
}

}  // namespace zoo
