// The NGSIM reader: both layouts (written here as small files), units, the
// y sign, lanes, the Global_Time clock, duplicates, track splits, the
// options, every bad input's one-line error, and the real samples of
// /work/shared when present.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <zoo/datasets/ngsim.h>

#include "test_util.h"

namespace zoo::data {
namespace {

using zoo::test::error_of;
using zoo::test::TempDir;

constexpr double kFoot = 0.3048;
constexpr int64_t kT0 = 1118846985200;  // ms

const std::string kOriginalHeader =
    "Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,Global_Y,v_length,"
    "v_Width,v_Class,v_Vel,v_Acc,Lane_ID,O_Zone,D_Zone,Int_ID,Section_ID,Direction,Movement,"
    "Preceding,Following,Space_Headway,Time_Headway,Location\n";
const std::string kMetricHeader =
    "Vehicle_ID,Frame_ID,Total_Frames,Global_Time,local_x(m),local_y(m),v_Vel(m),v_Acc(m),"
    "H_v_Vel(m),H_v_Acc(m),Space_Headway(m),Time_Headway\n";

// One original-export row (feet); times in ms after kT0.
std::string original(int64_t id, int64_t frame, int64_t ms, double local_x, double local_y,
                     int lane, const std::string& location = "us-101", double length = 15.0,
                     double width = 6.0, double vel = 30.0) {
  char b[512];
  std::snprintf(b, sizeof b,
                "%lld,%lld,100,%lld,%.3f,%.3f,0,0,%.1f,%.1f,2,%.2f,0,%d,0,0,0,0,2,1,0,0,0,0,%s\n",
                static_cast<long long>(id), static_cast<long long>(frame),
                static_cast<long long>(kT0 + ms), local_x, local_y, length, width, vel, lane,
                location.c_str());
  return b;
}

// One metric-variant row (metres).
std::string metric(int64_t id, int64_t frame, int64_t ms, double local_x, double local_y,
                   double vel = 10.0) {
  char b[256];
  std::snprintf(b, sizeof b, "%lld,%lld,100,%lld,%.4f,%.4f,%.4f,0.0,,,0,0\n",
                static_cast<long long>(id), static_cast<long long>(frame),
                static_cast<long long>(kT0 + ms), local_x, local_y, vel);
  return b;
}

Recording read_one(const std::filesystem::path& file, const NgsimOptions& o = {},
                   NgsimStats* stats = nullptr) {
  std::vector<Recording> r = read_ngsim({file}, o, stats);
  EXPECT_EQ(r.size(), 1u);
  return r.at(0);
}

TEST(Ngsim, MetricVariantPositionsSignAndLanes) {
  TempDir dir;
  // Lane width 3.6576: local_x 1.0 -> lane 0, 8.0 -> lane 2.
  auto file =
      dir.write("m.csv", kMetricHeader + metric(7, 1, 0, 1.0, 20.0) + metric(7, 2, 100, 8.0, 21.0));
  Recording r = read_one(file);
  EXPECT_EQ(r.name, "m");
  EXPECT_EQ(r.frame_rate, 10.0);
  EXPECT_EQ(r.num_lanes, 5);
  ASSERT_EQ(r.lane_markings.size(), 6u);
  EXPECT_DOUBLE_EQ(r.lane_markings[0], 0.0);
  EXPECT_DOUBLE_EQ(r.lane_markings[5], -5 * 3.6576);
  ASSERT_EQ(r.tracks.size(), 1u);
  const Track& t = r.tracks[0];
  EXPECT_EQ(t.id, 7000);
  EXPECT_DOUBLE_EQ(t.length, 4.5);  // default sizes: the variant has none
  EXPECT_DOUBLE_EQ(t.width, 1.8);
  EXPECT_EQ(t.frame, (std::vector<int64_t>{0, 1}));
  EXPECT_DOUBLE_EQ(t.x[0], 20.0 - 2.25);  // front bumper -> centre
  EXPECT_DOUBLE_EQ(t.y[0], -1.0);         // Local_X grows to the right
  EXPECT_DOUBLE_EQ(t.y[1], -8.0);
  EXPECT_EQ(t.lane, (std::vector<int>{0, 2}));
  EXPECT_TRUE(t.neighbours.empty());
}

TEST(Ngsim, OriginalExportFeetToMetresAndLaneIds) {
  TempDir dir;
  auto file = dir.write("o.csv", kOriginalHeader + original(3, 10, 0, 6.0, 100.0, 1) +
                                     original(3, 11, 100, 18.0, 110.0, 3));
  Recording r = read_one(file);
  EXPECT_EQ(r.name, "us-101");
  const Track& t = r.tracks.at(0);
  EXPECT_NEAR(t.length, 15.0 * kFoot, 1e-6);
  EXPECT_NEAR(t.width, 6.0 * kFoot, 1e-6);
  EXPECT_NEAR(t.x[0], (100.0 - 7.5) * kFoot, 1e-6);
  EXPECT_NEAR(t.y[0], -6.0 * kFoot, 1e-9);
  EXPECT_NEAR(t.y[1], -18.0 * kFoot, 1e-9);
  EXPECT_EQ(t.lane, (std::vector<int>{0, 2}));  // Lane_ID 1 = leftmost -> 0
}

TEST(Ngsim, TracksKeepTheRecordedSpeedAlongTravel) {
  // No frame's velocity reads another frame in the reader: vx = v_Vel,
  // vy = 0 (windows derive theirs from their own history, collate.h).
  TempDir dir;
  std::string text = kMetricHeader;
  text += metric(1, 1, 0, 1.0, 2.25) + metric(1, 2, 100, 1.1, 3.25) + metric(1, 3, 200, 1.3, 5.25);
  text += metric(1, 6, 500, 1.3, 9.0, 12.5);
  const Track t = read_one(dir.write("v.csv", text)).tracks.at(0);
  ASSERT_EQ(t.frame, (std::vector<int64_t>{0, 1, 2, 5}));
  EXPECT_EQ(t.vx, (std::vector<double>{10.0, 10.0, 10.0, 12.5}));
  EXPECT_EQ(t.vy, (std::vector<double>(4, 0.0)));
}

TEST(Ngsim, FramesFromGlobalTimeAcrossUnsortedFilesWithFrameIdRestart) {
  TempDir dir;
  // File a: vehicle 1 at 0.0-0.2 s, rows reversed. File b: the next
  // 15-minute file, Frame_ID restarts at 1, vehicle 2 starts before vehicle 1
  // of file a ended; one time is 40 ms off the 100 ms grid (rounds).
  auto a =
      dir.write("a.csv", kOriginalHeader + original(1, 9002, 200, 6, 30, 1) +
                             original(1, 9000, 0, 6, 10, 1) + original(1, 9001, 100, 6, 20, 1));
  auto b = dir.write("b.csv", kOriginalHeader + original(2, 2, 240, 18, 50, 2) +
                                  original(2, 1, 100, 18, 40, 2) + original(2, 3, 300, 18, 60, 2));
  std::vector<Recording> r = read_ngsim({b, a}, {});
  ASSERT_EQ(r.size(), 1u);  // one location: one recording over both files
  ASSERT_EQ(r[0].tracks.size(), 2u);
  const Track& one = r[0].tracks[0];
  const Track& two = r[0].tracks[1];
  EXPECT_EQ(one.id, 1000);
  EXPECT_EQ(one.frame, (std::vector<int64_t>{0, 1, 2}));
  EXPECT_NEAR(one.x[0], (10 - 7.5) * kFoot, 1e-6);
  EXPECT_NEAR(one.x[2], (30 - 7.5) * kFoot, 1e-6);
  EXPECT_EQ(two.id, 2000);
  EXPECT_EQ(two.frame, (std::vector<int64_t>{1, 2, 3}));  // shared clock with vehicle 1
  EXPECT_NEAR(two.x[1], (50 - 7.5) * kFoot, 1e-6);
}

TEST(Ngsim, ReusedVehicleIdAfterLongGapIsANewTrack) {
  TempDir dir;
  std::string text = kMetricHeader;
  text += metric(4, 1, 0, 1, 10) + metric(4, 2, 100, 1, 11);
  text += metric(4, 3, 5100, 1, 60) + metric(4, 4, 5200, 1, 61);  // 5 s later: a gap
  text += metric(4, 5, 10400, 1, 5) + metric(4, 6, 10500, 1, 6);  // 5.2 s later: new track
  Recording r = read_one(dir.write("g.csv", text));
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].id, 4000);
  EXPECT_EQ(r.tracks[0].frame, (std::vector<int64_t>{0, 1, 51, 52}));
  EXPECT_EQ(r.tracks[1].id, 4001);
  EXPECT_EQ(r.tracks[1].frame, (std::vector<int64_t>{104, 105}));
}

TEST(Ngsim, DuplicateRowsKeepTheFirstInFileOrder) {
  TempDir dir;
  std::string text = kMetricHeader;
  text += metric(5, 2, 100, 1, 20) + metric(5, 1, 0, 1, 10);
  text += metric(5, 1, 0, 1, 10);    // an exact duplicate
  text += metric(5, 2, 100, 2, 99);  // same vehicle and frame, other values
  text += metric(5, 9, 130, 1, 77);  // 130 ms rounds to frame 1 too
  NgsimStats s;
  const Track t = read_one(dir.write("d.csv", text), {}, &s).tracks.at(0);
  EXPECT_EQ(t.frame, (std::vector<int64_t>{0, 1}));
  EXPECT_DOUBLE_EQ(t.x[0], 10 - 2.25);
  EXPECT_DOUBLE_EQ(t.x[1], 20 - 2.25);
  EXPECT_DOUBLE_EQ(t.y[1], -1.0);
  EXPECT_EQ(s.rows, 5);
  EXPECT_EQ(s.duplicates, 3);
  EXPECT_EQ(s.conflicting, 2);
  EXPECT_EQ(s.samples, 2);
}

TEST(Ngsim, AuxiliaryLanesDropSplitsClipKeepsAsNotMainLane) {
  TempDir dir;
  auto file =
      dir.write("x.csv", kOriginalHeader + original(8, 1, 0, 54, 10, 5) +
                             original(8, 2, 100, 66, 20, 6) + original(8, 3, 200, 54, 30, 5));
  NgsimStats s;
  Recording dropped = read_one(file, {}, &s);
  ASSERT_EQ(dropped.tracks.size(), 2u);  // split at the auxiliary row
  EXPECT_EQ(dropped.tracks[0].id, 8000);
  EXPECT_EQ(dropped.tracks[1].id, 8001);
  EXPECT_EQ(dropped.tracks[1].frame, (std::vector<int64_t>{2}));
  EXPECT_EQ(dropped.tracks[0].lane, (std::vector<int>{4}));
  EXPECT_EQ(s.auxiliary, 1);
  NgsimOptions clip;
  clip.auxiliary = "clip";
  Recording kept = read_one(file, clip);
  ASSERT_EQ(kept.tracks.size(), 1u);
  EXPECT_EQ(kept.tracks[0].lane, (std::vector<int>{4, -1, 4}));
  // main_lanes moves the boundary: with 6 main lanes, Lane_ID 6 is lane 5.
  NgsimOptions six;
  six.main_lanes = 6;
  EXPECT_EQ(read_one(file, six).tracks.at(0).lane, (std::vector<int>{4, 5, 4}));

  // Metric variant: local_x beyond main_lanes * lane_width is auxiliary.
  auto m = dir.write("m.csv", kMetricHeader + metric(9, 1, 0, 17.0, 10) +
                                  metric(9, 2, 100, 19.0, 11) + metric(9, 3, 200, 17.5, 12));
  EXPECT_EQ(read_one(m, clip).tracks.at(0).lane, (std::vector<int>{4, -1, 4}));
  EXPECT_EQ(read_one(m).tracks.size(), 2u);
}

TEST(Ngsim, SegmentRangeKeepsRowsInside) {
  TempDir dir;
  std::string text = kMetricHeader;
  for (int i = 0; i < 6; ++i)
    text += metric(3, i, i * 100, 1.0, 2.25 + 10.0 * i);  // x = 10 i
  NgsimOptions o;
  o.min_x = 10.0;
  o.max_x = 40.0;
  NgsimStats s;
  const Track t = read_one(dir.write("s.csv", text), o, &s).tracks.at(0);
  EXPECT_EQ(t.frame, (std::vector<int64_t>{1, 2, 3, 4}));  // t0 from all rows
  EXPECT_DOUBLE_EQ(t.x.front(), 10.0);
  EXPECT_DOUBLE_EQ(t.x.back(), 40.0);
  EXPECT_EQ(s.outside_segment, 2);
}

TEST(Ngsim, LocationsAreRecordingsAndTheFilterKeepsOne) {
  TempDir dir;
  auto file = dir.write("l.csv", kOriginalHeader + original(1, 1, 0, 6, 10, 1, "us-101") +
                                     original(1, 1, 0, 6, 10, 1, "i-80") +
                                     original(2, 2, 100, 6, 10, 1, "i-80"));
  std::vector<Recording> all = read_ngsim({file}, {});
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "us-101");
  EXPECT_EQ(all[1].name, "i-80");
  EXPECT_EQ(all[1].tracks.size(), 2u);  // the same id on two roads is no duplicate
  NgsimOptions o;
  o.location = "I-80";
  NgsimStats s;
  std::vector<Recording> one = read_ngsim({file}, o, &s);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "i-80");
  EXPECT_EQ(s.other_location, 1);
  EXPECT_EQ(one[0].tracks.at(1).frame, (std::vector<int64_t>{1}));  // t0 of i-80

  o.location = "lankershim";
  EXPECT_EQ(error_of([&] { read_ngsim({file}, o); }),
            "NGSIM: no rows with Location 'lankershim' in " + file.string());
  auto m = dir.write("m.csv", kMetricHeader + metric(1, 1, 0, 1, 10));
  EXPECT_EQ(error_of([&] { read_ngsim({m}, o); }),
            m.string() +
                ": location 'lankershim' given but the file has no Location column (metric "
                "variant: leave location empty)");
}

TEST(Ngsim, BadInputsGiveOneLineErrors) {
  TempDir dir;
  auto err = [&](const std::string& name, const std::string& text) {
    auto file = dir.write(name, text);
    std::string e = error_of([&] { read_ngsim({file}, {}); });
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e.substr(0, file.string().size()) == file.string() ? e.substr(file.string().size())
                                                              : "(other file) " + e;
  };
  EXPECT_EQ(err("u.csv", "Vehicle_ID,Frame_ID,Global_Time,x,y\n1,1,0,1,1\n"),
            ": unknown NGSIM layout: expected the columns Local_X/Local_Y (original export) or "
            "local_x(m)/local_y(m) (metric variant)");
  const std::string ok = metric(1, 1, 0, 1, 10);
  EXPECT_EQ(err("f.csv", kMetricHeader + ok + metric(1, -3, 100, 1, 11)),
            ":3: column 'Frame_ID': expected a frame >= 0, got -3");
  EXPECT_EQ(err("t.csv", kMetricHeader + "1,1,100,-5,1.0,2.0,1.0,0,,,0,0\n"),
            ":2: column 'Global_Time': expected a time >= 0 (ms), got -5");
  EXPECT_EQ(err("v.csv", kMetricHeader + "0,1,100,5,1.0,2.0,1.0,0,,,0,0\n"),
            ":2: column 'Vehicle_ID': expected a vehicle id >= 1, got 0");
  EXPECT_EQ(err("l.csv", kOriginalHeader + original(1, 1, 0, 6, 10, 0)),
            ":2: column 'Lane_ID': expected a lane >= 1 (1 = leftmost), got 0");
  EXPECT_EQ(err("s.csv", kOriginalHeader + original(1, 1, 0, 6, 10, 1, "us-101", 0.0)),
            ":2: column 'v_length': expected a size > 0 (ft), got 0");
  EXPECT_EQ(err("n.csv", kMetricHeader + "1,1,100,abc,1.0,2.0,1.0,0,,,0,0\n"),
            ":2: column 'Global_Time': expected a number, got 'abc'");
  EXPECT_EQ(err("nan.csv", kMetricHeader + ok + "1,2,200,100,nan,2.0,1.0,0,,,0,0\n"),
            ":3: column 'local_x(m)': expected a finite number, got 'nan'");
  EXPECT_EQ(err("inf.csv", kMetricHeader + "1,2,200,100,1.0,inf,1.0,0,,,0,0\n"),
            ":2: column 'local_y(m)': expected a finite number, got 'inf'");
  EXPECT_EQ(err("e.csv", kMetricHeader + "1,2,200,100,1.0,2.0,,0,,,0,0\n"),
            ":2: column 'v_Vel(m)': expected a number, got ''");
  EXPECT_EQ(err("mc.csv", "Vehicle_ID,Frame_ID,Global_Time,local_x(m),local_y(m)\n"),
            ": missing column 'v_Vel(m)'");
  EXPECT_EQ(err("lc.csv",
                "Vehicle_ID,Frame_ID,Global_Time,Local_X,Local_Y,v_length,v_Width,"
                "v_Vel\n"),
            ": missing column 'Lane_ID' (did you mean 'Frame_ID'?)");
  EXPECT_EQ(err("empty.csv", ""), ": empty file (expected a header line)");
  EXPECT_EQ(err("semi.csv", "Vehicle_ID;Frame_ID;Global_Time;local_x(m);local_y(m)\n1;1;0;1;1\n"),
            ":1: the header has one column; the file looks ';'-separated, expected ','");
  EXPECT_EQ(err("cut.csv", kMetricHeader + ok + "1,2,200,1.0"),
            ":3: expected 12 fields like the header, got 4 (truncated last line?)");
  EXPECT_EQ(error_of([&] { read_ngsim({dir.path / "none.csv"}, {}); }),
            (dir.path / "none.csv").string() + ": file not found");
}

TEST(Ngsim, BadOptionsGiveOneLineErrors) {
  TempDir dir;
  auto file = dir.write("m.csv", kMetricHeader + metric(1, 1, 0, 1, 10));
  NgsimOptions o;
  o.auxiliary = "keep";
  EXPECT_EQ(error_of([&] { read_ngsim({file}, o); }),
            "NGSIM: auxiliary: expected 'drop' or 'clip', got 'keep'");
  o = {};
  o.lane_width = 0;
  EXPECT_EQ(error_of([&] { read_ngsim({file}, o); }),
            "NGSIM: lane_width: expected metres > 0, got 0");
  o = {};
  o.main_lanes = 0;
  EXPECT_EQ(error_of([&] { read_ngsim({file}, o); }),
            "NGSIM: main_lanes: expected an integer >= 1, got 0");
  o = {};
  o.min_x = 5;
  o.max_x = 5;
  EXPECT_EQ(error_of([&] { read_ngsim({file}, o); }),
            "NGSIM: min_x, max_x: expected min_x < max_x, got 5 and 5");
  EXPECT_EQ(error_of([&] { read_ngsim({}, {}); }), "NGSIM: no files given");
}

// Frames increase strictly in every track; lanes in [-1, num_lanes).
void expect_well_formed(const Recording& r) {
  for (const Track& t : r.tracks) {
    ASSERT_GT(t.size(), 0u);
    for (std::size_t i = 1; i < t.size(); ++i)
      ASSERT_LT(t.frame[i - 1], t.frame[i]) << t.id;
    for (int lane : t.lane)
      ASSERT_TRUE(lane >= -1 && lane < r.num_lanes) << t.id;
  }
}

TEST(Ngsim, RealUs101SampleMetricVariant) {
  const std::filesystem::path file = "/work/shared/data/ngsim-us101/us101_sample.csv";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not present";
  NgsimStats s;
  const auto start = std::chrono::steady_clock::now();
  std::vector<Recording> r = read_ngsim({file}, {}, &s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ rate     ] %lld rows in %.3f s = %.2f M rows/s\n", static_cast<long long>(s.rows),
              seconds, static_cast<double>(s.rows) / seconds / 1e6);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(s.rows, 102462);
  EXPECT_EQ(s.duplicates, 0);
  std::set<int64_t> vehicles;
  double speed = 0;
  for (const Track& t : r[0].tracks) {
    vehicles.insert(t.id / 1000);
    for (double vx : t.vx)
      speed += vx;
  }
  EXPECT_EQ(vehicles.size(), 213u);
  EXPECT_EQ(s.samples + s.auxiliary, s.rows);              // only auxiliary-lane rows dropped
  EXPECT_GT(speed / static_cast<double>(s.samples), 5.0);  // travelling towards +x
  expect_well_formed(r[0]);
}

TEST(Ngsim, RealPeachtreeSampleOriginalExport) {
  const std::filesystem::path file = "/work/shared/data/ngsim-peachtree/peachtree_sample.csv";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " not present";
  NgsimOptions clip;
  clip.auxiliary = "clip";
  NgsimStats s;
  std::vector<Recording> r = read_ngsim({file}, clip, &s);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].name, "peachtree");
  EXPECT_EQ(s.rows, 5000);
  EXPECT_EQ(s.samples + s.duplicates, 5000);
  expect_well_formed(r[0]);
}

}  // namespace
}  // namespace zoo::data
