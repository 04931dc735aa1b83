#pragma once
// run_dir/timing.json: how long a run of an experiment took, beside its
// metrics.json (which stays a function of the config and seed alone, so
// that a resumed or repeated run writes the same bytes). Training time is
// the sum of the checkpoint's epochs (each epoch's training and validation,
// kept across resumes; epochs of checkpoints written before zoo recorded
// them are counted as unrecorded); evaluation time is this process's.
//
//   {"threads": 2, "epochs": 12, "training_seconds": 431.2,
//    "unrecorded_epochs": 0, "evaluation_seconds": 3.1}
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zoo::cli {

struct RunTiming {
  int64_t threads = 0;  // LibTorch threads the run was given
  int64_t epochs = 0;   // 0: not trained
  double training_seconds = 0;
  int64_t unrecorded_epochs = 0;
  double evaluation_seconds = 0;
};

// `epoch_seconds`: the checkpoint curve's seconds, NaN where not recorded.
RunTiming run_timing(const std::vector<double>& epoch_seconds, double evaluation_seconds,
                     int64_t threads);
void write_run_timing(const std::filesystem::path& run_dir, const RunTiming& t);
// nullopt when the run has no timing.json (written before it existed);
// throws zoo::Error naming the file when it is damaged.
std::optional<RunTiming> read_run_timing(const std::filesystem::path& run_dir);

// The report's "Wall time" section of the runs in dir (their first seed's
// run per column): threads, epochs, training and evaluation time; "" when
// no run has a timing.json.
std::string timing_markdown(const std::filesystem::path& dir, const std::vector<std::string>& runs);
// Of an experiment on several datasets: minutes per run (rows) and dataset
// folder (columns) and the totals.
std::string timing_by_dataset_markdown(
    const std::filesystem::path& dir, const std::vector<std::string>& runs,
    const std::vector<std::pair<std::string, std::string>>& datasets);

}  // namespace zoo::cli
