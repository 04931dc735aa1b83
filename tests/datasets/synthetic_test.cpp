// The synthetic highway: determinism, no overlaps, lane changes both ways,
// congestion waves, the HighD and NGSIM writers, and option validation.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <zoo/datasets/synthetic/lane_change.h>
#include <zoo/datasets/synthetic/simulator.h>
#include <zoo/datasets/synthetic/writers.h>

#include "test_util.h"

namespace zoo::data::synthetic {
namespace {

SimulationOptions short_run(double minutes, double rate) {
  SimulationOptions o;
  o.minutes = minutes;
  o.frame_rate = rate;
  return o;
}

// Samples of every frame: frame -> list of (track, index).
std::map<int64_t, std::vector<std::pair<const Track*, size_t>>> by_frame(const Recording& r) {
  std::map<int64_t, std::vector<std::pair<const Track*, size_t>>> frames;
  for (const Track& t : r.tracks)
    for (size_t i = 0; i < t.size(); ++i)
      frames[t.frame[i]].push_back({&t, i});
  return frames;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  double num(size_t row, const std::string& name) const { return std::stod(rows[row][col(name)]); }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ','))
    out.push_back(cell);
  return out;
}

Csv read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = split(line);
  while (std::getline(in, line))
    csv.rows.push_back(split(line));
  return csv;
}

// The maneuver rule of DESIGN §2 on windows cut every second with 3 s
// history and 5 s future: lane at t versus lane at t + 4 s.
void count_windows(const Recording& r, long* windows, long* left, long* right) {
  const int hz = static_cast<int>(std::lround(r.frame_rate));
  *windows = *left = *right = 0;
  for (const Track& t : r.tracks) {
    for (size_t i = 3 * hz; i + 5 * hz < t.size(); ++i) {
      if ((t.frame[i] - 1) % hz != 0) continue;
      ++*windows;
      const int d = t.lane[i + 4 * hz] - t.lane[i];
      *left += d < 0;
      *right += d > 0;
    }
  }
}

TEST(Synthetic, SameSeedIsBitIdenticalAndAnotherSeedDiffers) {
  const SimulationOptions o = short_run(1.0, 10.0);
  const Recording a = simulate(o), b = simulate(o);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  ASSERT_GT(a.tracks.size(), 20u);
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    const Track &s = a.tracks[k], &t = b.tracks[k];
    ASSERT_EQ(s.frame, t.frame);
    ASSERT_EQ(s.x, t.x);  // exact equality of doubles: bit-identical
    ASSERT_EQ(s.y, t.y);
    ASSERT_EQ(s.vx, t.vx);
    ASSERT_EQ(s.lane, t.lane);
    ASSERT_EQ(s.neighbours, t.neighbours);
    ASSERT_EQ(s.length, t.length);
  }
  SimulationOptions other = o;
  other.seed = 2;
  const Recording c = simulate(other);
  bool differs = c.tracks.size() != a.tracks.size();
  for (size_t k = 0; !differs && k < a.tracks.size(); ++k)
    differs = a.tracks[k].x != c.tracks[k].x;
  EXPECT_TRUE(differs);
}

TEST(Synthetic, NoiseOnlyTouchesTheOutputPositions) {
  SimulationOptions o = short_run(1.0, 10.0);
  o.position_noise = 0.0;
  const Recording clean = simulate(o);
  o.position_noise = 0.05;
  const Recording noisy = simulate(o);
  ASSERT_EQ(clean.tracks.size(), noisy.tracks.size());
  double sum = 0, sum2 = 0;
  long n = 0;
  for (size_t k = 0; k < clean.tracks.size(); ++k) {
    EXPECT_EQ(clean.tracks[k].vx, noisy.tracks[k].vx);  // dynamics unchanged
    EXPECT_EQ(clean.tracks[k].lane, noisy.tracks[k].lane);
    for (size_t i = 0; i < clean.tracks[k].size(); ++i, ++n) {
      const double e = noisy.tracks[k].x[i] - clean.tracks[k].x[i];
      sum += e, sum2 += e * e;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.005);
  EXPECT_NEAR(sum / n, 0.0, 0.005);
}

TEST(Synthetic, NoTwoVehiclesOverlapInALane) {
  SimulationOptions o = short_run(10.0, 10.0);
  o.position_noise = 0.0;  // the guarantee is about the true positions
  SimulationStats stats;
  const Recording r = simulate(o, &stats);
  EXPECT_EQ(stats.safety_clamps, 0) << "IDM alone must keep the gaps";
  long checked = 0;
  for (auto& [frame, samples] : by_frame(r)) {
    std::vector<std::vector<std::pair<double, double>>> lanes(r.num_lanes);  // (x, half length)
    for (auto [t, i] : samples)
      lanes[t->lane[i]].push_back({t->x[i], 0.5 * t->length});
    for (auto& lane : lanes) {
      std::sort(lane.begin(), lane.end());
      for (size_t k = 1; k < lane.size(); ++k, ++checked) {
        ASSERT_GE(lane[k].first - lane[k].second - (lane[k - 1].first + lane[k - 1].second), 0.0)
            << "frame " << frame;
      }
    }
  }
  EXPECT_GT(checked, 100000);
}

TEST(Synthetic, DefaultsChangeLanesBothWaysInAtLeastThreePercentOfWindows) {
  SimulationOptions o;  // the defaults: 10 minutes, 3 lanes
  o.frame_rate = 10.0;
  SimulationStats stats;
  const Recording r = simulate(o, &stats);
  long windows = 0, left = 0, right = 0;
  count_windows(r, &windows, &left, &right);
  ASSERT_GT(windows, 5000);
  EXPECT_GE(100.0 * left / windows, 3.0) << left << " L of " << windows;
  EXPECT_GE(100.0 * right / windows, 3.0) << right << " R of " << windows;
  EXPECT_GT(stats.lane_changes_left, 0);
  EXPECT_GT(stats.lane_changes_right, 0);
}

TEST(Synthetic, LaneChangesMoveSmoothlyAtRealisticLateralSpeed) {
  EXPECT_DOUBLE_EQ(lane_change_fraction(0.0), 0.0);
  EXPECT_DOUBLE_EQ(lane_change_fraction(1.0), 1.0);
  EXPECT_DOUBLE_EQ(lane_change_fraction(0.5), 0.5);
  EXPECT_DOUBLE_EQ(lane_change_rate(0.0), 0.0);
  EXPECT_DOUBLE_EQ(lane_change_rate(1.0), 0.0);
  SimulationOptions o = short_run(3.0, 10.0);
  o.position_noise = 0.0;
  const Recording r = simulate(o);
  double max_vy = 0, max_jump = 0;
  for (const Track& t : r.tracks) {
    for (size_t i = 1; i < t.size(); ++i) {
      max_vy = std::max(max_vy, std::abs(t.vy[i]));
      max_jump = std::max(max_jump, std::abs(t.y[i] - t.y[i - 1]));
    }
  }
  // Peak of the quintic: 1.875 * lane width / duration = 1.71 m/s for 4 s.
  EXPECT_NEAR(max_vy, 1.875 * o.lane_width / o.lane_change_duration, 0.05);
  EXPECT_LE(max_jump, max_vy * 0.1 + 1e-9);  // no lateral teleport between frames
}

// Slow: below 40 % of the lowest desired speed any driver can draw.
double slow_speed(const SimulationOptions& o) {
  return 0.4 * std::min(o.car.desired_speed_mean - 2 * o.car.desired_speed_sd,
                        o.truck.desired_speed_mean - 2 * o.truck.desired_speed_sd);
}

// Per second: the upstream-most slow vehicle upstream of the zone that is
// slow because of the queue (its speed is under a third of the highest
// braking-curve limit at its position).
std::vector<double> queue_tail_per_second(const Recording& r, const SimulationOptions& o) {
  const double b_max = std::max(o.car.comfort_decel_mean + 2 * o.car.comfort_decel_sd,
                                o.truck.comfort_decel_mean + 2 * o.truck.comfort_decel_sd);
  const SlowZone& z = o.slow_zone;
  std::vector<double> tails;
  const int hz = static_cast<int>(o.frame_rate);
  for (auto& [frame, samples] : by_frame(r)) {
    if ((frame - 1) % hz) continue;
    double tail = std::nan("");
    for (auto [t, i] : samples) {
      const double x = t->x[i], v = t->vx[i];
      const double limit = std::sqrt(z.speed * z.speed + 2 * b_max * std::max(0.0, z.start - x));
      if (x < z.start && v < slow_speed(o) && v < limit / 3 && !(tail <= x)) tail = x;
    }
    tails.push_back(tail);
  }
  return tails;
}

TEST(Synthetic, SlowZoneSendsACongestionWaveUpstream) {
  SimulationOptions o = short_run(3.0, 10.0);
  const std::vector<double> tails = queue_tail_per_second(simulate(o), o);
  // The first queued vehicle, then the queue's tail moving upstream.
  size_t first = 0;
  while (first < tails.size() && std::isnan(tails[first]))
    ++first;
  ASSERT_LT(first, tails.size()) << "no vehicle ever queued upstream of the slow zone";
  double furthest = tails[first];
  size_t when = first;
  for (size_t s = first; s < tails.size(); ++s)
    if (!std::isnan(tails[s]) && tails[s] < furthest) furthest = tails[s], when = s;
  EXPECT_LT(furthest, tails[first] - 60.0) << "the queue did not grow upstream";
  EXPECT_GT(when, first + 10);  // over time, not at once
  // Without the zone nobody queues: the waves are the zone's doing.
  o.slow_zone.enabled = false;
  const std::vector<double> free_flow = queue_tail_per_second(simulate(o), o);
  EXPECT_TRUE(
      std::all_of(free_flow.begin(), free_flow.end(), [](double x) { return std::isnan(x); }));
}

TEST(Synthetic, HighdWriterWritesThePublicLayout) {
  test::TempDir dir;
  SimulationOptions o = short_run(1.0, 25.0);
  const Recording r = simulate(o);
  write_highd(r, dir.path / "highd", 7);
  const Csv tracks = read_csv(dir.path / "highd" / "07_tracks.csv");
  const Csv meta = read_csv(dir.path / "highd" / "07_tracksMeta.csv");
  const Csv rec = read_csv(dir.path / "highd" / "07_recordingMeta.csv");
  EXPECT_EQ(tracks.header,
            split("frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration,"
                  "frontSightDistance,backSightDistance,dhw,thw,ttc,precedingXVelocity,"
                  "precedingId,followingId,leftPrecedingId,leftAlongsideId,leftFollowingId,"
                  "rightPrecedingId,rightAlongsideId,rightFollowingId,laneId"));
  EXPECT_EQ(meta.header,
            split("id,width,height,initialFrame,finalFrame,numFrames,class,drivingDirection,"
                  "traveledDistance,minXVelocity,maxXVelocity,meanXVelocity,minDHW,minTHW,"
                  "minTTC,numLaneChanges"));
  EXPECT_EQ(rec.header, split("id,frameRate,locationId,speedLimit,month,weekDay,startTime,duration,"
                              "totalDrivenDistance,totalDrivenTime,numVehicles,numCars,numTrucks,"
                              "upperLaneMarkings,lowerLaneMarkings"));
  ASSERT_EQ(rec.rows.size(), 1u);
  EXPECT_EQ(rec.rows[0][rec.col("frameRate")], "25");
  EXPECT_EQ(rec.rows[0][rec.col("numVehicles")], std::to_string(r.tracks.size()));
  // Lower markings: 4 values growing downwards, one lane width apart.
  std::vector<double> lower;
  std::stringstream ss(rec.rows[0][rec.col("lowerLaneMarkings")]);
  for (std::string v; std::getline(ss, v, ';');)
    lower.push_back(std::stod(v));
  ASSERT_EQ(lower.size(), 4u);
  for (size_t k = 1; k < lower.size(); ++k)
    EXPECT_NEAR(lower[k] - lower[k - 1], o.lane_width, 0.01);
  ASSERT_EQ(meta.rows.size(), r.tracks.size());
  for (size_t k = 0; k < meta.rows.size(); ++k)
    EXPECT_EQ(meta.rows[k][meta.col("drivingDirection")], "2");

  // Row by row against the recording: 25 Hz frames, top-left corner, lanes.
  std::map<int64_t, const Track*> by_id;
  for (const Track& t : r.tracks)
    by_id[t.id] = &t;
  std::map<std::pair<int64_t, int64_t>, size_t> row_of;  // (frame, id) -> row
  size_t row = 0;
  for (const Track& t : r.tracks) {
    for (size_t i = 0; i < t.size(); ++i, ++row) {
      ASSERT_LT(row, tracks.rows.size());
      ASSERT_EQ(tracks.num(row, "id"), t.id);
      ASSERT_EQ(tracks.num(row, "frame"), t.frame[i]);
      if (i) {
        ASSERT_EQ(t.frame[i], t.frame[i - 1] + 1);
      }
      row_of[{t.frame[i], t.id}] = row;
      const double w = tracks.num(row, "width"), h = tracks.num(row, "height");
      ASSERT_NEAR(tracks.num(row, "x") + w / 2, t.x[i], 0.01);
      ASSERT_NEAR(w, t.length, 0.01);
      ASSERT_NEAR(h, t.width, 0.01);
      const double y_centre = tracks.num(row, "y") + h / 2;  // image y, downwards
      const int lane_id = static_cast<int>(tracks.num(row, "laneId"));
      ASSERT_EQ(lane_id, 6 + t.lane[i]);
      if (std::abs(y_centre - lower[t.lane[i]]) > 0.1 &&
          std::abs(y_centre - lower[t.lane[i] + 1]) > 0.1) {
        ASSERT_GT(y_centre, lower[t.lane[i]]);
        ASSERT_LT(y_centre, lower[t.lane[i] + 1]);
      }
      ASSERT_NEAR(tracks.num(row, "xVelocity"), t.vx[i], 0.001);
    }
  }
  ASSERT_EQ(row, tracks.rows.size());
  // Neighbour ids against the positions in the file.
  long checked = 0;
  for (size_t q = 0; q < tracks.rows.size(); q += 7) {
    const int64_t frame = tracks.num(q, "frame");
    const double x = tracks.num(q, "x");
    const int lane = tracks.num(q, "laneId");
    const int64_t pre = tracks.num(q, "precedingId"), fol = tracks.num(q, "followingId");
    const int64_t left_pre = tracks.num(q, "leftPrecedingId");
    if (pre) {
      const size_t p = row_of.at({frame, pre});
      EXPECT_EQ(tracks.num(p, "laneId"), lane);
      EXPECT_GT(tracks.num(p, "x"), x);
      EXPECT_NEAR(tracks.num(q, "dhw"), tracks.num(p, "x") - (x + tracks.num(q, "width")), 0.01);
      ++checked;
    } else {
      EXPECT_EQ(tracks.num(q, "dhw"), 0.0);
    }
    if (fol) {
      const size_t f = row_of.at({frame, fol});
      EXPECT_EQ(tracks.num(f, "laneId"), lane);
      EXPECT_LT(tracks.num(f, "x"), x);
    }
    if (left_pre) {
      const size_t p = row_of.at({frame, left_pre});
      EXPECT_EQ(tracks.num(p, "laneId"), lane - 1);  // left = towards the median, lower id
      EXPECT_GT(tracks.num(p, "x"), x + tracks.num(q, "width"));
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(Synthetic, NgsimWriterUsesFeetAndLaneOneLeftmost) {
  test::TempDir dir;
  SimulationOptions o = short_run(1.0, 10.0);
  const Recording r = simulate(o);
  const auto file = dir.path / "ngsim" / "trajectories.csv";
  write_ngsim(r, file);
  const Csv csv = read_csv(file);
  EXPECT_EQ(csv.header,
            split("Vehicle_ID,Frame_ID,Total_Frames,Global_Time,Local_X,Local_Y,Global_X,"
                  "Global_Y,v_length,v_Width,v_Class,v_Vel,v_Acc,Lane_ID,O_Zone,D_Zone,Int_ID,"
                  "Section_ID,Direction,Movement,Preceding,Following,Space_Headway,"
                  "Time_Headway,Location"));
  const double ft = 0.3048;
  size_t row = 0;
  for (const Track& t : r.tracks) {
    for (size_t i = 0; i < t.size(); ++i, ++row) {
      ASSERT_EQ(csv.rows[row].size(), 25u);
      ASSERT_EQ(csv.num(row, "Vehicle_ID"), t.id);
      ASSERT_EQ(csv.num(row, "Total_Frames"), t.size());
      ASSERT_NEAR(csv.num(row, "Local_Y") * ft, t.x[i] + t.length / 2, 0.002);
      ASSERT_NEAR(csv.num(row, "Local_X") * ft, r.lane_markings.front() - t.y[i], 0.002);
      ASSERT_NEAR(csv.num(row, "v_length") * ft, t.length, 0.05);
      ASSERT_NEAR(csv.num(row, "v_Vel") * ft, std::hypot(t.vx[i], t.vy[i]), 0.005);
      ASSERT_EQ(csv.num(row, "Lane_ID"), t.lane[i] + 1);
      // Lane_ID 1 is the leftmost: Local_X (from the left edge) inside lane (Lane_ID - 1).
      const double local_x = csv.num(row, "Local_X") * ft;
      const int lane_id = csv.num(row, "Lane_ID");
      ASSERT_GT(local_x, (lane_id - 1) * o.lane_width - 0.2);
      ASSERT_LT(local_x, lane_id * o.lane_width + 0.2);
      if (i) {
        ASSERT_EQ(csv.num(row, "Global_Time") - csv.num(row - 1, "Global_Time"), 100);
      }
      ASSERT_EQ(csv.num(row, "Preceding"), t.neighbours[i][0]);
      ASSERT_EQ(csv.num(row, "Following"), t.neighbours[i][1]);
      ASSERT_EQ(csv.rows[row][24], "synthetic");
    }
  }
  EXPECT_EQ(row, csv.rows.size());
}

TEST(Synthetic, WritersRejectTheWrongRateAndUnwritablePlaces) {
  test::TempDir dir;
  const Recording r10 = simulate(short_run(0.1, 10.0));
  EXPECT_NE(test::error_of([&] { write_highd(r10, dir.path, 1); }).find("25 Hz"),
            std::string::npos);
  const Recording r25 = simulate(short_run(0.1, 25.0));
  EXPECT_NE(test::error_of([&] { write_ngsim(r25, dir.path / "a.csv"); }).find("a.csv"),
            std::string::npos);
  const auto blocker = dir.write("file", "x");  // a file where a folder should be
  const std::string err = test::error_of([&] { write_ngsim(r10, blocker / "b.csv"); });
  EXPECT_NE(err.find("file"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);
  // Nothing half-written is left beside a successful write.
  write_ngsim(r10, dir.path / "ok.csv");
  for (const auto& e : std::filesystem::directory_iterator(dir.path))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Synthetic, BadOptionsThrowOneLineNamingTheOption) {
  auto error = [](auto change) {
    SimulationOptions o;
    change(o);
    return test::error_of([&] { simulate(o); });
  };
  EXPECT_NE(error([](auto& o) { o.lanes = 0; }).find("lanes"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.minutes = -1; }).find("minutes"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.inflow = -5; }).find("inflow"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.frame_rate = 7; }).find("frame_rate"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.slow_zone.start = 790; }).find("slow_zone.length"),
            std::string::npos);
  EXPECT_NE(error([](auto& o) { o.car.length_max = 1; }).find("car.length_max"), std::string::npos);
  EXPECT_NE(error([](auto& o) { o.position_noise = std::nan(""); }).find("position_noise"),
            std::string::npos);
  const std::string lanes = error([](auto& o) { o.lanes = 0; });
  EXPECT_EQ(lanes.find('\n'), std::string::npos);
  EXPECT_NE(lanes.find("got 0"), std::string::npos) << lanes;
}

}  // namespace
}  // namespace zoo::data::synthetic
