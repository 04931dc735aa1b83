#include "report.h"

#include "published.h"
#include "published_scenes.h"
#include "report_columns.h"
#include "report_figures.h"
#include "report_intervals.h"
#include "report_training.h"
#include "run_timing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <zoo/checksum.h>
#include <zoo/error.h>
#include <zoo/runtime.h>

namespace zoo::cli {
namespace fs = std::filesystem;

namespace {

// "| horizon | a | b |" and its separator row.
std::string table_header(const std::vector<Column>& columns) {
  std::string head = "| horizon |", rule = "|---|";
  for (const Column& c : columns)
    head += " " + c.name + " |", rule += "---|";
  return head + "\n" + rule + "\n";
}

// "share_L" from {"share", "L"}.
std::string join_key(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& p : path)
    out += (out.empty() ? "" : "_") + p;
  return out;
}

// One row per run: its model and how its predictions were made
// (metrics.json "model_notes", e.g. where RHINO draws Z).
void write_run_notes(const std::vector<Column>& columns, std::ostream& md) {
  md << "| run | model | how it predicts |\n|---|---|---|\n";
  for (const Column& c : columns) {
    const RunMetrics& r = c.first();
    std::vector<std::string> notes;
    if (r.json.has("model_notes"))
      for (const auto& [k, v] : r.json.object.at("model_notes").object)
        notes.push_back(k + ": " + v.string);
    std::string joined;
    for (const std::string& n : notes)
      joined += (joined.empty() ? "" : "; ") + n;
    md << "| " << c.name << " | " << r.json.at("model", r.source).string << " | " << joined
       << " |\n";
  }
  md << "\n";
}

// The L/K/R accuracy of the models that predict modes, beside each class's
// share (always answering K scores the share of K).
void write_intention(const std::vector<Column>& columns, std::ostream& md, std::ostream& csv) {
  if (std::none_of(columns.begin(), columns.end(),
                   [](const Column& c) { return c.first().json.has("intention"); }))
    return;
  std::vector<std::pair<std::string, std::vector<std::string>>> rows = {{"accuracy", {"accuracy"}}};
  for (const char* m : {"L", "K", "R"})
    rows.push_back({fmt::format("share of {}", m), {"share", m}});
  for (const char* m : {"L", "K", "R"})
    rows.push_back({fmt::format("recall of {}", m), {"recall", m}});
  md << "\n\n## Intention: the target's most probable lateral mode (L/K/R) against its "
        "label\n\nAlways answering K would score the share of K.\n\n";
  std::string head = "| |", rule = "|---|";
  for (const Column& c : columns)
    head += " " + c.name + " |", rule += "---|";
  md << head << "\n" << rule << "\n";
  for (const auto& [label, path] : rows) {
    std::vector<std::string> key = path;
    key.insert(key.begin(), "intention");
    md << "| " << label << " |";
    csv << "intention_" << join_key(path) << ",,";
    for (const Column& c : columns) {
      md << " " << cell(lookup(c, key)) << " |";
      csv << csv_cells(c, key);
    }
    md << "\n";
    csv << "\n";
  }
}

// The metrics a run named in [eval] metrics beyond the built-in ones
// (metrics.json "metrics"): one table per metric, a row per scalar and per
// (value, horizon); results.csv rows metric_NAME_KEY[_h].
void write_plugin_metrics(const std::vector<Column>& columns, std::ostream& md, std::ostream& csv) {
  std::map<std::string, std::vector<std::vector<std::string>>> rows;  // metric -> key paths
  for (const Column& c : columns) {
    const RunMetrics& r = c.first();
    if (!r.json.has("metrics")) continue;
    for (const auto& [name, v] : r.json.object.at("metrics").object) {
      auto& paths = rows[name];
      auto add = [&paths](std::vector<std::string> p) {
        if (std::find(paths.begin(), paths.end(), p) == paths.end()) paths.push_back(p);
      };
      if (v.has("scalars"))
        for (const auto& [k, x] : v.object.at("scalars").object)
          add({"scalars", k});
      if (v.has("per_horizon"))
        for (const auto& [k, hs] : v.object.at("per_horizon").object)
          for (const auto& [h, x] : hs.object)
            add({"per_horizon", k, h});
    }
  }
  for (const auto& [name, paths] : rows) {
    md << "\n\n## Metric `" << name << "` ([eval] metrics)\n\n| |";
    std::string rule = "|---|";
    for (const Column& c : columns)
      md << " " << c.name << " |", rule += "---|";
    md << "\n" << rule << "\n";
    for (const std::vector<std::string>& p : paths) {
      std::vector<std::string> key{"metrics", name};
      key.insert(key.end(), p.begin(), p.end());
      const std::string label = p.size() == 2 ? p[1] : p[1] + " at " + p[2];
      md << "| " << label << " |";
      csv << "metric_" << name << "_" << join_key(std::vector<std::string>(p.begin() + 1, p.end()))
          << ",,";
      for (const Column& c : columns) {
        md << " " << cell(lookup(c, key)) << " |";
        csv << csv_cells(c, key);
      }
      md << "\n";
      csv << "\n";
    }
  }
}

// RMSE by the target's maneuver label (DESIGN §7 breakdowns): per protocol
// the runs have, rows label x horizon; results.csv rows rmse_L, rmse_K, rmse_R.
void write_breakdown(const std::vector<Column>& columns, double frame_rate, std::ostream& md,
                     std::ostream& csv) {
  const RunMetrics& first = columns.front().first();
  if (!first.json.has("by_maneuver")) return;  // metrics.json from before the breakdown
  std::string counts;
  for (const char* m : {"L", "K", "R"})
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", m,
                          cell(lookup(first, {"by_maneuver", m, "windows"}), "{:.0f}"));
  for (const Section& s : report_sections()) {
    const std::vector<std::string> horizons = horizons_of(columns, s.group);
    if (horizons.empty()) continue;
    md << "\n\n## " << s.title
       << ", by the target's maneuver\n\nL / R / K: the target's label by its "
          "dataset's rule ([dataset.windows] maneuver: \"lanes\", in a lane to the left / "
          "right of its lane at t or the same one at t + 4 s; \"turn\", its heading turned "
          "left / right by more than turn_degrees, or neither); windows: "
       << counts << ".\n\n";
    std::string head = "| maneuver, horizon |", rule = "|---|";
    for (const Column& c : columns)
      head += " " + c.name + " |", rule += "---|";
    md << head << "\n" << rule << "\n";
    for (const char* m : {"L", "K", "R"}) {
      for (const std::string& h : horizons) {
        std::vector<std::string> key{"by_maneuver", m, "rmse", h};
        if (!s.group.empty()) key.insert(key.begin() + 2, s.group);
        md << fmt::format("| {}, {:.1f} s ({}) |", m, std::stoi(h) / frame_rate, h);
        csv << "rmse_" << m << "," << s.protocol << "," << h;
        for (const Column& c : columns) {
          md << " " << cell(lookup(c, key)) << " |";
          csv << csv_cells(c, key);
        }
        md << "\n";
        csv << "\n";
      }
    }
  }
}

}  // namespace

void write_manifest(const fs::path& dir, const Manifest& m) {
  JsonWriter w;
  w.begin_object().key("experiment").value(m.experiment).key("profile").value(m.profile);
  w.key("seeds").begin_array();
  for (uint64_t seed : m.seeds)
    w.value(static_cast<int64_t>(seed));
  w.end_array().key("dataset").value(m.dataset);
  w.key("frame_rate").value(m.frame_rate).key("runs").begin_array();
  for (const std::string& r : m.runs)
    w.value(r);
  w.end_array().key("columns").begin_array();
  for (const auto& [name, runs] : m.columns) {
    w.begin_object().key("name").value(name).key("runs").begin_array();
    for (const std::string& r : runs)
      w.value(r);
    w.end_array().end_object();
  }
  w.end_array();
  if (!m.published.columns.empty()) write_published_json(w.key("published"), m.published);
  if (!m.published_scenes.empty()) {
    w.key("published_scenes").begin_array();
    for (const PublishedScenes& p : m.published_scenes)
      write_published_scenes_json(w, p);
    w.end_array();
  }
  if (!m.datasets.empty()) {
    w.key("datasets").begin_array();
    for (const auto& [name, folder] : m.datasets)
      w.begin_object().key("name").value(name).key("folder").value(folder).end_object();
    w.end_array();
  }
  const Comparisons& c = m.comparisons;
  w.key("intervals").begin_object().key("resamples").value(c.resamples);
  w.key("seed").value(static_cast<int64_t>(c.seed)).key("baselines").begin_array();
  for (const std::string& b : c.baselines)
    w.value(b);
  w.end_array().key("pairs").begin_array();
  for (const auto& [a, b] : c.pairs)
    w.begin_array().value(a).value(b).end_array();
  w.end_array().end_object();
  w.end_object();
  write_file_atomic(dir / "manifest.json", with_json_crc(w.str()) + "\n");
}

Manifest read_manifest(const fs::path& dir) {
  const fs::path file = dir / "manifest.json";
  std::error_code ec;
  if (!fs::exists(file, ec)) throw Error(file.string() + ": not found (is this a zoo run folder?)");
  const std::string source = file.string();
  JsonValue v = parse_checksummed_json(slurp(file), source);
  Manifest m;
  m.experiment = v.at("experiment", source).string;
  m.profile = v.at("profile", source).string;
  m.seeds.clear();
  if (v.has("seeds")) {
    for (const JsonValue& seed : v.at("seeds", source).array)
      m.seeds.push_back(static_cast<uint64_t>(seed.as_number(source)));
  } else {  // written before seeds existed
    m.seeds.push_back(static_cast<uint64_t>(v.at("seed", source).as_number(source)));
  }
  m.dataset = v.at("dataset", source).string;
  m.frame_rate = v.at("frame_rate", source).as_number(source);
  for (const JsonValue& r : v.at("runs", source).array)
    m.runs.push_back(r.string);
  if (v.has("columns")) {
    for (const JsonValue& c : v.at("columns", source).array) {
      std::vector<std::string> runs;
      for (const JsonValue& r : c.at("runs", source).array)
        runs.push_back(r.string);
      m.columns.push_back({c.at("name", source).string, runs});
    }
  }
  if (v.has("published")) m.published = read_published_json(v.at("published", source), source);
  if (v.has("published_scenes"))
    for (const JsonValue& p : v.at("published_scenes", source).array)
      m.published_scenes.push_back(read_published_scenes_json(p, source));
  if (v.has("datasets"))
    for (const JsonValue& d : v.at("datasets", source).array)
      m.datasets.emplace_back(d.at("name", source).string, d.at("folder", source).string);
  if (v.has("intervals")) {  // absent from manifests written before intervals
    const JsonValue& c = v.at("intervals", source);
    m.comparisons.resamples = static_cast<int64_t>(c.at("resamples", source).as_number(source));
    m.comparisons.seed = static_cast<uint64_t>(c.at("seed", source).as_number(source));
    for (const JsonValue& b : c.at("baselines", source).array)
      m.comparisons.baselines.push_back(b.string);
    for (const JsonValue& p : c.at("pairs", source).array) {
      if (p.array.size() != 2) throw Error(source + ": intervals.pairs: expected [a, b] pairs");
      m.comparisons.pairs.emplace_back(p.array[0].string, p.array[1].string);
    }
  }
  if (m.columns.empty())
    for (const std::string& r : m.runs)
      m.columns.push_back({r, {r}});
  return m;
}

std::string conventions_sentence(const JsonValue& v) {
  if (!v.has("best_of")) return "";
  const bool scene = v.at("best_of", "metrics").string == "scene";
  const bool at_fde = v.has("min_ade_at") && v.at("min_ade_at", "metrics").string == "min-fde";
  return fmt::format(" Best-of-K: minADE_K / minFDE_K {}, minADE at {}.",
                     scene ? "jointly per scene (one sample for all targets of a scene window)"
                           : "per agent (each target's own best sample)",
                     at_fde ? "the sample of minimum FDE" : "its own best sample");
}

std::string write_report(const fs::path& dir) {
  Manifest m = read_manifest(dir);
  if (!m.datasets.empty()) {
    for (const auto& [name, folder] : m.datasets)
      write_report(dir / folder);
    return write_dataset_report(dir, m);
  }
  std::vector<Column> runs = read_columns(dir, m);  // the report's columns
  const RunMetrics& first = runs.front().first();
  std::string seeds;
  for (uint64_t seed : m.seeds)
    seeds += (seeds.empty() ? "" : ", ") + std::to_string(seed);
  std::ostringstream md, csv;
  md << fmt::format("# {}\n\n", m.experiment);
  md << fmt::format(
      "Dataset `{}`, split `{}` ({} windows), {} {}, profile `{}`. RMSE at horizon h is the root "
      "of the mean squared displacement of the target at frame h (not an average up to h), in "
      "metres; ADE/FDE in metres; miss rate: final displacement above {} m.{}{}\n\n",
      m.dataset, first.json.at("split", first.source).string,
      cell(lookup(first, {"windows"}), "{:.0f}"), m.seeds.size() > 1 ? "seeds" : "seed", seeds,
      m.profile.empty() ? "none" : m.profile, cell(lookup(first, {"miss_threshold"}), "{:g}"),
      conventions_sentence(first.json),
      m.seeds.size() > 1 ? " Each value is the mean ± the sample standard deviation over the "
                           "seeds (results.csv: a `NAME std` column beside each mean)."
                         : "");
  md << smoke_test_sentence(runs);
  write_run_notes(runs, md);
  csv << "metric,protocol,horizon";
  for (const Column& c : runs)
    csv << "," << c.name << (c.runs.size() > 1 ? "," + c.name + " std" : "");
  csv << "\n";

  for (const Section& s : report_sections()) {
    std::vector<std::string> horizons = horizons_of(runs, s.group);
    if (horizons.empty()) continue;
    auto key = [&s](std::vector<std::string> rest) {
      if (!s.group.empty()) rest.insert(rest.begin(), s.group);
      return rest;
    };
    md << "## " << s.title << "\n\n" << table_header(runs);
    for (const std::string& h : horizons) {
      md << fmt::format("| {:.1f} s ({}) |", std::stoi(h) / m.frame_rate, h);
      for (const Column& c : runs)
        md << " " << cell(lookup(c, key({"rmse", h}))) << " |";
      md << "\n";
    }
    for (const auto& [label, name] : std::vector<std::pair<std::string, std::string>>{
             {"ADE", "ade"}, {"FDE", "fde"}, {"miss rate", "miss_rate"}}) {
      md << "| " << label << " |";
      for (const Column& c : runs)
        md << " " << cell(lookup(c, key({name}))) << " |";
      md << "\n";
    }
    md << "\n";
    for (const char* metric : {"rmse", "rmse_lat", "rmse_lon"}) {
      for (const std::string& h : horizons) {
        csv << metric << "," << s.protocol << "," << h;
        for (const Column& c : runs)
          csv << csv_cells(c, key({metric, h}));
        csv << "\n";
      }
    }
    for (const char* metric : {"ade", "fde", "miss_rate"}) {
      csv << metric << "," << s.protocol << ",";
      for (const Column& c : runs)
        csv << csv_cells(c, key({metric}));
      csv << "\n";
    }
  }
  md << published_markdown(m, runs);
  published_csv(m, runs, csv);
  std::vector<std::string> lat = horizons_of(runs, "");
  md << "## Lateral / longitudinal RMSE (m), point prediction\n\n" << table_header(runs);
  for (const std::string& h : lat) {
    md << fmt::format("| {:.1f} s ({}) |", std::stoi(h) / m.frame_rate, h);
    for (const Column& c : runs) {
      md << " " << cell(lookup(c, {"rmse_lat", h})) << " / " << cell(lookup(c, {"rmse_lon", h}))
         << " |";
    }
    md << "\n";
  }
  md << intervals_markdown(dir, m, runs);
  write_breakdown(runs, m.frame_rate, md, csv);
  md << smoothness_markdown(runs, csv);
  md << training_markdown(runs);
  if (std::string t = timing_markdown(dir, m.runs); !t.empty()) md << "\n" << t;
  write_intention(runs, md, csv);
  write_plugin_metrics(runs, md, csv);
  const auto figures = report_figures(m, runs);
  md << "\n## Figures\n\n";
  for (const auto& [file, text] : figures) {
    write_file_atomic(dir / file, text);
    md << fmt::format("![{}]({})\n", file.substr(0, file.size() - 4), file);
  }
  write_file_atomic(dir / "results.csv", csv.str());
  write_file_atomic(dir / "tables.tex", latex_tables(m, runs));
  write_file_atomic(dir / "report.md", md.str());
  return md.str();
}

std::string metrics_table(const JsonValue& v) {
  const std::string src = "metrics";
  RunMetrics r{"", v, src};
  std::ostringstream out;
  out << fmt::format("{} on {} ({}, {} windows)\n", v.at("model", src).string,
                     v.at("dataset", src).string, v.at("split", src).string,
                     cell(lookup(r, {"windows"}), "{:.0f}"));
  out << "horizon   rmse    lat     lon\n";
  for (const std::string& h : sorted_horizons(v.at("rmse", src))) {
    out << fmt::format("{:>7}  {:6.3f}  {:6.3f}  {:6.3f}\n", h,
                       v.at("rmse", src).at(h, src).as_number(src),
                       v.at("rmse_lat", src).at(h, src).as_number(src),
                       v.at("rmse_lon", src).at(h, src).as_number(src));
  }
  out << fmt::format("ADE {}  FDE {}  miss rate {}\n", cell(lookup(r, {"ade"})),
                     cell(lookup(r, {"fde"})), cell(lookup(r, {"miss_rate"})));
  if (v.has("best_of_k")) {
    auto text = [&](const char* key, const char* fallback) {
      return v.has(key) ? v.at(key, src).string : std::string(fallback);
    };
    out << fmt::format("minADE_{0} {1}  minFDE_{0} {2}  (best of {0}: {3}, minADE at {4})\n",
                       cell(lookup(r, {"best_of_k", "k"}), "{:.0f}"),
                       cell(lookup(r, {"best_of_k", "ade"})), cell(lookup(r, {"best_of_k", "fde"})),
                       text("best_of", "per-agent"), text("min_ade_at", "own"));
  }
  return out.str();
}

}  // namespace zoo::cli
