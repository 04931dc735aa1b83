// tables.tex: the report's tables as LaTeX (booktabs), laid out like the
// paper's: rows are horizons, columns the runs; the caption says the
// protocol, dataset, split, seeds and profile.
#include <fmt/format.h>

#include <sstream>

#include "published.h"
#include "report_columns.h"

namespace zoo::cli {

namespace {

void table(std::ostream& tex, const std::string& caption, const std::vector<Column>& columns,
           const std::vector<std::string>& horizons, double frame_rate,
           const std::vector<std::string>& prefix, const std::string& metric) {
  tex << "\\begin{table}[t]\n\\centering\n\\caption{" << caption << "}\n";
  tex << "\\begin{tabular}{l" << std::string(columns.size(), 'r') << "}\n\\toprule\nHorizon";
  for (const Column& c : columns)
    tex << " & " << latex_escape(c.name);
  tex << " \\\\\n\\midrule\n";
  for (const std::string& h : horizons) {
    tex << fmt::format("{:g} s", std::stoi(h) / frame_rate);
    std::vector<std::string> key = prefix;
    key.push_back(metric);
    key.push_back(h);
    for (const Column& c : columns)
      tex << " & " << latex_cell(lookup(c, key));
    tex << " \\\\\n";
  }
  tex << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
}

}  // namespace

std::string latex_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '_':
      case '&':
      case '%':
      case '#':
      case '$':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A cell in LaTeX: "1.234" or "$1.234 \pm 0.056$".
std::string latex_cell(std::optional<Stat> s) {
  if (!s) return "--";
  if (s->n <= 1) return cell(std::optional<double>(s->mean));
  return fmt::format("${} \\pm {}$", cell(std::optional<double>(s->mean)),
                     cell(std::optional<double>(s->std)));
}

std::string latex_tables(const Manifest& m, const std::vector<Column>& columns) {
  const RunMetrics& first = columns.front().first();
  std::string seeds;
  for (uint64_t s : m.seeds)
    seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  const std::string about = fmt::format(
      "Dataset {}, split {} ({} windows), {} {}, profile {}. Per-frame RMSE at each horizon, in "
      "metres{}.",
      latex_escape(m.dataset), latex_escape(first.json.at("split", first.source).string),
      cell(lookup(first, {"windows"}), "{:.0f}"), m.seeds.size() > 1 ? "seeds" : "seed", seeds,
      m.profile.empty() ? "none" : latex_escape(m.profile),
      m.seeds.size() > 1 ? "; mean $\\pm$ sample standard deviation over the seeds" : "");
  std::ostringstream tex;
  tex << "% " << latex_escape(m.experiment)
      << ": written by zoo report from the runs' metrics.json.\n"
      << "% Needs \\usepackage{booktabs}.\n\n";
  for (const Section& s : report_sections()) {
    std::vector<std::string> horizons = horizons_of(columns, s.group);
    if (horizons.empty()) continue;
    std::vector<std::string> prefix;
    if (!s.group.empty()) prefix.push_back(s.group);
    table(tex, latex_escape(s.title) + ". " + about, columns, horizons, m.frame_rate, prefix,
          "rmse");
  }
  std::vector<std::string> horizons = horizons_of(columns, "");
  table(tex, "Lateral RMSE (m), point prediction. " + about, columns, horizons, m.frame_rate, {},
        "rmse_lat");
  tex << published_latex(m, columns, about);
  return tex.str();
}

}  // namespace zoo::cli
