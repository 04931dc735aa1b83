#include "report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <zoo/error.h>
#include <zoo/runtime.h>

namespace zoo::cli {
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot read (is the run finished?)");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunMetrics {
  std::string name;
  JsonValue json;
  std::string source;
};

// The value at key path `keys` ("best_of_k", "rmse", "10"), or nullopt.
std::optional<double> lookup(const RunMetrics& r, const std::vector<std::string>& keys) {
  const JsonValue* v = &r.json;
  for (const std::string& k : keys) {
    if (!v->has(k)) return std::nullopt;
    v = &v->object.at(k);
  }
  return v->as_number(r.source);
}

std::string cell(std::optional<double> v, const char* format = "{:.3f}") {
  if (!v) return "";
  return std::isnan(*v) ? "n/a" : fmt::format(fmt::runtime(format), *v);
}

// Horizon keys of a {"10": .., "20": ..} object, in numeric order.
std::vector<std::string> sorted_horizons(const JsonValue& per_horizon) {
  std::vector<std::pair<int, std::string>> h;
  for (const auto& [k, v] : per_horizon.object)
    h.emplace_back(std::stoi(k), k);
  std::sort(h.begin(), h.end());
  std::vector<std::string> out;
  for (auto& p : h)
    out.push_back(p.second);
  return out;
}

// Horizons (frame numbers) of the first run that has `group`.
std::vector<std::string> horizons_of(const std::vector<RunMetrics>& runs,
                                     const std::string& group) {
  for (const RunMetrics& r : runs) {
    const JsonValue* g =
        group.empty() ? &r.json : (r.json.has(group) ? &r.json.object.at(group) : nullptr);
    if (g && g->has("rmse")) return sorted_horizons(g->object.at("rmse"));
  }
  return {};
}

// "| horizon | a | b |" and its separator row.
std::string table_header(const std::vector<RunMetrics>& runs) {
  std::string head = "| horizon |", rule = "|---|";
  for (const RunMetrics& r : runs)
    head += " " + r.name + " |", rule += "---|";
  return head + "\n" + rule + "\n";
}

// "share_L" from {"share", "L"}.
std::string join_key(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& p : path)
    out += (out.empty() ? "" : "_") + p;
  return out;
}

struct Section {
  std::string title, group, protocol;  // group "" = the point protocol at the top level
};

const std::vector<Section> kSections = {
    {"RMSE (m), point prediction", "", "point"},
    {"RMSE (m), best of K samples or modes", "best_of_k", "best-of-K"},
    {"RMSE (m), mean of K samples or modes", "mean_of_k", "mean-of-K"},
};

// One row per run: its model and how its predictions were made
// (metrics.json "model_notes", e.g. where RHINO draws Z).
void write_run_notes(const std::vector<RunMetrics>& runs, std::ostream& md) {
  md << "| run | model | how it predicts |\n|---|---|---|\n";
  for (const RunMetrics& r : runs) {
    std::vector<std::string> notes;
    if (r.json.has("model_notes"))
      for (const auto& [k, v] : r.json.object.at("model_notes").object)
        notes.push_back(k + ": " + v.string);
    std::string joined;
    for (const std::string& n : notes)
      joined += (joined.empty() ? "" : "; ") + n;
    md << "| " << r.name << " | " << r.json.at("model", r.source).string << " | " << joined
       << " |\n";
  }
  md << "\n";
}

// The L/K/R accuracy of the models that predict modes, beside each class's
// share (always answering K scores the share of K).
void write_intention(const std::vector<RunMetrics>& runs, std::ostream& md, std::ostream& csv) {
  if (std::none_of(runs.begin(), runs.end(),
                   [](const RunMetrics& r) { return r.json.has("intention"); }))
    return;
  std::vector<std::pair<std::string, std::vector<std::string>>> rows = {{"accuracy", {"accuracy"}}};
  for (const char* m : {"L", "K", "R"})
    rows.push_back({fmt::format("share of {}", m), {"share", m}});
  for (const char* m : {"L", "K", "R"})
    rows.push_back({fmt::format("recall of {}", m), {"recall", m}});
  md << "\n\n## Intention: the target's most probable lateral mode (L/K/R) against its "
        "label\n\nAlways answering K would score the share of K.\n\n";
  std::string head = "| |", rule = "|---|";
  for (const RunMetrics& r : runs)
    head += " " + r.name + " |", rule += "---|";
  md << head << "\n" << rule << "\n";
  for (const auto& [label, path] : rows) {
    std::vector<std::string> key = path;
    key.insert(key.begin(), "intention");
    md << "| " << label << " |";
    csv << "intention_" << join_key(path) << ",,";
    for (const RunMetrics& r : runs) {
      md << " " << cell(lookup(r, key)) << " |";
      csv << "," << cell(lookup(r, key), "{:.6g}");
    }
    md << "\n";
    csv << "\n";
  }
}

}  // namespace

void write_manifest(const fs::path& dir, const Manifest& m) {
  JsonWriter w;
  w.begin_object().key("experiment").value(m.experiment).key("profile").value(m.profile);
  w.key("seed").value(static_cast<int64_t>(m.seed)).key("dataset").value(m.dataset);
  w.key("frame_rate").value(m.frame_rate).key("runs").begin_array();
  for (const std::string& r : m.runs)
    w.value(r);
  w.end_array().end_object();
  write_file_atomic(dir / "manifest.json", w.str() + "\n");
}

Manifest read_manifest(const fs::path& dir) {
  const fs::path file = dir / "manifest.json";
  if (!fs::exists(file)) throw Error(file.string() + ": not found (is this a zoo run folder?)");
  const std::string source = file.string();
  JsonValue v = parse_json(slurp(file), source);
  Manifest m;
  m.experiment = v.at("experiment", source).string;
  m.profile = v.at("profile", source).string;
  m.seed = static_cast<uint64_t>(v.at("seed", source).as_number(source));
  m.dataset = v.at("dataset", source).string;
  m.frame_rate = v.at("frame_rate", source).as_number(source);
  for (const JsonValue& r : v.at("runs", source).array)
    m.runs.push_back(r.string);
  return m;
}

std::string write_report(const fs::path& dir) {
  Manifest m = read_manifest(dir);
  std::vector<RunMetrics> runs;
  for (const std::string& name : m.runs) {
    fs::path file = dir / name / "metrics.json";
    runs.push_back({name, parse_json(slurp(file), file.string()), file.string()});
  }
  const RunMetrics& first = runs.front();
  std::ostringstream md, csv;
  md << fmt::format("# {}\n\n", m.experiment);
  md << fmt::format(
      "Dataset `{}`, split `{}` ({} windows), seed {}, profile `{}`. RMSE at horizon h is the root "
      "of the mean squared displacement of the target at frame h (not an average up to h), in "
      "metres; ADE/FDE in metres; miss rate: final displacement above {} m.\n\n",
      m.dataset, first.json.at("split", first.source).string,
      cell(lookup(first, {"windows"}), "{:.0f}"), m.seed, m.profile.empty() ? "none" : m.profile,
      cell(lookup(first, {"miss_threshold"}), "{:g}"));
  write_run_notes(runs, md);
  csv << "metric,protocol,horizon";
  for (const RunMetrics& r : runs)
    csv << "," << r.name;
  csv << "\n";

  for (const Section& s : kSections) {
    std::vector<std::string> horizons = horizons_of(runs, s.group);
    if (horizons.empty()) continue;
    auto key = [&s](std::vector<std::string> rest) {
      if (!s.group.empty()) rest.insert(rest.begin(), s.group);
      return rest;
    };
    md << "## " << s.title << "\n\n" << table_header(runs);
    for (const std::string& h : horizons) {
      md << fmt::format("| {:.1f} s ({}) |", std::stoi(h) / m.frame_rate, h);
      for (const RunMetrics& r : runs)
        md << " " << cell(lookup(r, key({"rmse", h}))) << " |";
      md << "\n";
    }
    for (const auto& [label, name] : std::vector<std::pair<std::string, std::string>>{
             {"ADE", "ade"}, {"FDE", "fde"}, {"miss rate", "miss_rate"}}) {
      md << "| " << label << " |";
      for (const RunMetrics& r : runs)
        md << " " << cell(lookup(r, key({name}))) << " |";
      md << "\n";
    }
    md << "\n";
    for (const char* metric : {"rmse", "rmse_lat", "rmse_lon"}) {
      for (const std::string& h : horizons) {
        csv << metric << "," << s.protocol << "," << h;
        for (const RunMetrics& r : runs)
          csv << "," << cell(lookup(r, key({metric, h})), "{:.6g}");
        csv << "\n";
      }
    }
    for (const char* metric : {"ade", "fde", "miss_rate"}) {
      csv << metric << "," << s.protocol << ",";
      for (const RunMetrics& r : runs)
        csv << "," << cell(lookup(r, key({metric})), "{:.6g}");
      csv << "\n";
    }
  }
  std::vector<std::string> lat = horizons_of(runs, "");
  md << "## Lateral / longitudinal RMSE (m), point prediction\n\n" << table_header(runs);
  for (const std::string& h : lat) {
    md << fmt::format("| {:.1f} s ({}) |", std::stoi(h) / m.frame_rate, h);
    for (const RunMetrics& r : runs) {
      md << " " << cell(lookup(r, {"rmse_lat", h})) << " / " << cell(lookup(r, {"rmse_lon", h}))
         << " |";
    }
    md << "\n";
  }
  write_intention(runs, md, csv);
  write_file_atomic(dir / "results.csv", csv.str());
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
  return out.str();
}

}  // namespace zoo::cli
