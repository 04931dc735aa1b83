#pragma once
// Reports of an experiment: report.md, results.csv and tables.tex built from the
// runs' metrics.json files and the experiment's manifest.json, so `zoo
// report RUN_DIR` rebuilds them from finished results alone.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <zoo/json.h>

namespace zoo::cli {

// Published figures to show beside an experiment's columns (published.h):
// per column name, a value per horizon, with the paper they come from.
struct PublishedColumn {
  std::string column;          // the report column (run name) it sits beside
  std::string label;           // the paper's name for the model ("CS-LSTM")
  std::string source;          // paper and table
  std::vector<double> values;  // one per horizon
  std::string protocol;        // "point" | "best-of-K": the file's unless the column names one
};
struct Published {
  std::string file;                      // configs/paper/... it was read from
  std::string dataset;                   // what the paper evaluated on
  std::string metric = "rmse";           // or "rmse_lat" (lateral)
  std::string protocol = "point";        // each column's unless it names its own
  std::vector<double> horizons;          // seconds
  std::vector<PublishedColumn> columns;  // empty: nothing published
};

// Published per-scene figures of a benchmark (published_scenes.h): rows of
// other papers' models, ADE / FDE on each of our datasets and the printed
// average, each row with the conventions it was measured under.
struct PublishedSceneRow {
  std::string name;                         // the row's key in the file
  std::string label;                        // "GroupNet"
  std::string source;                       // where the numbers were read
  std::string best_of;                      // "per-agent" | "scene"; "" for the point protocol
  std::string sample_set;                   // "every-agent" | "sgan" | "unstated"
  std::string leak;                         // a known leak of the published code; "" none known
  std::vector<double> ade, fde;             // per dataset (m)
  double average_ade = 0, average_fde = 0;  // as printed
};
struct PublishedScenes {
  std::string file;                   // configs/paper/... it was read from
  std::string benchmark;              // "ETH/UCY, leave one scene out"
  std::string protocol = "point";     // or "best-of-K"
  int64_t samples = 1;                // K of best-of-K
  std::vector<std::string> datasets;  // our dataset names the values belong to
  std::vector<PublishedSceneRow> rows;
};

// Which columns the report's intervals table compares (experiment.intervals;
// report_intervals.cpp). Every pair of columns gets a paired bootstrap in
// intervals.csv; these are the rows of the report's table.
struct Comparisons {
  std::vector<std::string> baselines;  // each other column against the best of these
  std::vector<std::pair<std::string, std::string>> pairs;  // (a, b): a against b
  int64_t resamples = 1000;
  uint64_t seed = 0;
};

struct Manifest {
  std::string experiment;
  std::string profile;  // "" = none
  std::vector<uint64_t> seeds{0};
  std::string dataset;
  double frame_rate = 10.0;
  std::vector<std::string> runs;  // every run, in order
  // The report's columns: a name and the runs it averages (runs differing
  // in their seed only). Empty: one column per run.
  std::vector<std::pair<std::string, std::vector<std::string>>> columns;
  Published published;  // copied from the experiment's file, so zoo report needs no config
  std::vector<PublishedScenes> published_scenes;  // experiment.published_scenes, copied too
  // An experiment on several datasets (experiment.datasets): each dataset's
  // name and the folder holding its own experiment; no runs of its own.
  std::vector<std::pair<std::string, std::string>> datasets;
  Comparisons comparisons;
};

void write_manifest(const std::filesystem::path& dir, const Manifest& manifest);
Manifest read_manifest(const std::filesystem::path& dir);

// Writes dir/report.md, dir/results.csv, dir/tables.tex and the figures
// from dir/RUN/metrics.json; returns the report's text. For an experiment
// on several datasets, rebuilds each dataset's report, then writes the
// tables with rows dataset x horizon (report_datasets.cpp).
std::string write_report(const std::filesystem::path& dir);

// A plain table of one metrics.json for the terminal (zoo eval).
std::string metrics_table(const JsonValue& metrics);

}  // namespace zoo::cli
