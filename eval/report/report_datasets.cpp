// The report of an experiment on several datasets (experiment.datasets),
// laid out like the paper's tables: rows dataset x horizon, columns the
// runs. Each dataset's own folder keeps its full report and figures.
#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include <zoo/runtime.h>

#include "published_scenes.h"
#include "report_columns.h"
#include "report_intervals.h"
#include "run_timing.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

struct Part {
  std::string dataset, folder;
  Manifest manifest;
  std::vector<Column> columns;
  const Column* column(const std::string& name) const {
    for (const Column& c : columns)
      if (c.name == name) return &c;
    return nullptr;
  }
};

struct Table {
  std::string title, group, protocol, metric;
};

std::vector<Table> tables() {
  std::vector<Table> out;
  for (const Section& s : report_sections())
    out.push_back({s.title, s.group, s.protocol, "rmse"});
  out.push_back({"Lateral RMSE (m), point prediction", "", "point", "rmse_lat"});
  return out;
}

std::vector<std::string> key_of(const Table& t, const std::string& h) {
  std::vector<std::string> key{t.metric, h};
  if (!t.group.empty()) key.insert(key.begin(), t.group);
  return key;
}

// "ADE / FDE" of one run on one dataset under `protocol` ("" for the
// point prediction, "best_of_k"); nullopt where either is missing.
std::optional<std::pair<double, double>> ade_fde(const Column* c, const std::string& protocol) {
  if (!c) return std::nullopt;
  auto key = [&](const char* m) {
    return protocol.empty() ? std::vector<std::string>{m} : std::vector<std::string>{protocol, m};
  };
  std::optional<Stat> a = lookup(*c, key("ade")), f = lookup(*c, key("fde"));
  if (!a || !f) return std::nullopt;
  return std::pair{a->mean, f->mean};
}

std::string pair_text(std::optional<std::pair<double, double>> v, int decimals = 3) {
  return v ? fmt::format("{:.{}f} / {:.{}f}", v->first, decimals, v->second, decimals) : "";
}

// The pedestrian literature's table of one protocol: scenes as rows and an
// average row, our runs then the published rows of that protocol
// (experiment.published_scenes) as columns; cells "ADE / FDE" or "".
struct AdeFdeTable {
  std::string title;
  std::vector<std::string> header;  // the columns after "dataset"
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;  // the last: "average"
  std::string convention;                                              // ours, for best of K
  std::vector<std::string> footnotes;                                  // one per published row
};

// ADE / FDE per dataset and their mean over the datasets, for the point
// prediction ("") or best of K ("best_of_k"); the average only where a run
// has every dataset, a published row's printed average only where its file
// names exactly our datasets. nullopt when no run has the protocol.
std::optional<AdeFdeTable> ade_fde_table(const std::vector<Part>& parts,
                                         const std::vector<std::string>& names, const Manifest& top,
                                         const std::string& protocol) {
  bool any = false;
  for (const Part& p : parts)
    for (const std::string& n : names)
      any = any || ade_fde(p.column(n), protocol).has_value();
  if (!any) return std::nullopt;
  const bool point = protocol.empty();
  AdeFdeTable t;
  t.title = point ? "ADE / FDE (m), point prediction" : "minADE_K / minFDE_K (m), best of K";
  const std::vector<const PublishedSceneRow*> rows =
      published_rows(top.published_scenes, point ? "point" : "best-of-K");
  t.header = names;
  for (const PublishedSceneRow* r : rows)
    t.header.push_back(r->label + " (published" + (r->best_of == "scene" ? ", scene-joint" : "") +
                       ")");
  std::vector<double> sum_a(names.size()), sum_f(names.size());
  std::vector<std::size_t> count(names.size());
  for (const Part& p : parts) {
    std::vector<std::string> cells;
    for (std::size_t i = 0; i < names.size(); ++i) {
      auto v = ade_fde(p.column(names[i]), protocol);
      cells.push_back(pair_text(v));
      if (v) sum_a[i] += v->first, sum_f[i] += v->second, ++count[i];
    }
    for (const PublishedSceneRow* r : rows)
      cells.push_back(pair_text(published_at(file_of(top.published_scenes, *r), *r, p.dataset), 2));
    t.rows.emplace_back(p.dataset, std::move(cells));
  }
  std::vector<std::string> average;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double n = static_cast<double>(count[i]);
    average.push_back(count[i] == parts.size() ? pair_text(std::pair{sum_a[i] / n, sum_f[i] / n})
                                               : "");
  }
  for (const PublishedSceneRow* r : rows) {
    const PublishedScenes& f = file_of(top.published_scenes, *r);
    bool same = f.datasets.size() == parts.size();
    for (const Part& p : parts)
      same = same && std::find(f.datasets.begin(), f.datasets.end(), p.dataset) != f.datasets.end();
    average.push_back(same ? pair_text(std::pair{r->average_ade, r->average_fde}, 2) : "");
  }
  t.rows.emplace_back("average", std::move(average));
  if (!point)
    for (const Part& p : parts)
      for (const Column& c : p.columns)
        if (t.convention.empty()) t.convention = conventions_sentence(c.first().json);
  for (const PublishedSceneRow* r : rows)
    t.footnotes.push_back(r->label + ": " +
                          published_conventions(file_of(top.published_scenes, *r), *r));
  return t;
}

void write_markdown(const AdeFdeTable& t, std::ostringstream& md) {
  md << "## " << t.title << "\n\n| dataset |";
  for (const std::string& h : t.header)
    md << " " << h << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < t.header.size(); ++i)
    md << "---|";
  md << "\n";
  for (const auto& [name, cells] : t.rows) {
    md << "| " << name << " |";
    for (const std::string& c : cells)
      md << (c.empty() ? " |" : " " + c + " |");
    md << "\n";
  }
  if (!t.convention.empty()) md << "\nOurs:" << t.convention << "\n";
  if (!t.footnotes.empty()) {
    md << "\nPublished, as printed in their sources (configs/paper/README.md: the "
          "conventions, and why a row is comparable or not):\n\n";
    for (const std::string& f : t.footnotes)
      md << "- " << f << "\n";
  }
  md << "\n";
}

// The same table in LaTeX (booktabs), the published rows' conventions in
// the caption.
void write_latex(const AdeFdeTable& t, std::ostringstream& tex) {
  tex << "\\begin{table}[t]\n\\centering\n\\caption{" << latex_escape(t.title)
      << ", per dataset and on average." << latex_escape(t.convention);
  for (const std::string& f : t.footnotes)
    tex << " " << latex_escape(f) << ".";
  tex << "}\n\\begin{tabular}{l" << std::string(t.header.size(), 'r') << "}\n\\toprule\nDataset";
  for (const std::string& h : t.header)
    tex << " & " << latex_escape(h);
  tex << " \\\\\n\\midrule\n";
  for (const auto& [name, cells] : t.rows) {
    if (name == "average") tex << "\\midrule\n";
    tex << latex_escape(name);
    for (const std::string& c : cells)
      tex << " & " << (c.empty() ? "--" : c);
    tex << " \\\\\n";
  }
  tex << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
}

}  // namespace

std::string write_dataset_report(const fs::path& dir, const Manifest& top) {
  std::vector<Part> parts;
  std::vector<std::string> names;  // the columns, in order of first appearance
  for (const auto& [dataset, folder] : top.datasets) {
    Part p{dataset, folder, read_manifest(dir / folder), {}};
    p.columns = read_columns(dir / folder, p.manifest);
    for (const Column& c : p.columns)
      if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
    parts.push_back(std::move(p));
  }
  const bool with_std = top.seeds.size() > 1;
  std::ostringstream md, csv, tex;
  std::string seeds;
  for (uint64_t s : top.seeds)
    seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  md << fmt::format(
      "# {}\n\nThe experiment on {} datasets, profile `{}`, {} {}{}. Rows are "
      "dataset x horizon; each dataset's own report (with ADE/FDE, miss rate and "
      "the figures):\n\n",
      top.experiment, parts.size(), top.profile.empty() ? "none" : top.profile,
      top.seeds.size() > 1 ? "seeds" : "seed", seeds,
      with_std ? " (mean ± sample std over the seeds)" : "");
  for (const Part& p : parts) {
    const RunMetrics& first = p.columns.front().first();
    std::error_code ec;
    const bool curves = fs::exists(dir / p.folder / "learning-curves.svg", ec);
    md << fmt::format(
        "- [{}]({}/report.md): split {}, {} windows{}\n", p.dataset, p.folder,
        first.json.at("split", first.source).string, cell(lookup(first, {"windows"}), "{:.0f}"),
        curves ? fmt::format("; [learning curves]({}/learning-curves.svg)", p.folder) : "");
  }
  md << "\n";
  csv << "dataset,metric,protocol,horizon";
  for (const std::string& n : names)
    csv << "," << n << (with_std ? "," + n + " std" : "");
  csv << "\n";
  tex << "% " << latex_escape(top.experiment)
      << ": written by zoo report from the datasets' metrics.json.\n% Needs "
         "\\usepackage{booktabs}.\n\n";
  for (const std::string protocol : {"", "best_of_k"})
    if (const auto t = ade_fde_table(parts, names, top, protocol)) {
      write_markdown(*t, md);
      write_latex(*t, tex);
    }
  {
    std::vector<fs::path> dirs;
    std::vector<std::vector<Column>> columns;
    for (const Part& p : parts)
      dirs.push_back(dir / p.folder), columns.push_back(p.columns);
    md << average_intervals_markdown(dirs, columns, parts.front().manifest.comparisons);
  }
  md << timing_by_dataset_markdown(dir, parts.front().manifest.runs, top.datasets);
  for (const Table& t : tables()) {
    bool any = false;
    for (const Part& p : parts)
      any = any || !horizons_of(p.columns, t.group).empty();
    if (!any) continue;
    md << "## " << t.title << "\n\n| dataset | horizon |";
    std::string rule = "|---|---|";
    for (const std::string& n : names)
      md << " " << n << " |", rule += "---|";
    md << "\n" << rule << "\n";
    tex << "\\begin{table}[t]\n\\centering\n\\caption{" << latex_escape(t.title) << ", by dataset; "
        << (top.profile.empty() ? "no profile" : "profile " + latex_escape(top.profile)) << ", "
        << (top.seeds.size() > 1 ? "seeds " : "seed ") << seeds
        << (with_std ? ", mean $\\pm$ sample standard deviation" : "") << ".}\n";
    tex << "\\begin{tabular}{ll" << std::string(names.size(), 'r')
        << "}\n\\toprule\nDataset & Horizon";
    for (const std::string& n : names)
      tex << " & " << latex_escape(n);
    tex << " \\\\\n";
    for (const Part& p : parts) {
      tex << "\\midrule\n";
      bool first_row = true;
      for (const std::string& h : horizons_of(p.columns, t.group)) {
        const double seconds = std::stoi(h) / p.manifest.frame_rate;
        md << fmt::format("| {} | {:.1f} s ({}) |", p.dataset, seconds, h);
        csv << p.dataset << "," << t.metric << "," << t.protocol << "," << h;
        tex << (first_row ? latex_escape(p.dataset) : "") << fmt::format(" & {:g} s", seconds);
        first_row = false;
        for (const std::string& n : names) {
          const Column* c = p.column(n);
          std::optional<Stat> s = c ? lookup(*c, key_of(t, h)) : std::nullopt;
          md << " " << cell(s) << " |";
          csv << "," << (s ? cell(std::optional<double>(s->mean), "{:.6g}") : "")
              << (with_std ? "," + (s ? cell(std::optional<double>(s->std), "{:.6g}") : "") : "");
          tex << " & " << latex_cell(s);
        }
        md << "\n";
        csv << "\n";
        tex << " \\\\\n";
      }
    }
    md << "\n";
    tex << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  }
  write_file_atomic(dir / "results.csv", csv.str());
  write_file_atomic(dir / "tables.tex", tex.str());
  write_file_atomic(dir / "report.md", md.str());
  return md.str();
}

}  // namespace zoo::cli
