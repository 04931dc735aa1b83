#pragma once
// The report's intervals (DESIGN §7): a paired bootstrap (bootstrap.h) of
// the RMSE difference for every pair of columns scored on the same windows,
// all of them in dir/intervals.csv, and in report.md the pairs the
// experiment names (experiment.intervals): each column against the best
// baseline, and each listed pair, with the 95 % interval and the
// differences whose interval excludes 0 in bold. A column is represented by
// its first run (its first seed).
#include <filesystem>
#include <string>
#include <vector>

#include "report_columns.h"

namespace zoo::cli {

std::string intervals_markdown(const std::filesystem::path& dir, const Manifest& manifest,
                               const std::vector<Column>& columns);

// Of an experiment on several datasets (report_datasets.cpp): for the
// pairs the experiment names (each column against each listed baseline,
// and each listed pair), ADE(a) - ADE(b) and FDE(a) - FDE(b) averaged over
// the datasets, each dataset's mean difference over its own windows, with
// the 95 % interval of a paired bootstrap that resamples every dataset's
// windows (bootstrap.h paired_bootstrap_mean); point and best of K (same K).
// `dirs[i]` holds the runs of `columns[i]`; "" when no pair has window
// errors with ADE / FDE in every dataset.
std::string average_intervals_markdown(const std::vector<std::filesystem::path>& dirs,
                                       const std::vector<std::vector<Column>>& columns,
                                       const Comparisons& comparisons);

// The baseline with the lowest point RMSE at the last horizon, "" if none
// of `baselines` is a column with that value.
std::string best_baseline(const std::vector<Column>& columns,
                          const std::vector<std::string>& baselines);

}  // namespace zoo::cli
