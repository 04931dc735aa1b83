#include "published.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <zoo/config.h>
#include <zoo/error.h>

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

// The report section of a protocol name ("point", "best-of-K").
const Section* section_of(const std::string& protocol) {
  for (const Section& s : report_sections())
    if (s.protocol == protocol) return &s;
  return nullptr;
}

// A published column beside one of ours, and our metric's key at each of
// the file's horizons ("" where we have no such horizon).
struct Pair {
  const PublishedColumn* published;
  const Column* ours;
};

std::vector<Pair> pairs(const Manifest& m, const std::vector<Column>& columns) {
  std::vector<Pair> out;  // in the report's column order
  for (const Column& c : columns)
    for (const PublishedColumn& p : m.published.columns)
      if (c.name == p.column) out.push_back({&p, &c});
  return out;
}

// "RMSE" or "lateral RMSE".
std::string metric_name(const std::string& metric) {
  return metric == "rmse_lat" ? "lateral RMSE" : "RMSE";
}

// Decimals to print published values with: 3 when the file has a value
// with a third decimal (the sensitivity tables), else 2.
int decimals(const Published& p) {
  for (const PublishedColumn& c : p.columns)
    for (double v : c.values)
      if (std::abs(v * 100 - std::round(v * 100)) > 1e-6) return 3;
  return 2;
}

// A column's name in a table header: with its protocol where it is not the file's.
std::string header_name(const Manifest& m, const Pair& p) {
  return p.published->protocol == m.published.protocol
             ? p.ours->name
             : fmt::format("{} ({})", p.ours->name, p.published->protocol);
}

// Our metric's key at each of the file's horizons under `protocol`.
std::vector<std::string> our_horizon_keys(const Manifest& m, const std::vector<Column>& columns,
                                          const std::string& protocol) {
  const Section* s = section_of(protocol);
  std::vector<std::string> ours = horizons_of(columns, s->group), keys;
  for (double seconds : m.published.horizons) {
    std::string key;
    for (const std::string& h : ours)
      if (std::abs(std::stoi(h) / m.frame_rate - seconds) < 1e-9) key = h;
    keys.push_back(key);
  }
  return keys;
}

std::optional<Stat> ours_at(const Manifest& m, const Pair& p, const std::vector<Column>& columns,
                            std::size_t i) {
  const std::string h = our_horizon_keys(m, columns, p.published->protocol)[i];
  if (h.empty()) return std::nullopt;
  const Section* s = section_of(p.published->protocol);
  const Column& c = *p.ours;
  std::vector<std::string> key{m.published.metric, h};
  if (!s->group.empty()) key.insert(key.begin(), s->group);
  return lookup(c, key);
}

std::string signed_cell(std::optional<Stat> ours, double published, int decimals) {
  if (!ours || std::isnan(ours->mean)) return "";
  return fmt::format("{:+.{}f}", ours->mean - published, decimals);
}

}  // namespace

std::string report_path(const fs::path& file) {
  std::error_code ec;
  const fs::path relative = fs::relative(file, ec);
  return !ec && !relative.empty() && *relative.begin() != ".." ? relative.string() : file.string();
}

Published read_published(const fs::path& file) {
  Config config = Config::load(file);
  Config t = config.table("published");
  if (t.empty()) config.fail("published", "expected a [published] table");
  Published p;
  p.file = report_path(file);
  p.dataset = t.get_string("dataset");
  p.metric = t.get_choice("metric", {"rmse", "rmse_lat"}, "rmse");
  p.protocol = t.get_choice("protocol", {"point", "best-of-K"}, "point");
  p.horizons = t.get_double_list("horizons");
  if (p.horizons.empty()) t.fail("horizons", "expected at least one horizon (seconds)");
  for (std::size_t i = 0; i < p.horizons.size(); ++i)
    if (!(p.horizons[i] > 0) || (i > 0 && p.horizons[i] <= p.horizons[i - 1]))
      t.fail("horizons", "expected increasing horizons > 0 (seconds)");
  Config columns = t.table("columns");
  if (columns.empty()) t.fail("columns", "expected a table per report column");
  for (const std::string& name : columns.keys()) {
    Config c = columns.table(name);
    PublishedColumn column{name, c.get_string("label"), c.get_string("source"),
                           c.get_double_list("values"), p.protocol};
    if (c.has("protocol"))
      column.protocol = c.get_choice("protocol", {"point", "best-of-K"}, "point");
    if (column.values.size() != p.horizons.size())
      c.fail("values", fmt::format("expected {} values (one per horizon), got {}",
                                   p.horizons.size(), column.values.size()));
    for (double v : column.values)
      if (!(v >= 0) || !std::isfinite(v))
        c.fail("values", fmt::format("expected finite values >= 0, got {}", v));
    p.columns.push_back(std::move(column));
  }
  config.check_unused();
  return p;
}

void write_published_json(JsonWriter& w, const Published& p) {
  w.begin_object().key("file").value(p.file).key("dataset").value(p.dataset);
  w.key("metric").value(p.metric).key("protocol").value(p.protocol).key("horizons").begin_array();
  for (double h : p.horizons)
    w.value(h);
  w.end_array().key("columns").begin_array();
  for (const PublishedColumn& c : p.columns) {
    w.begin_object().key("column").value(c.column).key("label").value(c.label);
    w.key("source").value(c.source).key("protocol").value(c.protocol).key("values").begin_array();
    for (double v : c.values)
      w.value(v);
    w.end_array().end_object();
  }
  w.end_array().end_object();
}

Published read_published_json(const JsonValue& v, const std::string& source) {
  Published p;
  p.file = v.at("file", source).string;
  p.dataset = v.at("dataset", source).string;
  p.metric = v.at("metric", source).string;
  p.protocol = v.at("protocol", source).string;
  if (!section_of(p.protocol)) throw Error(source + ": published.protocol: unknown " + p.protocol);
  for (const JsonValue& h : v.at("horizons", source).array)
    p.horizons.push_back(h.as_number(source));
  for (const JsonValue& c : v.at("columns", source).array) {
    PublishedColumn column{c.at("column", source).string,
                           c.at("label", source).string,
                           c.at("source", source).string,
                           {},
                           c.has("protocol") ? c.at("protocol", source).string : p.protocol};
    if (!section_of(column.protocol))
      throw Error(source + ": published.columns.protocol: unknown " + column.protocol);
    for (const JsonValue& x : c.at("values", source).array)
      column.values.push_back(x.as_number(source));
    p.columns.push_back(std::move(column));
  }
  return p;
}

std::string published_markdown(const Manifest& m, const std::vector<Column>& columns) {
  const std::vector<Pair> both = pairs(m, columns);
  if (both.empty()) return "";
  std::ostringstream md;
  md << fmt::format(
      "## Published figures beside ours\n\n{} (m), {} prediction (a column that names another "
      "protocol scores ours by it): zoo's value on `{}`, the published one on {} (from `{}`) "
      "and the difference, zoo minus published. The datasets differ unless those two names are "
      "the same data.\n\n",
      metric_name(m.published.metric), m.published.protocol, m.dataset, m.published.dataset,
      m.published.file);
  std::string head = "| horizon |", rule = "|---|";
  for (const Pair& p : both) {
    head += fmt::format(" {} | {} published | Δ |", header_name(m, p), p.published->label);
    rule += "---|---|---|";
  }
  md << head << "\n" << rule << "\n";
  for (std::size_t i = 0; i < m.published.horizons.size(); ++i) {
    md << fmt::format("| {:g} s |", m.published.horizons[i]);
    for (const Pair& p : both) {
      std::optional<Stat> ours = ours_at(m, p, columns, i);
      md << fmt::format(" {} | {:.{}f} | {} |", cell(ours), p.published->values[i],
                        decimals(m.published),
                        signed_cell(ours, p.published->values[i], decimals(m.published)));
    }
    md << "\n";
  }
  md << "\n";
  for (const Pair& p : both)
    md << fmt::format("- {}: {} ({})\n", p.ours->name, p.published->label, p.published->source);
  md << "\n";
  return md.str();
}

void published_csv(const Manifest& m, const std::vector<Column>& columns, std::ostream& csv) {
  const std::vector<Pair> both = pairs(m, columns);
  if (both.empty()) return;
  // Rows per protocol (the file's first), each with the columns scored by it.
  std::vector<std::string> protocols{m.published.protocol};
  for (const Pair& p : both)
    if (std::find(protocols.begin(), protocols.end(), p.published->protocol) == protocols.end())
      protocols.push_back(p.published->protocol);
  for (const bool difference : {false, true}) {
    for (const std::string& protocol : protocols) {
      const std::vector<std::string> keys = our_horizon_keys(m, columns, protocol);
      for (std::size_t i = 0; i < keys.size(); ++i) {
        csv << (difference ? "difference_" : "published_") << m.published.metric << "," << protocol
            << "," << (keys[i].empty() ? fmt::format("{:g}s", m.published.horizons[i]) : keys[i]);
        for (const Column& c : columns) {
          std::string value;
          for (const Pair& p : both) {
            if (p.ours != &c || p.published->protocol != protocol) continue;
            std::optional<Stat> ours = ours_at(m, p, columns, i);
            if (!difference)
              value = fmt::format("{:g}", p.published->values[i]);
            else if (ours && !std::isnan(ours->mean))
              value = fmt::format("{:.6g}", ours->mean - p.published->values[i]);
          }
          csv << "," << value << (c.runs.size() > 1 ? "," : "");
        }
        csv << "\n";
      }
    }
  }
}

std::string published_latex(const Manifest& m, const std::vector<Column>& columns,
                            const std::string& about) {
  const std::vector<Pair> both = pairs(m, columns);
  if (both.empty()) return "";
  const std::size_t n = both.size();
  std::ostringstream tex;
  tex << "\\begin{table}[t]\n\\centering\n\\caption{" << metric_name(m.published.metric) << " (m), "
      << m.published.protocol << " prediction: zoo beside the published figures ("
      << latex_escape(m.published.dataset) << "; sources in " << latex_escape(m.published.file)
      << "). " << about << "}\n";
  tex << "\\begin{tabular}{l" << std::string(n, 'r') << std::string(n, 'r') << "}\n\\toprule\n";
  tex << fmt::format(
      " & \\multicolumn{{{}}}{{c}}{{zoo}} & \\multicolumn{{{}}}{{c}}{{published}} \\\\\n", n, n);
  tex << fmt::format("\\cmidrule(lr){{2-{}}}\\cmidrule(lr){{{}-{}}}\nHorizon", n + 1, n + 2,
                     2 * n + 1);
  for (const Pair& p : both)
    tex << " & " << latex_escape(header_name(m, p));
  for (const Pair& p : both)
    tex << " & " << latex_escape(p.published->label);
  tex << " \\\\\n\\midrule\n";
  for (std::size_t i = 0; i < m.published.horizons.size(); ++i) {
    tex << fmt::format("{:g} s", m.published.horizons[i]);
    for (const Pair& p : both) {
      std::optional<Stat> ours = ours_at(m, p, columns, i);
      tex << " & " << (ours ? cell(std::optional<double>(ours->mean)) : "--");
    }
    for (const Pair& p : both)
      tex << fmt::format(" & {:.{}f}", p.published->values[i], decimals(m.published));
    tex << " \\\\\n";
  }
  tex << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  return tex.str();
}

}  // namespace zoo::cli
