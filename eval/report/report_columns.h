#pragma once
// The report's columns read back from finished runs, shared by the
// Markdown / CSV report (report.cpp) and the LaTeX tables (report_latex.cpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <zoo/json.h>

#include "report.h"

namespace zoo::cli {

struct RunMetrics {
  std::string name;
  JsonValue json;
  std::string source;
};

// One report column: a run, or the runs of one configuration over several
// seeds (shown as mean +- sample standard deviation).
struct Column {
  std::string name;
  std::vector<RunMetrics> runs;
  const RunMetrics& first() const { return runs.front(); }
};

struct Stat {
  double mean = 0, std = 0;
  std::size_t n = 0;
};

// dir/RUN/metrics.json of every run, grouped into the manifest's columns.
std::vector<Column> read_columns(const std::filesystem::path& dir, const Manifest& manifest);

std::string slurp(const std::filesystem::path& file);

// The value at key path `keys` ("best_of_k", "rmse", "10"), or nullopt.
std::optional<double> lookup(const RunMetrics& r, const std::vector<std::string>& keys);
// Over a column's runs; nullopt unless every run has the value.
std::optional<Stat> lookup(const Column& c, const std::vector<std::string>& keys);

// "" when missing, "n/a" for NaN, else formatted.
std::string cell(std::optional<double> v, const char* format = "{:.3f}");
// "1.234" for one run, "1.234 ± 0.056" over seeds.
std::string cell(std::optional<Stat> s, const char* format = "{:.3f}");
// The csv cells of a column: ",mean", and ",std" too when it has several runs.
std::string csv_cells(const Column& c, const std::vector<std::string>& keys);

// Horizon keys of a {"10": .., "20": ..} object, in numeric order.
std::vector<std::string> sorted_horizons(const JsonValue& per_horizon);
// Horizons (frame numbers) of the first run that has `group`.
std::vector<std::string> horizons_of(const std::vector<Column>& columns, const std::string& group);

// The prediction protocols a report has a table for.
struct Section {
  std::string title, group, protocol;  // group "" = the point protocol at the top level
};
const std::vector<Section>& report_sections();

// report.md, results.csv and tables.tex of an experiment on several
// datasets (report_datasets.cpp): rows dataset x horizon, columns the runs.
std::string write_dataset_report(const std::filesystem::path& dir, const Manifest& manifest);

// " Best-of-K: minADE_K / minFDE_K per agent ..., minADE at ...": the
// conventions a run's metrics.json names (eval/metrics/README.md
// "Conventions"), as reports state them; "" for a run without candidates.
std::string conventions_sentence(const JsonValue& metrics);

// Text escaped for LaTeX, and a cell: "1.234", "$1.234 \pm 0.056$" over
// seeds, "--" when missing (report_latex.cpp).
std::string latex_escape(const std::string& text);
std::string latex_cell(std::optional<Stat> s);

// tables.tex (report_latex.cpp): one LaTeX table per protocol and the lateral RMSE.
std::string latex_tables(const Manifest& manifest, const std::vector<Column>& columns);

}  // namespace zoo::cli
