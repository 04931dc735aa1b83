#include "experiment.h"

#include <fmt/format.h>

#include <algorithm>

#include <zoo/error.h>

#include "cli.h"
#include "sweep.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

// experiment.seeds = [0, 1, 2]: every run once per seed, "<run>-seed<s>",
// reported as mean +- std over the seeds (instead of `seed`).
std::vector<uint64_t> read_seeds(const Config& e, std::optional<uint64_t> flag) {
  const uint64_t seed = flag ? *flag : static_cast<uint64_t>(e.get_int("seed", 0));
  e.mark_used("seed");
  if (!e.has("seeds")) return {seed};
  if (e.has("seed")) e.fail("seeds", "expected either seed or seeds, got both");
  std::vector<uint64_t> seeds;
  for (int64_t s : e.get_int_list("seeds")) {
    if (s < 0) e.fail("seeds", fmt::format("expected integers >= 0, got {}", s));
    if (std::find(seeds.begin(), seeds.end(), static_cast<uint64_t>(s)) != seeds.end())
      e.fail("seeds", fmt::format("seed {} is listed twice", s));
    seeds.push_back(static_cast<uint64_t>(s));
  }
  if (seeds.empty()) e.fail("seeds", "expected at least one seed");
  return seeds;
}

// experiment.intervals: the pairs of columns the report's intervals table
// shows (report_intervals.h); every name must be a column of the experiment.
//   [experiment.intervals]
//   baselines = ["cv", "vlstm"]     # each other column against the best of these
//   resamples = 1000                # paired bootstrap resamples (seeded)
//   seed = 0
//   [experiment.intervals.against]  # a column against each listed column
//   rhino = ["rhino-wo-hg", "rhino-wo-mm"]
Comparisons read_comparisons(const Config& e, const std::vector<RunSpec>& runs) {
  Comparisons c;
  const Config t = e.table("intervals");
  std::vector<std::string> columns;
  for (const RunSpec& r : runs)
    if (columns.empty() || columns.back() != r.column) columns.push_back(r.column);
  auto check = [&](const Config& table, const std::string& key, const std::string& name) {
    if (std::find(columns.begin(), columns.end(), name) == columns.end())
      table.fail(key, fmt::format("expected a column of the experiment ({}), got '{}'",
                                  fmt::join(columns, ", "), name));
  };
  c.baselines = t.get_string_list("baselines", {});
  for (const std::string& b : c.baselines)
    check(t, "baselines", b);
  c.resamples = t.get_int_at_least("resamples", 10, c.resamples);
  c.seed = static_cast<uint64_t>(t.get_int_at_least("seed", 0, 0));
  const Config against = t.table("against");
  for (const std::string& a : columns) {  // in column order
    if (!against.has(a)) continue;
    for (const std::string& b : against.get_string_list(a)) {
      check(against, a, b);
      if (b == a) against.fail(a, fmt::format("'{}' against itself", a));
      c.pairs.emplace_back(a, b);
    }
  }
  for (const std::string& k : against.keys())
    check(against, k, k);
  return c;
}

// The runs of the listed run `name` ([runs.NAME]): one per sweep point (a
// swept run) and seed, each with its own copy of the model config.
void read_run(const Config& experiment, const std::string& name, const Sweep& sweep,
              const std::vector<uint64_t>& seeds, std::vector<RunSpec>& runs) {
  const Config e = experiment.table("experiment");
  Config r = experiment.table("runs." + name);
  if (r.empty()) e.fail("runs", fmt::format("'{}' has no [runs.{}] table", name, name));
  auto load_model = [&r, &e] {
    Config model = Config::load(r.get_path("model"));
    if (std::string p = r.get_string("profile", ""); !p.empty()) model.apply_profile(p);
    // [experiment.run_overrides]: merged over every run (a smoke profile's
    // few windows and epochs), before the run's own overrides.
    if (e.has("run_overrides")) model.merge("", e.table("run_overrides"));
    e.mark_used("run_overrides");
    if (r.has("overrides")) model.merge("", r.table("overrides"));
    r.mark_used("overrides");
    model.mark_used("dataset");
    return model;
  };
  const std::string stage_run = r.get_string("stage_run", "");
  if (!stage_run.empty()) {
    bool earlier = false;  // (by column: with seeds, "giraffe" is giraffe-seed0, -seed1, ...)
    for (const RunSpec& s : runs)
      earlier = earlier || s.column == stage_run;
    if (!earlier)
      r.fail("stage_run",
             fmt::format("expected a run listed before '{}', got '{}'", name, stage_run));
  }
  std::vector<SweepPoint> points{{"", {}}};
  if (name == sweep.run) points = sweep.points;
  for (const SweepPoint& point : points) {
    const std::string column = point.label.empty() ? name : name + "-" + point.label;
    for (uint64_t s : seeds) {
      Config model = load_model();
      for (const auto& [key, value] : point.assignments)
        model.set(key, value);
      const std::string suffix = seeds.size() > 1 ? fmt::format("-seed{}", s) : "";
      runs.push_back(
          {column + suffix, model, stage_run.empty() ? "" : stage_run + suffix, s, column});
    }
  }
}

}  // namespace

Schema experiment_schema() {
  return Schema()
      .integer("seed", 0, 0, int64_t{1} << 62, "the runs' seed (--seed overrides it)")
      .integers("seeds", {}, 0, int64_t{1} << 62, "one run of each model per seed, instead of seed")
      .path("dataset", "the dataset config (or datasets)")
      .paths("datasets", "one experiment per dataset config, one report over them")
      .table("dataset_overrides", "merged over the dataset's [dataset]")
      .table("run_overrides", "merged over every run's model config")
      .texts("runs", {}, "the runs, in the report's order (each a [runs.NAME] table)")
      .path("published", "published figures beside ours (configs/paper/*.toml)")
      .paths("published_scenes", "published ADE / FDE per scene, with datasets")
      .table("intervals", "paired bootstrap intervals: baselines, against, resamples, seed");
}

Experiment Experiment::read(const Config& file, std::optional<uint64_t> seed, int dataset_index) {
  Experiment x;
  const Config e = file.table("experiment");
  experiment_schema().check(e, "[experiment]");
  x.name = e.get_string("name");
  x.seeds = read_seeds(e, seed);
  // experiment.published: a file of published figures to show beside ours (published.h).
  if (e.has("published")) x.published = read_published(e.get_path("published"));
  // experiment.published_scenes: files of other papers' ADE / FDE per scene
  // (published_scenes.h), beside a report on several datasets.
  if (e.has("published_scenes")) {
    if (!e.has("datasets"))
      e.fail("published_scenes",
             "expected experiment.datasets too (per-scene figures sit beside the report on "
             "several datasets)");
    for (const fs::path& f : e.get_path_list("published_scenes"))
      x.published_scenes.push_back(read_published_scenes(f));
  }
  if (e.has("datasets")) {
    if (e.has("dataset")) e.fail("datasets", "expected either dataset or datasets, got both");
    x.dataset_files = e.get_path_list("datasets");
    if (x.dataset_files.empty()) e.fail("datasets", "expected at least one dataset config");
    x.per_dataset = true;
    if (dataset_index < 0) return x;  // the parent: each child reads the rest
    if (dataset_index >= static_cast<int>(x.dataset_files.size()))
      throw UsageError(fmt::format("--dataset-index: expected 0 .. {}, got {}",
                                   x.dataset_files.size() - 1, dataset_index));
    x.dataset = Config::load(x.dataset_files[static_cast<std::size_t>(dataset_index)]);
  } else {
    if (dataset_index >= 0)
      throw UsageError("--dataset-index: the experiment has no experiment.datasets");
    x.dataset_files = {e.get_path("dataset")};
    x.dataset = Config::load(x.dataset_files.front());
  }
  if (e.has("dataset_overrides")) x.dataset.merge("dataset", e.table("dataset_overrides"));
  e.mark_used("dataset_overrides");
  for (const char* k : {"model", "train", "eval"})
    x.dataset.mark_used(k);

  const Sweep sweep = read_sweep(file.table("sweep"));
  const std::vector<std::string> listed = e.get_string_list("runs");
  if (!sweep.run.empty() && std::find(listed.begin(), listed.end(), sweep.run) == listed.end())
    file.table("sweep").fail(
        "run", fmt::format("expected a run listed in experiment.runs, got '{}'", sweep.run));
  for (size_t i = 0; i < listed.size(); ++i) {
    if (std::find(listed.begin(), listed.begin() + i, listed[i]) != listed.begin() + i)
      e.fail("runs", fmt::format("'{}' is listed twice (each run once: one column, one folder)",
                                 listed[i]));
  }
  for (const std::string& name : listed)
    read_run(file, name, sweep, x.seeds, x.runs);
  if (x.runs.empty()) e.fail("runs", "expected at least one run");
  for (const std::string& k : file.table("runs").keys()) {
    if (std::find(listed.begin(), listed.end(), k) == listed.end())
      file.table("runs").fail(k, "a run not listed in experiment.runs");
  }
  x.comparisons = read_comparisons(e, x.runs);
  file.check_unused();
  return x;
}

std::vector<std::string> Experiment::run_names() const {
  std::vector<std::string> names;
  for (const RunSpec& r : runs)
    names.push_back(r.name);
  return names;
}

Manifest Experiment::manifest(const std::string& profile, const std::string& dataset_name,
                              double frame_rate) const {
  Manifest m{name,      profile,          seeds, dataset_name, frame_rate, {}, {},
             published, published_scenes, {},    comparisons};
  for (const RunSpec& r : runs) {
    m.runs.push_back(r.name);
    if (m.columns.empty() || m.columns.back().first != r.column)
      m.columns.push_back({r.column, {}});
    m.columns.back().second.push_back(r.name);
  }
  return m;
}

}  // namespace zoo::cli
