#pragma once
// Published per-scene figures beside ours: a benchmark of several datasets
// (ETH/UCY's five scenes) where the literature prints ADE / FDE per scene
// and their average, for models zoo does not run. An experiment on several
// datasets names files of them (`experiment.published_scenes =
// ["../paper/ethucy-best-of-20.toml"]`); zoo run copies them into the
// manifest and the report's ADE / FDE tables show each row as a column
// after ours, its header naming the protocol and each footnote the
// conventions (per-agent or scene-joint minimum, sample set, known leaks).
//
//   [published_scenes]
//   benchmark = "ETH/UCY, leave one scene out"
//   protocol = "best-of-K"        # or "point" (deterministic)
//   samples = 20                  # K of best-of-K
//   datasets = ["ethucy-eth", "ethucy-hotel", ...]   # our dataset names
//   rows = ["groupnet"]           # in the report's order
//   [published_scenes.row.groupnet]
//   label = "GroupNet"
//   source = "Xu et al. 2022, as listed by EqMotion (CVPR 2023) Table 5"
//   best_of = "per-agent"         # or "scene" (best-of-K only)
//   sample_set = "every-agent"    # or "sgan", "unstated"
//   leak = ""                     # a known leak of the published code
//   ade = [0.46, 0.15, 0.26, 0.21, 0.17]
//   fde = [0.73, 0.25, 0.49, 0.39, 0.33]
//   average = [0.25, 0.44]        # as printed: within 0.01 of the mean
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <zoo/json.h>

#include "report.h"

namespace zoo::cli {

// Reads and checks one file; bad input is a one-line error naming the file
// and key (a printed average more than 0.01 from the mean of its scenes is
// refused: a misprint or a miscopy).
PublishedScenes read_published_scenes(const std::filesystem::path& file);

void write_published_scenes_json(JsonWriter& w, const PublishedScenes& p);
PublishedScenes read_published_scenes_json(const JsonValue& v, const std::string& source);

// The rows of `files` published under `protocol` ("point" | "best-of-K").
std::vector<const PublishedSceneRow*> published_rows(const std::vector<PublishedScenes>& files,
                                                     const std::string& protocol);
// A row's ADE / FDE on our dataset `dataset`, or nullopt when it has none.
std::optional<std::pair<double, double>> published_at(const PublishedScenes& file,
                                                      const PublishedSceneRow& row,
                                                      const std::string& dataset);
// The file a row comes from.
const PublishedScenes& file_of(const std::vector<PublishedScenes>& files,
                               const PublishedSceneRow& row);
// "best of 20, minimum per agent; sample set: every agent (single pedestrians
// included); leak: ...; source: ..." for a footnote.
std::string published_conventions(const PublishedScenes& file, const PublishedSceneRow& row);

}  // namespace zoo::cli
