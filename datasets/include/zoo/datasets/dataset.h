#pragma once
// A dataset as a config names it: [dataset] with name, format, frame_rate,
// and the tables [dataset.windows], [dataset.split] and, for the synthetic
// format, [dataset.simulation]. open_dataset() loads its windows from the
// cache or builds (and caches) them.
#include <filesystem>
#include <iosfwd>
#include <string>

#include <zoo/config.h>
#include <zoo/reader.h>
#include <zoo/registry.h>

#include "zoo/datasets/window_cache.h"

namespace zoo::data {

struct DatasetSpec {
  std::string name;
  std::string format;  // the reader: ngsim | highd | synthetic | a plugin's
  double frame_rate = 10.0;
  WindowOptions windows;
  SplitOptions split;
  bool lanes = true;  // the reader numbers lanes (feasibility, lane maneuvers): Reader::has_lanes
  std::string key;    // cache key: hash of the [dataset] table and the builder version

  // Reads and checks every key of the [dataset] table except the
  // format-specific ones, which `reader` (built from the same table, see
  // readers.h) has read.
  static DatasetSpec from_config(const Config& dataset, const Reader& reader);
  // The same with one of the built-in readers.
  static DatasetSpec from_config(const Config& dataset);
  // The window shape models are built for (BuildContext::window).
  WindowSpec window() const;
};

struct OpenedDataset {
  DatasetSpec spec;
  WindowSet set;
  bool from_cache = false;
  double seconds = 0.0;  // time to load or build
};

// Reads and checks every key of a [dataset] table, the format-specific ones
// included, without reading or simulating anything (zoo config check). The
// reader comes from `registries` (nullptr: the built-in readers).
// The declared keys of [dataset] (those every reader takes) and of its
// sub-tables windows, split and road (dataset_schema.cpp).
Schema dataset_schema();
Schema windows_schema();
Schema split_schema();
Schema road_schema();

DatasetSpec check_dataset_config(const Config& dataset, Registries* registries = nullptr);

// Where caches live: $ZOO_CACHE_DIR, else $XDG_CACHE_HOME/zoo, else ~/.cache/zoo.
std::filesystem::path default_cache_dir();

// Loads the windows of `dataset` (the [dataset] table) from `cache_dir`, or
// builds them and writes the cache. Progress lines go to `log` (may be null).
OpenedDataset open_dataset(const Config& dataset, const std::filesystem::path& cache_dir,
                           std::ostream* log, Registries* registries = nullptr);

}  // namespace zoo::data
