// NGSIM files -> rows in the road frame: layout detection from the header,
// unit conversion, the lane, segment and location rules of NgsimOptions.
// Grouping into tracks is ngsim_tracks.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string_view>

#include <zoo/error.h>

#include "ngsim_rows.h"
#include "zoo/datasets/csv.h"
#include "zoo/datasets/ngsim.h"

namespace zoo::data {
namespace {

using ngsim::Row;
using ngsim::Rows;

constexpr double kFoot = 0.3048;  // m
// The metric variant has no vehicle sizes: a typical car.
constexpr double kDefaultLength = 4.5, kDefaultWidth = 1.8;  // m

// Column indices of one file; -1 where the layout has none.
struct Columns {
  bool original = false;  // original export (feet, Lane_ID) vs metric variant
  int vehicle = -1, frame = -1, time = -1, local_x = -1, local_y = -1, speed = -1;
  int length = -1, width = -1, lane = -1, location = -1;
};

Columns detect_layout(const CsvReader& csv) {
  Columns c;
  if (csv.find("Local_X") >= 0 || csv.find("Local_Y") >= 0) {
    c.original = true;
    c.local_x = csv.require("Local_X");
    c.local_y = csv.require("Local_Y");
    c.speed = csv.require("v_Vel");
    c.length = csv.require("v_length");
    c.width = csv.require("v_Width");
    c.lane = csv.require("Lane_ID");
    c.location = csv.find("Location");
  } else if (csv.find("local_x(m)") >= 0 || csv.find("local_y(m)") >= 0) {
    c.local_x = csv.require("local_x(m)");
    c.local_y = csv.require("local_y(m)");
    c.speed = csv.require("v_Vel(m)");
  } else {
    throw Error(csv.file() +
                ": unknown NGSIM layout: expected the columns Local_X/Local_Y (original "
                "export) or local_x(m)/local_y(m) (metric variant)");
  }
  c.vehicle = csv.require("Vehicle_ID");
  c.frame = csv.require("Frame_ID");
  c.time = csv.require("Global_Time");
  return c;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char p, char q) {
           return std::tolower(static_cast<unsigned char>(p)) ==
                  std::tolower(static_cast<unsigned char>(q));
         });
}

// "us101_sample.csv.gz" -> "us101_sample".
std::string stem_of(const std::filesystem::path& file) {
  std::filesystem::path p = file.filename();
  if (p.extension() == ".gz") p = p.stem();
  return p.stem().string();
}

void check_options(const NgsimOptions& o, std::size_t files) {
  if (files == 0) throw Error("NGSIM: no files given");
  if (!(o.lane_width > 0 && std::isfinite(o.lane_width)))
    throw Error(fmt::format("NGSIM: lane_width: expected metres > 0, got {}", o.lane_width));
  if (o.main_lanes < 1)
    throw Error(fmt::format("NGSIM: main_lanes: expected an integer >= 1, got {}", o.main_lanes));
  if (o.auxiliary != "drop" && o.auxiliary != "clip")
    throw Error("NGSIM: auxiliary: expected 'drop' or 'clip', got '" + o.auxiliary + "'");
  if (!(o.min_x < o.max_x))
    throw Error(fmt::format("NGSIM: min_x, max_x: expected min_x < max_x, got {} and {}", o.min_x,
                            o.max_x));
}

// Reads one file's rows into `out`, applying the options' rules per row.
class FileReader {
 public:
  FileReader(const std::filesystem::path& file, const NgsimOptions& o, Rows& out, NgsimStats& s)
      : csv_(file), c_(detect_layout(csv_)), o_(o), out_(out), stats_(s) {
    if (!o_.location.empty() && c_.location < 0) {
      throw Error(fmt::format("{}: location '{}' given but the file has no Location column{}",
                              csv_.file(), o_.location,
                              c_.original ? "" : " (metric variant: leave location empty)"));
    }
    if (c_.location < 0) current_ = location_index(stem_of(file), false);
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(file, ec);
    if (!ec) out_.rows.reserve(out_.rows.size() + bytes / 80);  // rows are ~100+ bytes
  }

  void read() {
    while (csv_.next()) {
      ++stats_.rows;
      if (c_.location >= 0 && !select_location()) {
        ++stats_.other_location;
        continue;
      }
      Row r;
      r.location = current_;
      r.vehicle = csv_.integer(c_.vehicle);
      if (r.vehicle < 1 || r.vehicle >= INT64_MAX / ngsim::kRunsPerVehicle)
        csv_.fail(c_.vehicle, fmt::format("expected a vehicle id >= 1, got {}", r.vehicle));
      // Frame_ID is checked but not used: frames come from Global_Time.
      const int64_t frame_id = csv_.integer(c_.frame);
      if (frame_id < 0) csv_.fail(c_.frame, fmt::format("expected a frame >= 0, got {}", frame_id));
      r.time = csv_.integer(c_.time);
      if (r.time < 0) csv_.fail(c_.time, fmt::format("expected a time >= 0 (ms), got {}", r.time));
      convert(r);
      out_.t0[static_cast<std::size_t>(current_)] =
          std::min(out_.t0[static_cast<std::size_t>(current_)], r.time);
      out_.rows.push_back(r);
    }
  }

 private:
  // Positions, sizes, speed and lane in the road frame, and the options'
  // auxiliary-lane and segment rules.
  void convert(Row& r) const {
    const double unit = c_.original ? kFoot : 1.0;
    const double local_x = csv_.number(c_.local_x) * unit;
    const double local_y = csv_.number(c_.local_y) * unit;
    r.speed = csv_.number(c_.speed) * unit;
    r.length = c_.original ? positive(c_.length) * unit : kDefaultLength;
    r.width = c_.original ? positive(c_.width) * unit : kDefaultWidth;
    // Local_Y is the front bumper: the centre is half a length behind.
    r.x = local_y - 0.5 * r.length;
    // Local_X grows to the right from the left edge; y grows to the left.
    r.y = -local_x;
    if (c_.original) {
      // Lane_ID 1 is the leftmost lane -> lane 0.
      const int64_t id = csv_.integer(c_.lane);
      if (id < 1)
        csv_.fail(c_.lane, fmt::format("expected a lane >= 1 (1 = leftmost), got {}", id));
      r.lane = static_cast<int>(std::min<int64_t>(id - 1, o_.main_lanes));
    } else {
      // Lanes from the lateral position; left of the left edge (noise) is lane 0.
      const double lane = std::floor(local_x / o_.lane_width);
      r.lane = lane < 0 ? 0 : static_cast<int>(std::min<double>(lane, o_.main_lanes));
    }
    if (r.lane >= o_.main_lanes) {
      ++stats_.auxiliary;
      r.lane = -1;
      if (o_.auxiliary == "drop") r.dropped = true;
    }
    if (!(r.x >= o_.min_x && r.x <= o_.max_x)) {
      ++stats_.outside_segment;
      r.dropped = true;
    }
  }

  double positive(int column) const {
    const double v = csv_.number(column);
    if (!(v > 0)) csv_.fail(column, fmt::format("expected a size > 0 (ft), got {}", v));
    return v;
  }

  // Sets current_ from the Location field; false when the filter rejects it.
  // The last value is cached, so a file of one location compares once a row.
  bool select_location() {
    const std::string_view name = csv_.text(c_.location);
    if (!last_name_.empty() && name == last_name_) return last_selected_;
    last_name_ = name;
    last_selected_ = o_.location.empty() || equal_ignoring_case(name, o_.location);
    if (last_selected_) current_ = location_index(last_name_, true);
    return last_selected_;
  }

  // Files without a Location column share one recording (key "", named
  // after the first of them); each Location value is its own recording.
  int location_index(const std::string& name, bool from_column) {
    const std::string key = from_column ? name : std::string();
    for (std::size_t i = 0; i < out_.keys.size(); ++i)
      if (out_.keys[i] == key) return static_cast<int>(i);
    out_.keys.push_back(key);
    out_.locations.push_back(name);
    out_.t0.push_back(INT64_MAX);
    return static_cast<int>(out_.keys.size() - 1);
  }

  CsvReader csv_;
  const Columns c_;
  const NgsimOptions& o_;
  Rows& out_;
  NgsimStats& stats_;
  int current_ = 0;
  std::string last_name_;
  bool last_selected_ = false;
};

}  // namespace

std::vector<Recording> read_ngsim(const std::vector<std::filesystem::path>& files,
                                  const NgsimOptions& options, NgsimStats* stats) {
  check_options(options, files.size());
  NgsimStats local;
  NgsimStats& s = stats ? *stats : local;
  s = NgsimStats{};
  Rows rows;
  for (const auto& file : files)
    FileReader(file, options, rows, s).read();
  if (!options.location.empty() && rows.locations.empty()) {
    throw Error(fmt::format("NGSIM: no rows with Location '{}' in {}{}", options.location,
                            files.front().string(),
                            files.size() > 1 ? " and the other files" : ""));
  }
  return ngsim::build_recordings(rows, options, s);
}

}  // namespace zoo::data
