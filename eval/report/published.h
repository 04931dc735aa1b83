#pragma once
// Published figures beside ours: an experiment names a file of them
// (`experiment.published = "../paper/ngsim-baselines.toml"`), zoo run copies
// it into the manifest, and the report shows, for each column the file
// names, our value, the published one and the difference (ours minus
// published) at each horizon both have: in report.md, results.csv
// (published_rmse and difference_rmse rows) and tables.tex (a second column
// group).
//
//   [published]
//   dataset = "NGSIM I-80 + US-101"      # what the papers evaluated on
//   metric = "rmse"                      # per-frame RMSE (m), the one supported
//   protocol = "point"
//   horizons = [1, 2, 3, 4, 5]           # seconds
//   [published.columns.cslstm]           # the report column it sits beside
//   label = "CS-LSTM"
//   source = "Deo & Trivedi 2018, Table 1"
//   values = [0.61, 1.27, 2.09, 3.10, 4.37]
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <zoo/json.h>

#include "report_columns.h"

namespace zoo::cli {

// A file's name as reports show it: relative to the working folder when
// inside it, else as given.
std::string report_path(const std::filesystem::path& file);

// Reads and checks a published-figures file; bad input is a one-line error
// naming the file and key.
Published read_published(const std::filesystem::path& file);

// The manifest's "published" object, and back.
void write_published_json(JsonWriter& w, const Published& p);
Published read_published_json(const JsonValue& v, const std::string& source);

// Our point RMSE, the published value and the difference, per horizon and
// column the file names ("" when the experiment has none).
std::string published_markdown(const Manifest& m, const std::vector<Column>& columns);
void published_csv(const Manifest& m, const std::vector<Column>& columns, std::ostream& csv);
std::string published_latex(const Manifest& m, const std::vector<Column>& columns,
                            const std::string& about);

}  // namespace zoo::cli
