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
};

void write_manifest(const std::filesystem::path& dir, const Manifest& manifest);
Manifest read_manifest(const std::filesystem::path& dir);

// Writes dir/report.md, dir/results.csv and dir/tables.tex from dir/RUN/metrics.json;
// returns the report's text.
std::string write_report(const std::filesystem::path& dir);

// A plain table of one metrics.json for the terminal (zoo eval).
std::string metrics_table(const JsonValue& metrics);

}  // namespace zoo::cli
