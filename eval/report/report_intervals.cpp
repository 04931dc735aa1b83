#include "report_intervals.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include <zoo/error.h>
#include <zoo/runtime.h>
#include <zoo/text.h>

#include "bootstrap.h"

namespace zoo::cli {
namespace fs = std::filesystem;

namespace {

// The protocols a pair can be compared under, with the metrics.json group
// that says each run has it and its K.
struct Compared {
  const char* protocol;
  const char* group;  // "" = point
};
constexpr Compared kCompared[] = {{"point", ""}, {"best-of-K", "best_of_k"}};

// Both runs have the protocol, with the same K.
bool comparable(const Column& a, const Column& b, const Compared& c) {
  if (c.group[0] == '\0') return true;
  const auto ka = lookup(a.first(), {c.group, "k"}), kb = lookup(b.first(), {c.group, "k"});
  return ka && kb && *ka == *kb;
}

std::string signed_metres(double v) {
  return std::isnan(v) ? "n/a" : fmt::format("{:+.3f}", v);
}

std::string interval_cell(const PairedDifference& d) {
  const std::string text = fmt::format("{} [{}, {}]", signed_metres(d.difference),
                                       signed_metres(d.low), signed_metres(d.high));
  return d.excludes_zero() ? "**" + text + "**" : text;
}

// Both runs scored the same set of windows (e.g. not two [eval] max_windows).
bool same_windows(const WindowErrorTable& a, const WindowErrorTable& b) {
  if (a.windows.size() != b.windows.size()) return false;
  std::vector<int64_t> x = a.windows, y = b.windows;
  std::sort(x.begin(), x.end()), std::sort(y.begin(), y.end());
  return x == y;
}

class Pairs {
 public:
  Pairs(const fs::path& dir, const std::vector<Column>& columns, const Comparisons& c)
      : columns_(columns), options_{c.resamples, c.seed, 0.95} {
    for (const Column& col : columns) {
      const fs::path file = dir / col.first().name / "window_errors.csv";
      if (std::error_code ec; fs::exists(file, ec))
        tables_.emplace(col.name, read_window_errors(file));
    }
  }
  bool has(const std::string& column) const { return tables_.count(column) > 0; }
  const Column* column(const std::string& name) const {
    for (const Column& c : columns_)
      if (c.name == name) return &c;
    return nullptr;
  }
  // a - b under `c`; nullopt when either lacks window errors or the protocol.
  std::optional<std::vector<PairedDifference>> get(const std::string& a, const std::string& b,
                                                   const Compared& c) {
    const Column *ca = column(a), *cb = column(b);
    if (!ca || !cb || !has(a) || !has(b) || !comparable(*ca, *cb, c)) return std::nullopt;
    const auto key = std::make_tuple(a, b, std::string(c.protocol));
    if (auto found = cache_.find(key); found != cache_.end()) return found->second;
    const WindowErrorTable &ta = tables_.at(a), &tb = tables_.at(b);
    if (!ta.squared.count(c.protocol) || !tb.squared.count(c.protocol)) return std::nullopt;
    if (!same_windows(ta, tb)) return std::nullopt;  // not a paired comparison
    return cache_[key] = paired_bootstrap(ta, tb, c.protocol, options_);
  }
  const BootstrapOptions& options() const { return options_; }

 private:
  const std::vector<Column>& columns_;
  BootstrapOptions options_;
  std::map<std::string, WindowErrorTable> tables_;
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<PairedDifference>> cache_;
};

// intervals.csv: every pair of columns (in column order) under each protocol both have.
std::string every_pair_csv(const std::vector<Column>& columns, Pairs& pairs) {
  std::string csv = "a,b,protocol,horizon,windows,difference,low,high,excludes_zero\n";
  for (std::size_t i = 0; i < columns.size(); ++i)
    for (std::size_t j = i + 1; j < columns.size(); ++j)
      for (const Compared& c : kCompared)
        if (auto d = pairs.get(columns[i].name, columns[j].name, c))
          for (const PairedDifference& x : *d)
            csv += fmt::format("{},{},{},{},{},{:.6f},{:.6f},{:.6f},{}\n", columns[i].name,
                               columns[j].name, c.protocol, x.horizon, x.windows, x.difference,
                               x.low, x.high, x.excludes_zero() ? 1 : 0);
  return csv;
}

}  // namespace

std::string best_baseline(const std::vector<Column>& columns,
                          const std::vector<std::string>& baselines) {
  std::string best;
  double lowest = INFINITY;
  for (const Column& c : columns) {
    if (std::find(baselines.begin(), baselines.end(), c.name) == baselines.end()) continue;
    const std::vector<std::string> horizons = horizons_of({c}, "");
    if (horizons.empty()) continue;
    const auto v = lookup(c.first(), {"rmse", horizons.back()});
    if (v && *v < lowest) lowest = *v, best = c.name;
  }
  return best;
}

std::string intervals_markdown(const fs::path& dir, const Manifest& m,
                               const std::vector<Column>& columns) {
  Pairs pairs(dir, columns, m.comparisons);
  write_file_atomic(dir / "intervals.csv", every_pair_csv(columns, pairs));
  // The table's rows: (a, b, why), under each protocol.
  std::vector<std::tuple<std::string, std::string, std::string>> rows;
  const std::string best = best_baseline(columns, m.comparisons.baselines);
  if (!best.empty())
    for (const Column& c : columns)
      if (std::find(m.comparisons.baselines.begin(), m.comparisons.baselines.end(), c.name) ==
          m.comparisons.baselines.end())
        rows.emplace_back(c.name, best, "the best baseline");
  for (const auto& [a, b] : m.comparisons.pairs)
    rows.emplace_back(a, b, "");
  if (rows.empty()) return "";
  std::ostringstream md;
  md << "\n\n## Intervals: paired differences of RMSE (m)\n\n"
     << fmt::format(
            "Each cell is RMSE(first) − RMSE(second) on the same test windows, with its 95 % "
            "interval from a paired bootstrap ({} resamples of the windows, seed {}); **bold**: "
            "the interval excludes 0, so the difference is unlikely to be chance in the choice "
            "of windows. A negative difference means the first run is better.{}{} Every pair of "
            "runs is in intervals.csv.\n",
            m.comparisons.resamples, m.comparisons.seed,
            best.empty() ? ""
                         : fmt::format(" The best baseline is `{}` (the lowest point RMSE at "
                                       "the last horizon among {}).",
                                       best, join(m.comparisons.baselines, ", ")),
            m.seeds.size() > 1 ? " Each column is represented by its first seed's run." : "");
  std::vector<bool> shown(rows.size(), false);
  for (const Compared& c : kCompared) {
    std::vector<std::string> lines;
    std::vector<int> horizons;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto& [a, b, why] = rows[r];
      if (why == "the best baseline" && c.group[0] != '\0') continue;  // other K: not comparable
      auto d = pairs.get(a, b, c);
      if (!d) continue;
      shown[r] = true;
      if (horizons.empty())
        for (const PairedDifference& x : *d)
          horizons.push_back(x.horizon);
      std::string line = fmt::format("| {} − {}{} |", a, b, why.empty() ? "" : " (" + why + ")");
      for (const PairedDifference& x : *d)
        line += " " + interval_cell(x) + " |";
      lines.push_back(line);
    }
    if (lines.empty()) continue;
    md << "\n### " << (c.group[0] == '\0' ? "Point prediction" : "Best of K") << "\n\n| pair |";
    std::string rule = "|---|";
    for (int h : horizons)
      md << fmt::format(" {:.1f} s |", h / m.frame_rate), rule += "---|";
    md << "\n" << rule << "\n";
    for (const std::string& l : lines)
      md << l << "\n";
  }
  std::vector<std::string> unpaired;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (!shown[r]) unpaired.push_back(std::get<0>(rows[r]) + " − " + std::get<1>(rows[r]));
  if (!unpaired.empty())
    md << "\nNot compared (scored on other windows, or without window errors): "
       << join(unpaired, ", ") << ".\n";
  const std::size_t missing = std::count_if(columns.begin(), columns.end(),
                                            [&](const Column& c) { return !pairs.has(c.name); });
  if (missing > 0)
    md << fmt::format(
        "\n{} of the runs have no window_errors.csv (scored before zoo kept them): run the "
        "experiment again to compare them.\n",
        missing);
  return md.str();
}

namespace {

// The pairs of the average table: each column against each baseline, then
// the listed pairs.
std::vector<std::pair<std::string, std::string>> named_pairs(const std::vector<Column>& columns,
                                                             const Comparisons& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& b : c.baselines)
    for (const Column& col : columns)
      if (std::find(c.baselines.begin(), c.baselines.end(), col.name) == c.baselines.end())
        out.emplace_back(col.name, b);
  for (const auto& p : c.pairs)
    out.push_back(p);
  return out;
}

std::string mean_cell(const MeanDifference& d) {
  const std::string text = fmt::format("{} [{}, {}]", signed_metres(d.difference),
                                       signed_metres(d.low), signed_metres(d.high));
  return d.excludes_zero() ? "**" + text + "**" : text;
}

}  // namespace

std::string average_intervals_markdown(const std::vector<fs::path>& dirs,
                                       const std::vector<std::vector<Column>>& columns,
                                       const Comparisons& comparisons) {
  if (dirs.empty()) return "";
  const BootstrapOptions options{comparisons.resamples, comparisons.seed, 0.95};
  std::map<std::pair<std::size_t, std::string>, WindowErrorTable> tables;  // (dataset, column)
  auto table = [&](std::size_t d, const std::string& name) -> const WindowErrorTable* {
    const auto key = std::make_pair(d, name);
    if (auto found = tables.find(key); found != tables.end()) return &found->second;
    for (const Column& c : columns[d]) {
      if (c.name != name) continue;
      const fs::path file = dirs[d] / c.first().name / "window_errors.csv";
      if (std::error_code ec; !fs::exists(file, ec)) return nullptr;
      return &tables.emplace(key, read_window_errors(file)).first->second;
    }
    return nullptr;
  };
  std::ostringstream rows;
  for (const Compared& c : kCompared) {
    for (const auto& [a, b] : named_pairs(columns.front(), comparisons)) {
      std::vector<std::pair<const WindowErrorTable*, const WindowErrorTable*>> pairs;
      bool all = true;
      for (std::size_t d = 0; d < dirs.size() && all; ++d) {
        const Column *ca = nullptr, *cb = nullptr;
        for (const Column& col : columns[d]) {
          if (col.name == a) ca = &col;
          if (col.name == b) cb = &col;
        }
        const WindowErrorTable *ta = table(d, a), *tb = table(d, b);
        all = ca && cb && ta && tb && comparable(*ca, *cb, c) && ta->ade.count(c.protocol) &&
              tb->ade.count(c.protocol) && same_windows(*ta, *tb);
        if (all) pairs.emplace_back(ta, tb);
      }
      if (!all) continue;
      const MeanDifference ade = paired_bootstrap_mean(pairs, c.protocol, "ade", options);
      const MeanDifference fde = paired_bootstrap_mean(pairs, c.protocol, "fde", options);
      rows << fmt::format("| {} − {} | {} | {} | {} | {} |\n", a, b,
                          c.group[0] == '\0' ? "point" : "best of K", ade.windows, mean_cell(ade),
                          mean_cell(fde));
    }
  }
  if (rows.str().empty()) return "";
  return fmt::format(
      "## Intervals: ADE / FDE differences on average over the datasets (m)\n\n"
      "Each cell is the mean over the {} datasets of ADE(first) − ADE(second) (FDE alike) on "
      "each dataset's test windows, with its 95 % interval from a paired bootstrap that "
      "resamples every dataset's windows ({} resamples, seed {}); **bold**: the interval "
      "excludes 0. Negative: the first run is better. Best of K is the per-agent minimum. Each "
      "dataset's report has the RMSE intervals at every horizon.\n\n| pair | protocol | "
      "windows | ADE | FDE |\n|---|---|---|---|---|\n{}\n",
      dirs.size(), comparisons.resamples, comparisons.seed, rows.str());
}

}  // namespace zoo::cli
