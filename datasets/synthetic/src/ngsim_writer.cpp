// Original NGSIM export writer (25 columns, feet, 10 Hz). Local_X is the
// lateral position of the front centre from the left road edge (growing to
// the right), Local_Y the longitudinal position of the front bumper;
// Global_X/Y are Local_X/Y shifted by a fixed offset; Global_Time is
// milliseconds from a fixed epoch (kEpochMs) at frame 0; Space_Headway is
// front-to-front (ft), Time_Headway = Space_Headway / v_Vel (0 without a
// leader, 9999.99 when standing); v_Class 2 = car, 3 = truck; Direction 2,
// Movement 1; zones, Int_ID, Section_ID 0.
#include <cmath>
#include <string>

#include <zoo/datasets/synthetic/writers.h>

#include <zoo/atomic_file.h>
#include "csv_text.h"
#include "recording_index.h"

namespace zoo::data::synthetic {
namespace {

constexpr double kFoot = 0.3048;                              // m
constexpr std::int64_t kEpochMs = 1113433200000;              // 2005-04-13 23:00 UTC
constexpr double kGlobalX = 6451000.0, kGlobalY = 1873000.0;  // ft

}  // namespace

void write_ngsim(const Recording& recording, const std::filesystem::path& file) {
  check_writable(recording, 10.0, file.string());
  if (file.has_parent_path()) ensure_directory(file.parent_path());
  const RecordingIndex index(recording);
  const Recording& rec = index.recording();
  const double left_edge = rec.lane_markings.front();

  AtomicFile f(file);
  std::string& out = f.buffer();
  out +=
      "Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,Global_Y,"
      "v_length,v_Width,v_Class,v_Vel,v_Acc,Lane_ID,O_Zone,D_Zone,Int_ID,Section_ID,"
      "Direction,Movement,Preceding,Following,Space_Headway,Time_Headway,Location\n";
  for (const Track& t : rec.tracks) {
    std::vector<double> speed(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      speed[i] = std::hypot(t.vx[i], t.vy[i]);
    const std::int64_t v_class = is_truck_length(t.length) ? 3 : 2;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Headway h = headway(index, t, i);
      const double local_x = (left_edge - t.y[i]) / kFoot;
      const double local_y = (t.x[i] + 0.5 * t.length) / kFoot;
      const double vel = speed[i] / kFoot;
      const double space = h.valid ? h.front_to_front / kFoot : 0.0;
      const double time = !h.valid ? 0.0 : vel > 0.0 ? space / vel : 9999.99;
      put(out, t.id), out += ',';
      put(out, t.frame[i]), out += ',';
      put(out, static_cast<std::int64_t>(t.size())), out += ',';
      put(out, kEpochMs + std::llround(static_cast<double>(t.frame[i]) * 1000.0 / rec.frame_rate));
      out += ',';
      put(out, local_x, 3), out += ',';
      put(out, local_y, 3), out += ',';
      put(out, kGlobalX + local_x, 3), out += ',';
      put(out, kGlobalY + local_y, 3), out += ',';
      put(out, t.length / kFoot, 1), out += ',';
      put(out, t.width / kFoot, 1), out += ',';
      put(out, v_class), out += ',';
      put(out, vel, 2), out += ',';
      put(out, time_derivative(t, speed, i, rec.frame_rate) / kFoot, 2), out += ',';
      put(out, std::int64_t{t.lane[i] >= 0 ? t.lane[i] + 1 : 0});
      out += ",0.0,0.0,0.0,0.0,2.0,1.0,";
      put(out, t.neighbours[i][0]), out += ',';
      put(out, t.neighbours[i][1]), out += ',';
      put(out, space, 2), out += ',';
      put(out, time, 2);
      out += ",synthetic\n";
      f.flush_if_large();
    }
  }
  f.commit();
}

}  // namespace zoo::data::synthetic
