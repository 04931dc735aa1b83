#include "sweep.h"

#include <fmt/format.h>

#include <cctype>
#include <set>

#include <zoo/error.h>

namespace zoo::cli {

std::string value_label(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') {
      out += c;
    } else if (c == ',' || c == ' ') {
      if (!out.empty() && out.back() != '-' && c == ',') out += '-';
      if (c == ' ' && !out.empty() && out.back() != '-' && out.back() != '_') out += '_';
    }
  }
  // "2-_3" from ", " -> "2-3"; drop separators at the ends.
  std::string clean;
  for (char c : out) {
    if (c == '_' && !clean.empty() && clean.back() == '-') continue;
    clean += c;
  }
  while (!clean.empty() && (clean.back() == '-' || clean.back() == '_'))
    clean.pop_back();
  return clean;
}

namespace {

std::string last_part(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::vector<std::string> read_keys(const Config& sweep) {
  if (!sweep.has("keys") && !sweep.has("key"))
    sweep.fail("keys", "missing, expected the config keys the sweep sets");
  std::vector<std::string> keys = sweep.has("keys")
                                      ? sweep.get_string_list("keys")
                                      : std::vector<std::string>{sweep.get_string("key")};
  if (keys.empty()) sweep.fail("keys", "expected at least one config key");
  for (const std::string& k : keys) {
    if (k.empty())
      sweep.fail(sweep.has("keys") ? "keys" : "key", "expected config keys, got an empty string");
  }
  return keys;
}

// `model.dim = [64, 128]` under [sweep.grid] is the table model with the
// array dim: the dotted keys of every non-table value below `table`.
std::vector<std::string> leaf_keys(const Config& table, const std::string& prefix) {
  std::vector<std::string> out;
  for (const std::string& k : table.keys()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    bool is_table = true;
    try {
      (void)table.table(k);
    } catch (const Error&) {
      is_table = false;
    }
    if (!is_table) {
      out.push_back(key);
      continue;
    }
    for (const std::string& leaf : leaf_keys(table.table(k), ""))
      out.push_back(key + "." + leaf);
  }
  return out;
}

}  // namespace

Sweep read_sweep(const Config& sweep) {
  Sweep out;
  if (sweep.empty()) return out;
  out.run = sweep.get_string("run");
  if (out.run.empty()) sweep.fail("run", "expected the name of a listed run, got an empty string");
  std::set<std::string> labels;
  auto add = [&](SweepPoint p, const std::string& key) {
    if (!labels.insert(p.label).second)
      sweep.fail(key, fmt::format("two points are labelled '{}'", p.label));
    out.points.push_back(std::move(p));
  };

  if (sweep.has("grid")) {
    if (sweep.has("values") || sweep.has("keys") || sweep.has("key"))
      sweep.fail("grid", "expected either grid or keys + values, got both");
    Config grid = sweep.table("grid");
    std::vector<std::string> keys = leaf_keys(grid, "");
    if (keys.empty()) sweep.fail("grid", "expected at least one key = [values]");
    std::vector<std::vector<std::string>> values;
    for (const std::string& k : keys) {
      values.push_back(grid.get_value_texts(k));
      if (values.back().empty()) grid.fail(k, "expected at least one value");
    }
    // Every combination, the last key varying fastest.
    std::vector<std::size_t> at(keys.size(), 0);
    while (true) {
      SweepPoint p;
      for (std::size_t i = 0; i < keys.size(); ++i) {
        p.assignments.emplace_back(keys[i], values[i][at[i]]);
        p.label += (i ? "+" : "") + last_part(keys[i]) + "=" + value_label(values[i][at[i]]);
      }
      add(std::move(p), "grid");
      std::size_t i = keys.size();
      while (i > 0 && ++at[i - 1] == values[i - 1].size())
        at[--i] = 0;
      if (i == 0) break;
    }
    return out;
  }

  const std::vector<std::string> keys = read_keys(sweep);
  const std::vector<std::string> values = sweep.get_value_texts("values");
  if (values.empty()) sweep.fail("values", "expected at least one value");
  std::vector<std::string> given;
  if (sweep.has("labels")) {
    given = sweep.get_string_list("labels");
    if (given.size() != values.size())
      sweep.fail("labels", fmt::format("expected {} labels (one per value), got {}", values.size(),
                                       given.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    SweepPoint p;
    p.label = given.empty() ? last_part(keys.front()) + "=" + value_label(values[i]) : given[i];
    if (p.label.empty() || p.label.find('/') != std::string::npos)
      sweep.fail("labels",
                 fmt::format("expected a label usable in a folder name, got '{}'", p.label));
    for (const std::string& k : keys)
      p.assignments.emplace_back(k, values[i]);
    add(std::move(p), given.empty() ? "values" : "labels");
  }
  return out;
}

}  // namespace zoo::cli
