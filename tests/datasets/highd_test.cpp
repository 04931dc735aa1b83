// The HighD reader: a round trip through the synthetic highway's HighD
// writer, hand-written file sets for both carriageways, resampling, gaps,
// lane changes and every error message.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <zoo/datasets/highd.h>
#include <zoo/datasets/synthetic/simulator.h>
#include <zoo/datasets/synthetic/writers.h>

#include "test_util.h"

namespace {

using zoo::data::HighdOptions;
using zoo::data::NeighbourIds;
using zoo::data::read_highd;
using zoo::data::Recording;
using zoo::test::error_of;
using zoo::test::TempDir;

// 2 + 2 lanes: upper laneIds 2 (top) and 3, median 4, lower laneIds 5 and 6.
constexpr const char* kUpper = "8.00;11.00;14.00";
constexpr const char* kLower = "17.00;20.50;24.00";

struct Row {
  int64_t frame, id;
  double x, y;  // image top-left corner; the box is 4 m along x and 2 m along y
  double vx, vy;
  int64_t lane_id;
  NeighbourIds neighbours = {};
};

struct Vehicle {
  int64_t id;
  int direction;
};

std::string tracks_csv(const std::vector<Row>& rows) {
  std::string s =
      "frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration,"
      "frontSightDistance,backSightDistance,dhw,thw,ttc,precedingXVelocity,precedingId,"
      "followingId,leftPrecedingId,leftAlongsideId,leftFollowingId,rightPrecedingId,"
      "rightAlongsideId,rightFollowingId,laneId\n";
  for (const Row& r : rows) {
    s += fmt::format("{},{},{},{},4,2,{},{},0,0,0,0,0,0,0,0", r.frame, r.id, r.x, r.y, r.vx, r.vy);
    for (int64_t n : r.neighbours)
      s += fmt::format(",{}", n);
    s += fmt::format(",{}\n", r.lane_id);
  }
  return s;
}

// Writes NN_tracks.csv, NN_tracksMeta.csv, NN_recordingMeta.csv; returns the tracks file.
std::filesystem::path write_set(const TempDir& dir, const std::vector<Row>& rows,
                                const std::vector<Vehicle>& vehicles,
                                const std::string& upper = kUpper,
                                const std::string& lower = kLower,
                                const std::string& prefix = "01") {
  std::string meta = "id,width,height,initialFrame,finalFrame,numFrames,class,drivingDirection\n";
  for (const Vehicle& v : vehicles)
    meta += fmt::format("{},4.00,2.00,1,1,1,Car,{}\n", v.id, v.direction);
  dir.write(prefix + "_tracksMeta.csv", meta);
  dir.write(
      prefix + "_recordingMeta.csv",
      fmt::format("id,frameRate,upperLaneMarkings,lowerLaneMarkings\n1,25,{},{}\n", upper, lower));
  return dir.write(prefix + "_tracks.csv", tracks_csv(rows));
}

HighdOptions at(double rate) {
  HighdOptions o;
  o.frame_rate = rate;
  return o;
}

// The one track of the one recording in `dir`, by value.
zoo::data::Track only_track(const TempDir& dir, double rate) {
  const std::vector<Recording> recs = read_highd({dir.path}, at(rate));
  EXPECT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs.at(0).tracks.size(), 1u);
  return recs.at(0).tracks.at(0);
}

TEST(Highd, RoundTripFromTheSimulator) {
  zoo::data::synthetic::SimulationOptions sim;
  sim.minutes = 1.0;
  sim.frame_rate = 25.0;
  const Recording truth = zoo::data::synthetic::simulate(sim);
  TempDir dir;
  zoo::data::synthetic::write_highd(truth, dir.path, 7);
  const std::vector<Recording> recs = read_highd({dir.path}, at(25.0));
  ASSERT_EQ(recs.size(), 1u);  // the writer's upper carriageway has no vehicle
  const Recording& rec = recs[0];
  EXPECT_EQ(rec.name, "highd-07-lower");
  EXPECT_EQ(rec.frame_rate, 25.0);
  ASSERT_EQ(rec.num_lanes, truth.num_lanes);
  ASSERT_EQ(rec.lane_markings.size(), truth.lane_markings.size());
  for (std::size_t k = 0; k < rec.lane_markings.size(); ++k)
    EXPECT_NEAR(rec.lane_markings[k], truth.lane_markings[k], 0.0101);  // 2 decimals each
  ASSERT_EQ(rec.tracks.size(), truth.tracks.size());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < rec.tracks.size(); ++i) {
    const auto& t = rec.tracks[i];
    const auto& s = truth.tracks[i];  // both sorted by id
    ASSERT_EQ(t.id, s.id);
    EXPECT_NEAR(t.length, s.length, 0.006);
    EXPECT_NEAR(t.width, s.width, 0.006);
    ASSERT_EQ(t.size(), s.size()) << "track " << t.id;
    for (std::size_t k = 0; k < t.size(); ++k) {
      // Recorded frame f is at time (f - 1) / 25 s: output frame f - 1.
      ASSERT_EQ(t.frame[k], s.frame[k] - 1);
      // 3 decimals for x, y, 2 for the box size (halved for the centre) and
      // the markings (the origin of y).
      ASSERT_NEAR(t.x[k], s.x[k], 0.004) << "track " << t.id << " sample " << k;
      ASSERT_NEAR(t.y[k], s.y[k], 0.0081) << "track " << t.id << " sample " << k;
      ASSERT_NEAR(t.vx[k], s.vx[k], 0.0006);
      ASSERT_NEAR(t.vy[k], s.vy[k], 0.0006);
      ASSERT_EQ(t.lane[k], s.lane[k]);
      ASSERT_EQ(t.neighbours[k], s.neighbours[k]);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000u);
}

TEST(Highd, ResamplesTo10HzFromFramesAtOrBeforeEachTime) {
  // x = frame^2 (not linear, so the rule is visible); the lane changes at
  // recorded frame 4 and the preceding id at frame 9.
  std::vector<Row> rows;
  for (int64_t f = 1; f <= 11; ++f) {
    NeighbourIds n = {f < 9 ? 5 : 6, 0, 0, 0, 0, 0, 0, 0};
    rows.push_back(
        {f, 1, double(f * f), 18.0 + 0.1 * double(f), 25.0 + double(f), 0.1, f < 4 ? 6 : 5, n});
  }
  TempDir dir;
  write_set(dir, rows, {{1, 2}});
  const auto recs = read_highd({dir.path}, at(10.0));
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].frame_rate, 10.0);
  ASSERT_EQ(recs[0].tracks.size(), 1u);
  const auto& t = recs[0].tracks[0];
  // Output frame k is at 0.1 k s = recorded frame 1 + 2.5 k.
  ASSERT_EQ(t.frame, (std::vector<int64_t>{0, 1, 2, 3, 4}));
  // Between two recorded frames: the earlier one moved on along the
  // difference to the frame before it, never towards the frame after.
  auto x_at = [](double f) {
    const double lo = std::floor(f);
    return lo * lo + (f - lo) * (lo * lo - (lo - 1) * (lo - 1)) + 2.0;  // + half the box length
  };
  const std::vector<double> u = {1.0, 3.5, 6.0, 8.5, 11.0};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(t.x[k], x_at(u[k]), 1e-9) << k;
    EXPECT_NEAR(t.y[k], 24.0 - (18.0 + 0.1 * u[k] + 1.0), 1e-9) << k;  // linear: exact
    EXPECT_NEAR(t.vx[k], 25.0 + std::floor(u[k]), 1e-9) << k;          // held
    EXPECT_NEAR(t.vy[k], -0.1, 1e-12) << k;
  }
  // Lane and neighbours of the recorded frame at or before: 3.5 -> 3, 8.5 -> 8.
  EXPECT_EQ(t.lane, (std::vector<int>{1, 1, 0, 0, 0}));
  std::vector<int64_t> preceding;
  for (const NeighbourIds& n : t.neighbours)
    preceding.push_back(n[0]);
  EXPECT_EQ(preceding, (std::vector<int64_t>{5, 5, 5, 5, 6}));
}

TEST(Highd, TrackEndsAndStartsAt10HzFromThePastOnly) {
  // x = 10 f. Recorded 1..8: 8.5 is half an interval after the last frame,
  // so it is there (whether the vehicle is still there cannot come from
  // frames after 8.5); recorded 3..11: 3.5 has no frame before 3 to move on
  // from, so the track starts at 6.
  std::vector<Row> rows;
  for (int64_t f = 1; f <= 8; ++f)
    rows.push_back({f, 1, 10.0 * double(f), 20.0, 0.0, 0.0, 5});
  TempDir dir;
  write_set(dir, rows, {{1, 2}});
  const zoo::data::Track t = only_track(dir, 10.0);
  ASSERT_EQ(t.frame, (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_NEAR(t.x[3], 87.0, 1e-9);
  rows.clear();
  for (int64_t f = 3; f <= 11; ++f)
    rows.push_back({f, 1, 10.0 * double(f), 20.0, 0.0, 0.0, 5});
  TempDir late;
  write_set(late, rows, {{1, 2}});
  EXPECT_EQ(only_track(late, 10.0).frame, (std::vector<int64_t>{2, 3, 4}));
}

TEST(Highd, BothCarriagewaysInTheRoadFrame) {
  TempDir dir;
  // Vehicle 1, upper carriageway, drives towards -x in laneId 3 (next to the
  // median = its leftmost lane), drifting down in the image (to its left).
  // Vehicle 2, lower, drives towards +x in laneId 6 (its rightmost lane).
  // Vehicle 3, upper, laneId 2 (the top lane = its rightmost).
  std::vector<Row> rows;
  for (int64_t f = 1; f <= 3; ++f)
    rows.push_back(
        {f, 1, 300.0 - double(f), 11.5 + 0.1 * double(f), -25.0, 0.5, 3, {0, 0, 0, 0, 0, 3, 0, 0}});
  for (int64_t f = 1; f <= 3; ++f)
    rows.push_back({f, 2, 100.0 + double(f), 21.0, 30.0, -0.2, 6});
  rows.push_back({1, 3, 290.0, 8.5, -20.0, 0.0, 2, {0, 0, 1, 0, 0, 0, 0, 0}});
  write_set(dir, rows, {{1, 1}, {2, 2}, {3, 1}});
  const auto recs = read_highd({dir.path / "01_tracks.csv"}, at(25.0));
  ASSERT_EQ(recs.size(), 2u);
  const Recording& up = recs[0];
  const Recording& low = recs[1];
  EXPECT_EQ(up.name, "highd-01-upper");
  EXPECT_EQ(low.name, "highd-01-lower");
  EXPECT_EQ(up.num_lanes, 2);
  EXPECT_EQ(low.num_lanes, 2);
  EXPECT_EQ(up.lane_markings, (std::vector<double>{6.0, 3.0, 0.0}));   // left to right
  EXPECT_EQ(low.lane_markings, (std::vector<double>{7.0, 3.5, 0.0}));  // left to right
  ASSERT_EQ(up.tracks.size(), 2u);
  ASSERT_EQ(low.tracks.size(), 1u);

  const auto& a = up.tracks[0];
  ASSERT_EQ(a.id, 1);
  EXPECT_EQ(a.x, (std::vector<double>{-301.0, -300.0, -299.0}));  // increasing along travel
  EXPECT_NEAR(a.y[0], 11.6 + 1.0 - 8.0, 1e-9);  // from the upper right edge, image y down = left
  EXPECT_GT(a.y[2], a.y[0]);
  EXPECT_EQ(a.vx[0], 25.0);
  EXPECT_EQ(a.vy[0], 0.5);
  EXPECT_EQ(a.lane, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(a.neighbours[0][5], 3);  // its right-preceding vehicle is vehicle 3 in laneId 2
  const auto& c = up.tracks[1];
  EXPECT_EQ(c.lane, (std::vector<int>{1}));
  EXPECT_NEAR(c.y[0], 1.5, 1e-9);
  EXPECT_EQ(c.neighbours[0][2], 1);  // and vehicle 1 is its left-preceding one

  const auto& b = low.tracks[0];
  EXPECT_EQ(b.x, (std::vector<double>{103.0, 104.0, 105.0}));
  EXPECT_NEAR(b.y[0], 24.0 - 22.0, 1e-9);
  EXPECT_EQ(b.vx[0], 30.0);
  EXPECT_EQ(b.vy[0], 0.2);
  EXPECT_EQ(b.lane, (std::vector<int>{1, 1, 1}));
}

TEST(Highd, LaneChangeToTheLeft) {
  // Lower carriageway, from laneId 6 (right) to 5 (left): moving up in the image.
  std::vector<Row> rows;
  for (int64_t f = 1; f <= 10; ++f) {
    const double y = 21.0 - 0.4 * double(f);
    rows.push_back({f, 4, double(f), y, 30.0, -10.0, y + 1.0 < 20.5 ? 5 : 6});
  }
  TempDir dir;
  write_set(dir, rows, {{4, 2}});
  const zoo::data::Track t = only_track(dir, 25.0);
  EXPECT_EQ(t.lane, (std::vector<int>{1, 1, 1, 0, 0, 0, 0, 0, 0, 0}));
  for (std::size_t k = 1; k < t.size(); ++k)
    EXPECT_GT(t.y[k], t.y[k - 1]);
  EXPECT_EQ(t.vy[0], 10.0);
}

std::vector<Row> with_frames(const std::vector<int64_t>& frames) {
  std::vector<Row> rows;
  for (int64_t f : frames)
    rows.push_back({f,
                    1,
                    10.0 * double(f),
                    20.0,
                    50.0 + double(f),
                    0.0,
                    f < 4 ? 5 : 6,
                    {f, 0, 0, 0, 0, 0, 0, 0}});
  return rows;
}

TEST(Highd, LeavesMissingFramesAsGaps) {
  // Filling a hole would decide from the frame after it that the vehicle is
  // there: a missing recorded frame is a gap (the window builder masks it).
  TempDir dir;
  write_set(dir, with_frames({1, 2, 4, 5}), {{1, 2}});
  EXPECT_EQ(only_track(dir, 25.0).frame, (std::vector<int64_t>{0, 1, 3, 4}));
  TempDir longer;
  write_set(longer, with_frames({1, 2, 5, 6}), {{1, 2}});
  EXPECT_EQ(only_track(longer, 25.0).frame, (std::vector<int64_t>{0, 1, 4, 5}));
  // At 10 Hz: recorded 1, 3.5 (half an interval after 3), (6 is three
  // intervals after 3: no sample), 8.5, 11.
  TempDir dir10;
  write_set(dir10, with_frames({1, 2, 3, 7, 8, 9, 10, 11}), {{1, 2}});
  const zoo::data::Track t = only_track(dir10, 10.0);
  EXPECT_EQ(t.frame, (std::vector<int64_t>{0, 1, 3, 4}));
  EXPECT_NEAR(t.x[1], 37.0, 1e-9);  // 32 moved on by half of 32 - 22
  EXPECT_EQ(t.lane[1], 0);          // the lane of frame 3
  EXPECT_NEAR(t.x[2], 87.0, 1e-9);
}

TEST(Highd, KeepsTheStraightSegment) {
  TempDir dir;
  write_set(dir, with_frames({1, 2, 3, 4, 5, 6}), {{1, 2}});
  HighdOptions o = at(25.0);
  o.min_x = 25.0;  // x = 10 f + 2
  o.max_x = 52.0;
  EXPECT_EQ(read_highd({dir.path}, o).at(0).tracks.at(0).frame, (std::vector<int64_t>{2, 3, 4}));
  o.max_x = 26.0;  // nothing left: the track is dropped
  EXPECT_TRUE(read_highd({dir.path}, o).at(0).tracks.empty());
}

TEST(Highd, ErrorsNameTheFileLineAndColumn) {
  TempDir dir;
  const std::vector<Row> ok = with_frames({1, 2, 3});
  auto tracks = write_set(dir, ok, {{1, 2}});
  const std::string t = tracks.string();
  const std::string m = (dir.path / "01_tracksMeta.csv").string();
  const std::string r = (dir.path / "01_recordingMeta.csv").string();
  auto read = [&](double rate = 10.0) { read_highd({dir.path}, at(rate)); };
  EXPECT_EQ(error_of(read), "(no error)");
  EXPECT_EQ(error_of([&] { read(30.0); }),
            r + ": HighD frame_rate 30 is above the recording's frameRate 25");
  EXPECT_EQ(error_of([&] { read(0.0); }), "HighD frame_rate must be a positive number (got 0)");

  write_set(dir, ok, {{2, 2}});
  EXPECT_EQ(error_of(read), t + ":2: column 'id': id 1 is not in 01_tracksMeta.csv");
  write_set(dir, ok, {{1, 3}});
  EXPECT_EQ(error_of(read), m + ":2: column 'drivingDirection': expected 1 (upper, towards -x) or "
                                "2 (lower, towards +x), got 3");
  write_set(dir, with_frames({1, 2, 2}), {{1, 2}});
  EXPECT_EQ(error_of(read), t + ":4: column 'frame': frame 2 of id 1 repeats or goes back "
                                "(previous frame 2); rows must be sorted by id, then frame");
  write_set(dir, with_frames({1, 3, 2}), {{1, 2}});
  EXPECT_EQ(error_of(read), t + ":4: column 'frame': frame 2 of id 1 repeats or goes back "
                                "(previous frame 3); rows must be sorted by id, then frame");
  write_set(dir, with_frames({-1, 0}), {{1, 2}});
  EXPECT_EQ(error_of(read), t + ":2: column 'frame': negative frame -1");

  std::vector<Row> median = ok;
  median[1].lane_id = 4;
  write_set(dir, median, {{1, 2}});
  EXPECT_EQ(error_of(read), t + ":3: column 'laneId': laneId 4 is not a lane of the lower "
                                "carriageway (laneIds 5..6 from the recording's lane markings)");
  write_set(dir, ok, {{1, 1}});  // an upper vehicle in a lower lane
  EXPECT_EQ(error_of(read), t + ":2: column 'laneId': laneId 5 is not a lane of the upper "
                                "carriageway (laneIds 2..3 from the recording's lane markings)");

  for (std::string bad : {"8.00", "8.00;7.00", "8.00;;9.00", "8.00;abc", ""}) {
    write_set(dir, ok, {{1, 2}}, bad);
    EXPECT_EQ(error_of(read), r +
                                  ":2: column 'upperLaneMarkings': expected at least 2 increasing "
                                  "';'-separated image y values, got '" +
                                  bad + "'");
  }
  write_set(dir, ok, {{1, 2}}, kUpper, "17;x");
  EXPECT_EQ(error_of(read), r + ":2: column 'lowerLaneMarkings': expected at least 2 increasing "
                                "';'-separated image y values, got '17;x'");

  write_set(dir, ok, {{1, 2}});
  std::string text = tracks_csv(ok);
  text.replace(text.find("\n1,1,10,"), 8, "\n1,1,abc,");
  dir.write("01_tracks.csv", text);
  EXPECT_EQ(error_of(read), t + ":2: column 'x': expected a number, got 'abc'");

  write_set(dir, ok, {{1, 2}});
  std::filesystem::remove(dir.path / "01_tracksMeta.csv");
  EXPECT_EQ(error_of(read), t + ": missing 01_tracksMeta.csv beside it");
  write_set(dir, ok, {{1, 2}});
  std::filesystem::remove(dir.path / "01_recordingMeta.csv");
  EXPECT_EQ(error_of(read), t + ": missing 01_recordingMeta.csv beside it");

  TempDir empty;
  empty.write("notes.txt", "x");
  EXPECT_EQ(error_of([&] { read_highd({empty.path}, at(10.0)); }),
            empty.path.string() + ": no *_tracks.csv in this folder");
  EXPECT_EQ(error_of([&] { read_highd({empty.path / "notes.txt"}, at(10.0)); }),
            (empty.path / "notes.txt").string() + ": expected a folder or an NN_tracks.csv file");
}

}  // namespace
