// The declared keys of the [dataset] table and its sub-tables (zoo config
// schema dataset, dataset.windows, dataset.split, dataset.road). shape_of
// checks each sub-table against its schema; a reader's schema extends
// dataset_schema() with its own keys (readers.cpp).
#include "zoo/datasets/dataset.h"

namespace zoo::data {

Schema dataset_schema() {
  return Schema()
      .text("format", "", "the reader: ngsim, highd, ethucy, synthetic or a plugin's")
      .positive("frame_rate", 10.0, "Hz of the windows (each reader says which it allows)")
      .table("windows", "[dataset.windows]: the windows' shape (zoo config schema dataset.windows)")
      .table("split", "[dataset.split]: train / val / test by vehicle or by time")
      .table("road", "[dataset.road]: the road context's shape");
}

Schema windows_schema() {
  return Schema()
      .integer("history", 30, 1, 100000, "T frames up to and including t")
      .integer("future", 50, 1, 100000, "F frames after t")
      .integer("stride", 10, 1, 100000, "frames between two windows of one target")
      .number("behind", 100.0, ">= 0: lanes layout: neighbours at most this far behind (m)")
      .number("ahead", 150.0, ">= 0: lanes layout: and this far ahead (m)")
      .number("label_seconds", 4.0, "> 0: maneuver label: the lane at t against t + this (s)")
      .choice("protocol", {"every-agent", "sgan"}, "every-agent",
              "the sample set: every agent's windows, or Social-GAN's")
      .number("radius", 10.0, "> 0: nearest layout: the others within this (m)")
      .number("turn_degrees", 20.0, "in (0, 180): turn maneuvers beyond this heading change")
      .text("velocity", "", "\"backward\" or \"recorded\" (default: the reader's)")
      .choice("layout", {"lanes", "nearest"}, "lanes", "agent slots (default: the reader's)")
      .choice("frame", {"travel", "world"}, "travel", "coordinates (default: the reader's)")
      .choice("maneuver", {"lanes", "turn"}, "lanes",
              "L/K/R by lane change or by turn (default: lanes where there are lanes)")
      .integer("agents", 9, 1, 32, "N slots: 9 with lanes (fixed), 12 by default on nearest");
}

Schema split_schema() {
  return Schema()
      .choice("by", {"vehicle", "time"}, "vehicle", "a seeded draw of vehicles, or the time of t")
      .number("test_fraction", 0.3, "in [0, 1): the test split's share")
      .number("val_fraction", 0.1, "in [0, 1): the validation share of the rest")
      .integer("seed", 0, 0, int64_t{1} << 62, "the vehicles' draw");
}

Schema road_schema() {
  return Schema()
      .integer("polylines", 16, 0, 256, "L lane polylines a window holds (0: no road context)")
      .integer("points", 20, 2, 1000, "P points per polyline");
}

}  // namespace zoo::data
