#include "report_columns.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <zoo/error.h>

namespace zoo::cli {
namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot read (is the run finished?)");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The value at key path `keys` ("best_of_k", "rmse", "10"), or nullopt.
std::optional<double> lookup(const RunMetrics& r, const std::vector<std::string>& keys) {
  const JsonValue* v = &r.json;
  for (const std::string& k : keys) {
    if (!v->has(k)) return std::nullopt;
    v = &v->object.at(k);
  }
  return v->as_number(r.source);
}

// Over a column's runs; nullopt unless every run has the value.
std::optional<Stat> lookup(const Column& c, const std::vector<std::string>& keys) {
  Stat s;
  std::vector<double> values;
  for (const RunMetrics& r : c.runs) {
    std::optional<double> v = lookup(r, keys);
    if (!v) return std::nullopt;
    values.push_back(*v);
  }
  s.n = values.size();
  for (double v : values)
    s.mean += v / static_cast<double>(s.n);
  if (s.n > 1) {
    for (double v : values)
      s.std += (v - s.mean) * (v - s.mean) / static_cast<double>(s.n - 1);
    s.std = std::sqrt(s.std);
  }
  return s;
}

std::string cell(std::optional<double> v, const char* format) {
  if (!v) return "";
  return std::isnan(*v) ? "n/a" : fmt::format(fmt::runtime(format), *v);
}

// "1.234" for one run, "1.234 ± 0.056" over seeds.
std::string cell(std::optional<Stat> s, const char* format) {
  if (!s) return "";
  std::string out = cell(std::optional<double>(s->mean), format);
  if (s->n > 1) out += " ± " + cell(std::optional<double>(s->std), format);
  return out;
}

// The csv cells of a column: the mean, and the std when it has several runs.
std::string csv_cells(const Column& c, const std::vector<std::string>& keys) {
  std::optional<Stat> s = lookup(c, keys);
  std::string out = "," + (s ? cell(std::optional<double>(s->mean), "{:.6g}") : "");
  if (c.runs.size() > 1) out += "," + (s ? cell(std::optional<double>(s->std), "{:.6g}") : "");
  return out;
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
std::vector<std::string> horizons_of(const std::vector<Column>& columns, const std::string& group) {
  for (const Column& c : columns) {
    const RunMetrics& r = c.first();
    const JsonValue* g =
        group.empty() ? &r.json : (r.json.has(group) ? &r.json.object.at(group) : nullptr);
    if (g && g->has("rmse")) return sorted_horizons(g->object.at("rmse"));
  }
  return {};
}

const std::vector<Section>& report_sections() {
  static const std::vector<Section> sections = {
      {"RMSE (m), point prediction", "", "point"},
      {"RMSE (m), best of K samples or modes", "best_of_k", "best-of-K"},
      {"RMSE (m), mean of K samples or modes", "mean_of_k", "mean-of-K"},
  };
  return sections;
}

std::vector<Column> read_columns(const fs::path& dir, const Manifest& m) {
  std::vector<Column> columns;
  for (const auto& [name, members] : m.columns) {
    Column c{name, {}};
    for (const std::string& run : members) {
      fs::path file = dir / run / "metrics.json";
      c.runs.push_back({run, parse_checksummed_json(slurp(file), file.string()), file.string()});
    }
    columns.push_back(std::move(c));
  }
  return columns;
}

}  // namespace zoo::cli
