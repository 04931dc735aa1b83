#include "bootstrap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <unordered_map>

#include <zoo/error.h>

namespace zoo::cli {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');)
    out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A whole-cell number, or nullopt.
template <typename T>
bool parse_number(const std::string& cell, T& out) {
  std::size_t used = 0;
  try {
    if constexpr (std::is_same_v<T, double>) {
      out = std::stod(cell, &used);
    } else {
      out = static_cast<T>(std::stoll(cell, &used));
    }
  } catch (const std::exception&) {
    return false;
  }
  return used == cell.size();
}

// The q-quantile of sorted values, linearly interpolated; NaN when empty.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

WindowErrorTable read_window_errors(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open (no window errors for this run)");
  WindowErrorTable t;
  std::string line;
  int64_t number = 0;
  auto fail = [&](const std::string& what) {
    throw Error(fmt::format("{}:{}: {}", file.string(), number, what));
  };
  std::map<std::string, int64_t> rows;  // per protocol
  std::size_t columns = 0, displacements = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split_commas(line);
    if (t.horizons.empty()) {
      if (cells.size() < 3 || cells[0] != "window" || cells[1] != "protocol")
        fail("expected the header window,protocol,<horizon frames>");
      columns = cells.size();
      // Files from this version end with ade,fde; older ones with the horizons.
      if (cells.size() >= 5 && cells[cells.size() - 2] == "ade" && cells.back() == "fde")
        displacements = 2;
      for (std::size_t i = 2; i + displacements < cells.size(); ++i) {
        int h = 0;
        if (!parse_number(cells[i], h) || h < 1)
          fail(fmt::format("expected a horizon frame >= 1, got '{}'", cells[i]));
        t.horizons.push_back(h);
      }
      continue;
    }
    if (cells.size() != columns)
      fail(fmt::format("expected {} cells, got {}", columns, cells.size()));
    int64_t id = 0;
    if (!parse_number(cells[0], id) || id < 0)
      fail(fmt::format("expected a window id >= 0, got '{}'", cells[0]));
    const std::string& protocol = cells[1];
    const int64_t row = rows[protocol]++;
    if (protocol == "point") {
      t.windows.push_back(id);
    } else if (row >= static_cast<int64_t>(t.windows.size()) ||
               t.windows[static_cast<std::size_t>(row)] != id) {
      fail(row < static_cast<int64_t>(t.windows.size())
               ? fmt::format("protocol {}: window {} is not the point rows' window {}", protocol,
                             id, t.windows[static_cast<std::size_t>(row)])
               : fmt::format("protocol {}: more rows than the point protocol has", protocol));
    }
    for (std::size_t i = 2; i < cells.size(); ++i) {
      double v = std::nan("");
      if (!cells[i].empty() && (!parse_number(cells[i], v) || !(v >= 0) || !std::isfinite(v)))
        fail(fmt::format("expected an error >= 0 or an empty cell, got '{}'", cells[i]));
      const std::size_t from_end = cells.size() - i;  // 2: ade, 1: fde
      if (from_end > displacements)
        t.squared[protocol].push_back(v);
      else
        (from_end == 2 ? t.ade : t.fde)[protocol].push_back(v);
    }
  }
  if (t.horizons.empty()) throw Error(file.string() + ": no header (an empty file?)");
  for (const auto& [protocol, n] : rows)
    if (n != static_cast<int64_t>(t.windows.size()))
      throw Error(fmt::format("{}: protocol {} has {} rows, point has {}", file.string(), protocol,
                              n, t.windows.size()));
  return t;
}

MeanDifference paired_bootstrap_mean(
    const std::vector<std::pair<const WindowErrorTable*, const WindowErrorTable*>>& pairs,
    const std::string& protocol, const std::string& quantity, const BootstrapOptions& options) {
  if (pairs.empty()) throw Error("paired bootstrap: no datasets");
  // Per dataset, the paired differences a - b of the windows both observe.
  std::vector<std::vector<double>> diffs;
  MeanDifference out;
  for (const auto& [a, b] : pairs) {
    const auto& ta = quantity == "ade" ? a->ade : a->fde;
    const auto& tb = quantity == "ade" ? b->ade : b->fde;
    auto ia = ta.find(protocol), ib = tb.find(protocol);
    if (ia == ta.end() || ib == tb.end())
      throw Error(fmt::format("paired bootstrap: {} under {} is missing from one of the runs",
                              quantity, protocol));
    if (a->windows.size() != b->windows.size())
      throw Error(fmt::format("paired bootstrap: the runs were scored on {} and {} windows",
                              a->windows.size(), b->windows.size()));
    std::unordered_map<int64_t, std::size_t> row_of_b;
    for (std::size_t i = 0; i < b->windows.size(); ++i)
      row_of_b[b->windows[i]] = i;
    std::vector<double> d;
    for (std::size_t w = 0; w < a->windows.size(); ++w) {
      auto found = row_of_b.find(a->windows[w]);
      if (found == row_of_b.end())
        throw Error(
            fmt::format("paired bootstrap: window {} is scored by one run only", a->windows[w]));
      const double va = ia->second[w], vb = ib->second[found->second];
      if (!std::isnan(va) && !std::isnan(vb)) d.push_back(va - vb);
    }
    if (d.empty()) throw Error("paired bootstrap: a dataset where no window is observed by both");
    out.windows += static_cast<int64_t>(d.size());
    diffs.push_back(std::move(d));
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v)
      s += x;
    return s / static_cast<double>(v.size());
  };
  for (const auto& d : diffs)
    out.difference += mean(d) / static_cast<double>(diffs.size());
  std::mt19937_64 rng(options.seed);
  std::vector<double> draws;
  for (int64_t r = 0; r < options.resamples; ++r) {
    double average = 0;
    for (const auto& d : diffs) {
      double s = 0;
      for (std::size_t i = 0; i < d.size(); ++i)
        s += d[uniform_below(rng(), d.size())];
      average += s / static_cast<double>(d.size()) / static_cast<double>(diffs.size());
    }
    draws.push_back(average);
  }
  std::sort(draws.begin(), draws.end());
  const double tail = (1 - options.level) / 2;
  out.low = quantile(draws, tail), out.high = quantile(draws, 1 - tail);
  return out;
}

uint64_t uniform_below(uint64_t draw, uint64_t n) {
  return static_cast<uint64_t>((static_cast<unsigned __int128>(draw) * n) >> 64);
}

std::vector<PairedDifference> paired_bootstrap(const WindowErrorTable& a, const WindowErrorTable& b,
                                               const std::string& protocol,
                                               const BootstrapOptions& options) {
  auto ia = a.squared.find(protocol), ib = b.squared.find(protocol);
  if (ia == a.squared.end() || ib == b.squared.end())
    throw Error(
        fmt::format("paired bootstrap: protocol {} is missing from one of the runs", protocol));
  if (a.windows.size() != b.windows.size())
    throw Error(fmt::format("paired bootstrap: the runs were scored on {} and {} windows",
                            a.windows.size(), b.windows.size()));
  std::unordered_map<int64_t, std::size_t> row_of_b;
  for (std::size_t i = 0; i < b.windows.size(); ++i)
    row_of_b[b.windows[i]] = i;
  const std::size_t W = a.windows.size(), Ha = a.horizons.size(), Hb = b.horizons.size();
  // Per horizon j common to both: the windows' pairs (a^2, b^2), NaN where either is unobserved.
  std::vector<std::pair<int, std::pair<std::size_t, std::size_t>>> common;  // (h, (ja, jb))
  for (std::size_t ja = 0; ja < Ha; ++ja)
    for (std::size_t jb = 0; jb < Hb; ++jb)
      if (a.horizons[ja] == b.horizons[jb]) common.push_back({a.horizons[ja], {ja, jb}});
  if (common.empty()) throw Error("paired bootstrap: the runs share no horizon");
  const std::size_t H = common.size();
  std::vector<double> xa(W * H), xb(W * H);
  for (std::size_t w = 0; w < W; ++w) {
    auto found = row_of_b.find(a.windows[w]);
    if (found == row_of_b.end())
      throw Error(
          fmt::format("paired bootstrap: window {} is scored by one run only", a.windows[w]));
    for (std::size_t j = 0; j < H; ++j) {
      const double va = ia->second[w * Ha + common[j].second.first];
      const double vb = ib->second[found->second * Hb + common[j].second.second];
      const bool both = !std::isnan(va) && !std::isnan(vb);
      xa[w * H + j] = both ? va : std::nan(""), xb[w * H + j] = both ? vb : std::nan("");
    }
  }
  // The difference of the root mean squares over a multiset of windows.
  auto differences = [&](const std::vector<uint32_t>& counts, std::vector<double>& out,
                         std::vector<int64_t>* observed) {
    std::vector<double> sa(H, 0), sb(H, 0), n(H, 0);
    for (std::size_t w = 0; w < W; ++w) {
      if (counts[w] == 0) continue;
      for (std::size_t j = 0; j < H; ++j) {
        const double va = xa[w * H + j];
        if (std::isnan(va)) continue;
        sa[j] += counts[w] * va, sb[j] += counts[w] * xb[w * H + j], n[j] += counts[w];
      }
    }
    for (std::size_t j = 0; j < H; ++j) {
      out[j] = n[j] > 0 ? std::sqrt(sa[j] / n[j]) - std::sqrt(sb[j] / n[j]) : std::nan("");
      if (observed) (*observed)[j] = static_cast<int64_t>(n[j]);
    }
  };
  std::vector<PairedDifference> result(H);
  std::vector<double> point(H);
  std::vector<int64_t> observed(H);
  differences(std::vector<uint32_t>(W, 1), point, &observed);
  std::vector<std::vector<double>> draws(H);
  std::mt19937_64 rng(options.seed);
  std::vector<uint32_t> counts(W);
  std::vector<double> d(H);
  for (int64_t r = 0; r < options.resamples && W > 0; ++r) {
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t i = 0; i < W; ++i)
      ++counts[uniform_below(rng(), W)];
    differences(counts, d, nullptr);
    for (std::size_t j = 0; j < H; ++j)
      if (!std::isnan(d[j])) draws[j].push_back(d[j]);
  }
  const double tail = (1 - options.level) / 2;
  for (std::size_t j = 0; j < H; ++j) {
    std::sort(draws[j].begin(), draws[j].end());
    result[j] = {common[j].first, observed[j], point[j], quantile(draws[j], tail),
                 quantile(draws[j], 1 - tail)};
  }
  return result;
}

}  // namespace zoo::cli
