// The HighD reader: files, meta data, carriageway geometry and the tracks.
//
// Geometry. HighD's image frame has x to the right and y DOWN; x, y of a
// row are the bounding box's top-left corner, `width` its extent along x and
// `height` along y, so the centre is (x + width/2, y + height/2). laneIds
// count the intervals between markings from the top of the image across
// both carriageways: 1 is above the first upper marking, the upper lanes are
// 2..a+1 (a = upper markings - 1), a+2 is the median, the lower lanes are
// a+3..a+b+2 (b = lower markings - 1). Example with 3 + 3 lanes:
//
//   image y   marking                      laneId  road frame (recording.h)
//      |   ======================== upper[0]      y = 0 (right edge of upper)
//      |     <-- upper, drivingDirection 1   2     lane 2 (rightmost)
//      |   - - - - - - - - - - - -  upper[1]
//      |     <--                             3     lane 1
//      |   - - - - - - - - - - - -  upper[2]
//      |     <--                             4     lane 0 (leftmost)
//      |   ======================== upper[3]      y = upper[3] - upper[0]
//      |          median                     5     (no lane)
//      |   ======================== lower[0]      y = lower[3] - lower[0]
//      |     --> lower, drivingDirection 2   6     lane 0 (leftmost)
//      |   - - - - - - - - - - - -  lower[1]
//      |     -->                             7     lane 1
//      |   - - - - - - - - - - - -  lower[2]
//      v     -->                             8     lane 2 (rightmost)
//          ======================== lower[3]      y = 0 (right edge of lower)
//
// Road frame per carriageway: the lower one drives towards +x, so x_road =
// x_c and y_road = lower[b] - y_c (image y down = to the right of travel);
// the upper one drives towards -x, so it is rotated by 180°: x_road = -x_c
// and y_road = y_c - upper[0]. Either way y_road = 0 on the carriageway's
// RIGHT edge and grows to the left (as the synthetic highway), and x_road of
// the upper carriageway is negative (-image width .. 0). Velocities take the
// same signs. Neighbour ids are HighD's, which are relative to the vehicle's
// own direction of travel ("left" = the lane to the left in the direction of
// travel), so they go to the slots of recording.h unchanged.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <unordered_map>

#include <zoo/datasets/csv.h>
#include <zoo/datasets/highd.h>
#include <zoo/error.h>

#include "highd_resample.h"

namespace zoo::data {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTracksSuffix = "_tracks.csv";
constexpr std::array<const char*, 8> kNeighbourColumns = {
    "precedingId",     "followingId",      "leftPrecedingId",  "leftAlongsideId",
    "leftFollowingId", "rightPrecedingId", "rightAlongsideId", "rightFollowingId"};

// One driving direction of one recording.
struct Carriageway {
  const char* label = "";  // "upper" / "lower"
  double x_sign = 1.0;     // x_road = x_sign * x_c
  double y_sign = 1.0;     // y_road = y_sign * (y_c - y_origin)
  double y_origin = 0.0;   // image y of the right edge of travel
  int64_t first_lane = 0;  // laneId of the top lane in the image
  int num_lanes = 0;
  bool leftmost_on_top = false;
  std::vector<double> markings;  // road frame, left to right
  std::vector<Track> tracks;     // as recorded, in the road frame

  // Lane 0 = leftmost in travel from a laneId, or -1 if not on this side.
  int lane_of(int64_t lane_id) const {
    const int64_t from_top = lane_id - first_lane;
    if (from_top < 0 || from_top >= num_lanes) return -1;
    return static_cast<int>(leftmost_on_top ? from_top : num_lanes - 1 - from_top);
  }
};

struct VehicleMeta {
  int direction = 0;  // index into the carriageways: 0 upper, 1 lower
  double length = 0, width = 0;
  std::size_t frames = 0;  // numFrames when given: the capacity to reserve
  int track = -1;          // index into the carriageway's tracks, once seen
};

// A ';'-separated list of at least 2 strictly increasing image y values.
std::vector<double> parse_markings(const CsvReader& csv, int column) {
  std::string_view text = csv.text(column);
  std::vector<double> ys;
  bool ok = true;
  while (ok) {
    const std::size_t end = std::min(text.find(';'), text.size());
    double v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + end, v);
    ok = end > 0 && ec == std::errc() && ptr == text.data() + end && std::isfinite(v) &&
         (ys.empty() || v > ys.back());
    ys.push_back(v);
    if (end == text.size()) break;
    text.remove_prefix(end + 1);
  }
  if (!ok || ys.size() < 2) {
    csv.fail(column, fmt::format("expected at least 2 increasing ';'-separated image y values, "
                                 "got '{}'",
                                 csv.text(column)));
  }
  return ys;
}

// recordingMeta -> the two carriageways and the recorded frame rate.
double read_recording_meta(const fs::path& file, std::array<Carriageway, 2>& sides) {
  CsvReader csv(file);
  const int rate_col = csv.require("frameRate");
  const int upper_col = csv.require("upperLaneMarkings");
  const int lower_col = csv.require("lowerLaneMarkings");
  if (!csv.next()) throw Error(file.string() + ": no data row (expected one recording)");
  const double rate = csv.number(rate_col);
  if (rate <= 0) csv.fail(rate_col, fmt::format("expected a positive rate, got '{}'", rate));
  const std::vector<double> upper = parse_markings(csv, upper_col);
  const std::vector<double> lower = parse_markings(csv, lower_col);
  Carriageway& up = sides[0];
  up.label = "upper";
  up.x_sign = -1.0;
  up.y_sign = 1.0;
  up.y_origin = upper.front();
  up.first_lane = 2;
  up.num_lanes = static_cast<int>(upper.size()) - 1;
  up.leftmost_on_top = false;
  for (auto it = upper.rbegin(); it != upper.rend(); ++it)
    up.markings.push_back(*it - upper.front());
  Carriageway& low = sides[1];
  low.label = "lower";
  low.x_sign = 1.0;
  low.y_sign = -1.0;
  low.y_origin = lower.back();
  low.first_lane = up.first_lane + up.num_lanes + 1;  // past the median
  low.num_lanes = static_cast<int>(lower.size()) - 1;
  low.leftmost_on_top = true;
  for (double y : lower)
    low.markings.push_back(lower.back() - y);
  return rate;
}

std::unordered_map<int64_t, VehicleMeta> read_tracks_meta(const fs::path& file) {
  CsvReader csv(file);
  const int id_col = csv.require("id");
  const int width_col = csv.require("width");
  const int height_col = csv.require("height");
  const int dir_col = csv.require("drivingDirection");
  const int frames_col = csv.find("numFrames");  // optional, only to reserve memory
  std::unordered_map<int64_t, VehicleMeta> meta;
  while (csv.next()) {
    const int64_t id = csv.integer(id_col);
    const int64_t dir = csv.integer(dir_col);
    if (dir != 1 && dir != 2) {
      csv.fail(dir_col, fmt::format("expected 1 (upper, towards -x) or 2 (lower, towards +x), "
                                    "got {}",
                                    dir));
    }
    VehicleMeta m;
    m.direction = static_cast<int>(dir) - 1;
    m.length = csv.number(width_col);  // HighD's width is along x, the direction of travel
    m.width = csv.number(height_col);
    if (frames_col >= 0) {
      const int64_t n = csv.integer(frames_col);
      m.frames = static_cast<std::size_t>(std::clamp<int64_t>(n, 0, 1 << 20));
    }
    if (!meta.emplace(id, m).second) csv.fail(id_col, fmt::format("id {} repeats", id));
  }
  return meta;
}

struct TrackColumns {
  int frame, id, x, y, width, height, vx, vy, lane;
  std::array<int, 8> neighbours;
  explicit TrackColumns(const CsvReader& csv)
      : frame(csv.require("frame")),
        id(csv.require("id")),
        x(csv.require("x")),
        y(csv.require("y")),
        width(csv.require("width")),
        height(csv.require("height")),
        vx(csv.require("xVelocity")),
        vy(csv.require("yVelocity")),
        lane(csv.require("laneId")) {
    for (std::size_t k = 0; k < neighbours.size(); ++k)
      neighbours[k] = csv.require(kNeighbourColumns[k]);
  }
};

// Every row of the tracks file into its carriageway's track, in the road
// frame and at the recorded rate.
void read_tracks(const fs::path& file, const std::string& meta_name,
                 std::unordered_map<int64_t, VehicleMeta>& meta,
                 std::array<Carriageway, 2>& sides) {
  CsvReader csv(file);
  const TrackColumns col(csv);
  int64_t last_id = 0;
  VehicleMeta* vehicle = nullptr;
  while (csv.next()) {
    const int64_t id = csv.integer(col.id);
    if (!vehicle || id != last_id) {
      auto it = meta.find(id);
      if (it == meta.end()) csv.fail(col.id, fmt::format("id {} is not in {}", id, meta_name));
      vehicle = &it->second;
      last_id = id;
    }
    Carriageway& side = sides[static_cast<std::size_t>(vehicle->direction)];
    if (vehicle->track < 0) {
      vehicle->track = static_cast<int>(side.tracks.size());
      Track& t = side.tracks.emplace_back();
      t.id = id;
      t.vehicle = id;
      t.length = vehicle->length;
      t.width = vehicle->width;
      t.reserve(vehicle->frames, true);
    }
    Track& t = side.tracks[static_cast<std::size_t>(vehicle->track)];
    const int64_t frame = csv.integer(col.frame);
    if (frame < 0) csv.fail(col.frame, fmt::format("negative frame {}", frame));
    if (!t.frame.empty() && frame <= t.frame.back()) {
      csv.fail(col.frame, fmt::format("frame {} of id {} repeats or goes back (previous frame {}); "
                                      "rows must be sorted by id, then frame",
                                      frame, id, t.frame.back()));
    }
    const int64_t lane_id = csv.integer(col.lane);
    const int lane = side.lane_of(lane_id);
    if (lane < 0) {
      csv.fail(col.lane, fmt::format("laneId {} is not a lane of the {} carriageway (laneIds "
                                     "{}..{} from the recording's lane markings)",
                                     lane_id, side.label, side.first_lane,
                                     side.first_lane + side.num_lanes - 1));
    }
    const double x_c = csv.number(col.x) + 0.5 * csv.number(col.width);
    const double y_c = csv.number(col.y) + 0.5 * csv.number(col.height);
    t.frame.push_back(frame);
    t.x.push_back(side.x_sign * x_c);
    t.y.push_back(side.y_sign * (y_c - side.y_origin));
    t.vx.push_back(side.x_sign * csv.number(col.vx));
    t.vy.push_back(side.y_sign * csv.number(col.vy));
    t.lane.push_back(lane);
    NeighbourIds& ids = t.neighbours.emplace_back();
    for (std::size_t k = 0; k < ids.size(); ++k)
      ids[k] = csv.integer(col.neighbours[k]);
  }
}

// The recordings of one NN_tracks.csv (upper, then lower).
void read_recording(const fs::path& tracks_file, const HighdOptions& options,
                    std::vector<Recording>& out) {
  const std::string name = tracks_file.filename().string();
  const std::string prefix = name.substr(0, name.size() - kTracksSuffix.size());
  const fs::path tracks_meta = tracks_file.parent_path() / (prefix + "_tracksMeta.csv");
  const fs::path recording_meta = tracks_file.parent_path() / (prefix + "_recordingMeta.csv");
  for (const fs::path& beside : {tracks_meta, recording_meta}) {
    std::error_code ec;
    if (!fs::is_regular_file(beside, ec)) {
      throw Error(fmt::format("{}: missing {} beside it", tracks_file.string(),
                              beside.filename().string()));
    }
  }
  std::array<Carriageway, 2> sides;
  const double rate = read_recording_meta(recording_meta, sides);
  if (options.frame_rate > rate) {
    throw Error(fmt::format("{}: HighD frame_rate {} is above the recording's frameRate {}",
                            recording_meta.string(), options.frame_rate, rate));
  }
  std::unordered_map<int64_t, VehicleMeta> meta = read_tracks_meta(tracks_meta);
  read_tracks(tracks_file, tracks_meta.filename().string(), meta, sides);
  std::array<bool, 2> has_vehicles = {false, false};
  for (const auto& entry : meta)
    has_vehicles[static_cast<std::size_t>(entry.second.direction)] = true;
  for (std::size_t d = 0; d < sides.size(); ++d) {
    if (!has_vehicles[d]) continue;
    Carriageway& side = sides[d];
    Recording& rec = out.emplace_back();
    rec.name = fmt::format("highd-{}-{}", prefix, side.label);
    rec.frame_rate = options.frame_rate;
    rec.num_lanes = side.num_lanes;
    rec.lane_markings = side.markings;
    for (const Track& raw : side.tracks) {
      Track t = highd::resample(raw, rate, options.frame_rate, options.min_x, options.max_x);
      if (t.size() > 0) rec.tracks.push_back(std::move(t));
    }
    std::sort(rec.tracks.begin(), rec.tracks.end(),
              [](const Track& a, const Track& b) { return a.id < b.id; });
  }
}

bool is_tracks_file(const fs::path& path) {
  const std::string name = path.filename().string();
  return name.size() > kTracksSuffix.size() &&
         name.compare(name.size() - kTracksSuffix.size(), kTracksSuffix.size(), kTracksSuffix) == 0;
}

// Folders -> their *_tracks.csv in name order; files as given.
std::vector<fs::path> tracks_files(const std::vector<fs::path>& inputs) {
  std::vector<fs::path> files;
  for (const fs::path& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<fs::path> found;
      for (const fs::directory_entry& e : fs::directory_iterator(input, ec)) {
        if (e.is_regular_file(ec) && is_tracks_file(e.path())) found.push_back(e.path());
      }
      if (ec)
        throw Error(fmt::format("{}: cannot list the folder: {}", input.string(), ec.message()));
      if (found.empty()) throw Error(input.string() + ": no *_tracks.csv in this folder");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (!fs::exists(input, ec)) {
      throw Error(input.string() + ": not found (expected a folder or an NN_tracks.csv file)");
    } else if (!is_tracks_file(input)) {
      throw Error(input.string() + ": expected a folder or an NN_tracks.csv file");
    } else {
      files.push_back(input);
    }
  }
  return files;
}

}  // namespace

std::vector<Recording> read_highd(const std::vector<fs::path>& inputs,
                                  const HighdOptions& options) {
  if (!(options.frame_rate > 0) || !std::isfinite(options.frame_rate))
    throw Error(
        fmt::format("HighD frame_rate must be a positive number (got {})", options.frame_rate));
  if (!(options.min_x <= options.max_x))
    throw Error(
        fmt::format("HighD min_x ({}) must not exceed max_x ({})", options.min_x, options.max_x));
  std::vector<Recording> out;
  for (const fs::path& file : tracks_files(inputs))
    read_recording(file, options, out);
  return out;
}

}  // namespace zoo::data
