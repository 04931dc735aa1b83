#include "zoo/config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include <toml++/toml.h>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "zoo/error.h"
#include "zoo/text.h"

#include "config_state.h"

namespace zoo {
namespace fs = std::filesystem;

void Config::set(const std::string& key, const std::string& toml_value) {
  const std::string dotted = full(key);
  const std::string where = fmt::format("--set {}={}", dotted, toml_value);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + toml_value, std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    // A bare word (hypergraph, runs/x) is taken as a string: UTF-8 text on
    // one line that does not open a TOML string, array or table.
    const bool bare =
        !toml_value.empty() && std::string("\"'[{").find(toml_value[0]) == std::string::npos &&
        is_valid_utf8(toml_value) && std::none_of(toml_value.begin(), toml_value.end(), [](char c) {
          return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
        });
    if (!bare) throw Error(fmt::format("{}: expected a TOML value ({})", where, e.description()));
    parsed.insert_or_assign("value", toml_value);
  }
  std::vector<std::string> parts = split_key(dotted);
  if (parts.empty() || dotted.empty()) throw Error(where + ": expected a key");
  // Every part a TOML bare key (found by fuzzing: a key holding a newline
  // and stray bytes was written back quoted, as another key).
  for (const std::string& part : parts) {
    const bool bare = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!bare)
      throw Error(fmt::format("{}: expected a dotted key of letters, digits, '_' and '-'", where));
  }
  toml::table* table = &state_->root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = child_key(walked, parts[i]);
    toml::node* n = table->get(parts[i]);
    if (!n) n = &table->insert_or_assign(parts[i], toml::table{}).first->second;
    if (!n->is_table()) {
      throw Error(fmt::format("{}: '{}' is {}, not a table", where, walked, type_name(*n)));
    }
    table = n->as_table();
  }
  const toml::node& value = *parsed.get("value");
  table->insert_or_assign(parts.back(), value);
  state_->record(dotted, value, Origin{"--set", fs::current_path()});
}

void Config::set_assignment(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error(fmt::format("--set '{}': expected key=value", assignment));
  }
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void Config::apply_profile(const std::string& name) {
  const toml::table* profiles = state_->root.get_as<toml::table>("profile");
  const toml::table* profile = profiles ? profiles->get_as<toml::table>(name) : nullptr;
  if (!profile) {
    std::vector<std::string> known;
    if (profiles) {
      for (auto&& [k, v] : *profiles)
        known.emplace_back(k.str());
    }
    std::string hint = closest_match(name, known);
    throw Error(fmt::format("{}: profile '{}' not found ({}known: {})", state_->top.source, name,
                            hint.empty() ? "" : "did you mean '" + hint + "'? ",
                            known.empty() ? "none" : join(known, ", ")));
  }
  toml::table copy = *profile;
  // Each key keeps the origin it had inside [profile.NAME].
  std::map<std::string, Origin> origins;
  std::string from = "profile." + name;
  for (auto&& [k, o] : state_->origin) {
    if (is_within(k, from) && k != from) origins[k.substr(from.size() + 1)] = o;
  }
  state_->overlay(state_->root, copy, "", state_->origin_of(from));
  for (auto&& [k, o] : origins)
    state_->origin[k] = o;
}

void Config::merge(const std::string& key, const Config& source) {
  const toml::node* from = source.state_->find(source.prefix_);
  if (!from) return;
  if (!from->is_table()) source.fail("", "expected a table, got " + type_name(*from));
  const std::string dotted = full(key);
  toml::table* dst = &state_->root;
  if (!dotted.empty()) {
    std::string walked;
    for (const std::string& part : split_key(dotted)) {
      walked = child_key(walked, part);
      toml::node* n = dst->get(part);
      if (!n) n = &dst->insert_or_assign(part, toml::table{}).first->second;
      if (!n->is_table()) fail(key, "expected a table, got " + type_name(*n));
      dst = n->as_table();
    }
  }
  const toml::table copy = *from->as_table();
  state_->overlay(*dst, copy, dotted, source.state_->origin_of(source.prefix_));
  // Keys keep their own origin (and path-ness) from the source config.
  auto rebase = [&](const std::string& k) {
    std::string rel = source.prefix_.empty() ? k : k.substr(source.prefix_.size() + 1);
    return child_key(dotted, rel);
  };
  for (const auto& [k, o] : source.state_->origin) {
    if (is_within(k, source.prefix_) && k != source.prefix_) state_->origin[rebase(k)] = o;
  }
  for (const std::string& k : source.state_->path_keys) {
    if (is_within(k, source.prefix_) && k != source.prefix_) state_->path_keys.insert(rebase(k));
  }
}

std::vector<std::string> Config::unused_keys() const {
  std::vector<std::string> out;
  const State& s = *state_;
  auto used = [&s](const std::string& key) {
    for (std::string k = key;;) {
      if (s.used.count(k)) return true;
      auto dot = k.rfind('.');
      if (dot == std::string::npos) return false;
      k = k.substr(0, dot);
    }
  };
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (auto&& [k, v] : t) {
          std::string key = child_key(prefix, k.str());
          if (key == "profile" || used(key)) continue;
          const toml::table* sub = v.as_table();
          if (sub && !sub->empty()) {
            walk(*sub, key);
          } else if (!(sub && s.tables_seen.count(key))) {
            out.push_back(key);
          }
        }
      };
  if (const toml::node* n = s.find(prefix_); n && n->is_table()) walk(*n->as_table(), prefix_);
  return out;
}

void Config::check_unused() const {
  std::vector<std::string> unused = unused_keys();
  if (unused.empty()) return;
  const std::string& key = unused.front();
  std::vector<std::string> known;
  for (const std::string& k : state_->used) {
    if (prefix_.empty() || is_within(k, prefix_)) known.push_back(k);
  }
  std::string hint = closest_match(key, known);
  throw Error(fmt::format("{}: {}: unknown key{}", state_->origin_of(key).source, key,
                          hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
}

std::string Config::to_toml() const {
  const toml::node* n = state_->find(prefix_);
  toml::table out = n && n->is_table() ? *n->as_table() : toml::table{};
  if (prefix_.empty()) out.erase("profile");
  const std::set<std::string> path_keys = state_->path_keys;
  for (const std::string& key : path_keys) {
    if (!is_within(key, prefix_) || key == prefix_) continue;
    std::string rel = prefix_.empty() ? key : key.substr(prefix_.size() + 1);
    Config view(state_, prefix_);
    std::vector<std::string> parts = split_key(rel);
    toml::table* t = &out;
    for (std::size_t i = 0; t && i + 1 < parts.size(); ++i)
      t = t->get_as<toml::table>(parts[i]);
    if (!t) continue;
    if (t->get_as<std::string>(parts.back())) {
      t->insert_or_assign(parts.back(), view.get_path(rel).string());
    } else if (t->get_as<toml::array>(parts.back())) {
      toml::array resolved;
      for (const fs::path& p : view.get_path_list(rel))
        resolved.push_back(p.string());
      t->insert_or_assign(parts.back(), resolved);
    }
  }
  std::ostringstream os;
  os << toml::toml_formatter(out) << "\n";
  return os.str();
}

std::string Config::hash() const {
  return fnv1a_hex(to_toml());
}

}  // namespace zoo
