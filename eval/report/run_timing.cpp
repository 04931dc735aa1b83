#include "run_timing.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include <zoo/error.h>
#include <zoo/json.h>
#include <zoo/runtime.h>

#include "report_columns.h"

namespace zoo::cli {
namespace fs = std::filesystem;

RunTiming run_timing(const std::vector<double>& epoch_seconds, double evaluation_seconds,
                     int64_t threads) {
  RunTiming t;
  t.threads = threads;
  t.epochs = static_cast<int64_t>(epoch_seconds.size());
  for (double s : epoch_seconds) {
    if (std::isnan(s))
      ++t.unrecorded_epochs;
    else
      t.training_seconds += s;
  }
  t.evaluation_seconds = evaluation_seconds;
  return t;
}

void write_run_timing(const fs::path& run_dir, const RunTiming& t) {
  JsonWriter w;
  w.begin_object().key("threads").value(t.threads).key("epochs").value(t.epochs);
  w.key("training_seconds").value(t.training_seconds);
  w.key("unrecorded_epochs").value(t.unrecorded_epochs);
  w.key("evaluation_seconds").value(t.evaluation_seconds).end_object();
  write_file_atomic(run_dir / "timing.json", w.str() + "\n");
}

std::optional<RunTiming> read_run_timing(const fs::path& run_dir) {
  const fs::path file = run_dir / "timing.json";
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  const std::string source = file.string();
  const JsonValue v = parse_json(slurp(file), source);
  RunTiming t;
  t.threads = static_cast<int64_t>(v.at("threads", source).as_number(source));
  t.epochs = static_cast<int64_t>(v.at("epochs", source).as_number(source));
  t.training_seconds = v.at("training_seconds", source).as_number(source);
  t.unrecorded_epochs = static_cast<int64_t>(v.at("unrecorded_epochs", source).as_number(source));
  t.evaluation_seconds = v.at("evaluation_seconds", source).as_number(source);
  if (t.threads < 0 || t.epochs < 0 || t.unrecorded_epochs < 0 || t.unrecorded_epochs > t.epochs ||
      !(t.training_seconds >= 0) || !(t.evaluation_seconds >= 0))
    throw Error(source + ": expected counts and seconds >= 0 (unrecorded_epochs <= epochs)");
  return t;
}

namespace {

std::string minutes(double seconds) {
  return fmt::format("{:.1f}", seconds / 60.0);
}

std::string training_cell(const RunTiming& t) {
  if (t.epochs == 0) return "not trained";
  std::string text = fmt::format("{} ({} epochs)", minutes(t.training_seconds), t.epochs);
  if (t.unrecorded_epochs > 0) text += fmt::format(", {} not timed", t.unrecorded_epochs);
  return text;
}

}  // namespace

std::string timing_markdown(const fs::path& dir, const std::vector<std::string>& runs) {
  std::ostringstream md;
  bool any = false;
  double total = 0;
  for (const std::string& run : runs) {
    const std::optional<RunTiming> t = read_run_timing(dir / run);
    if (!t) continue;
    if (!any)
      md << "## Wall time\n\nMinutes of each run (timing.json): training (each epoch's "
            "training and validation, summed over resumes; a checkpoint copied from a sibling "
            "experiment keeps its own) and evaluation of the test split.\n\n| run | threads | "
            "training, min | evaluation, min |\n|---|---|---|---|\n";
    any = true;
    total += t->training_seconds + t->evaluation_seconds;
    md << fmt::format("| {} | {} | {} | {} |\n", run, t->threads, training_cell(*t),
                      minutes(t->evaluation_seconds));
  }
  if (!any) return "";
  md << fmt::format("| all | | {} in all | |\n\n", minutes(total));
  return md.str();
}

std::string timing_by_dataset_markdown(
    const fs::path& dir, const std::vector<std::string>& runs,
    const std::vector<std::pair<std::string, std::string>>& datasets) {
  std::ostringstream md;
  std::vector<double> per_dataset(datasets.size());
  bool any = false;
  std::ostringstream rows;
  for (const std::string& run : runs) {
    rows << "| " << run << " |";
    double sum = 0;
    for (std::size_t d = 0; d < datasets.size(); ++d) {
      const std::optional<RunTiming> t = read_run_timing(dir / datasets[d].second / run);
      if (!t) {
        rows << " |";
        continue;
      }
      any = true;
      const double s = t->training_seconds + t->evaluation_seconds;
      sum += s, per_dataset[d] += s;
      rows << " " << minutes(s) << " |";
    }
    rows << " " << minutes(sum) << " |\n";
  }
  if (!any) return "";
  md << "## Wall time\n\nMinutes of training and evaluation per run and dataset (each "
        "dataset's report splits them; timing.json of each run).\n\n| run |";
  std::string rule = "|---|";
  for (const auto& [name, folder] : datasets)
    md << " " << name << " |", rule += "---|";
  md << " all |\n" << rule << "---|\n" << rows.str() << "| all |";
  double total = 0;
  for (double s : per_dataset)
    md << " " << minutes(s) << " |", total += s;
  md << " " << minutes(total) << " |\n\n";
  return md.str();
}

}  // namespace zoo::cli
