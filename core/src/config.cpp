#include "zoo/config.h"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "zoo/error.h"
#include "zoo/text.h"

namespace zoo {
namespace fs = std::filesystem;

namespace {

// Where a key was set: the name used in messages and the folder that its
// relative paths resolve against.
struct Origin {
  std::string source;
  fs::path dir;
};

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

std::vector<std::string> split_key(const std::string& dotted) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(dotted);
  while (std::getline(in, part, '.'))
    parts.push_back(part);
  return parts;
}

std::string child_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

bool is_within(const std::string& key, const std::string& ancestor) {
  return ancestor.empty() || key == ancestor ||
         (key.size() > ancestor.size() && key.compare(0, ancestor.size(), ancestor) == 0 &&
          key[ancestor.size()] == '.');
}

toml::table parse_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}:{}: {}", source, e.source().begin.line, e.source().begin.column,
                            e.description()));
  }
}

}  // namespace

struct Config::State {
  toml::table root;
  std::map<std::string, Origin> origin;  // dotted key -> where it was set
  std::set<std::string> used;            // dotted keys read (a table: all of it)
  std::set<std::string> path_keys;       // dotted keys read with get_path
  std::set<std::string> tables_seen;     // tables opened with table(): known even when empty
  Origin top;

  const toml::node* find(const std::string& dotted) const {
    if (dotted.empty()) return &root;
    const toml::node* node = &root;
    for (const std::string& part : split_key(dotted)) {
      const toml::table* t = node->as_table();
      if (!t) return nullptr;
      node = t->get(part);
      if (!node) return nullptr;
    }
    return node;
  }

  const Origin& origin_of(const std::string& dotted) const {
    std::string key = dotted;
    while (!key.empty()) {
      auto it = origin.find(key);
      if (it != origin.end()) return it->second;
      auto dot = key.rfind('.');
      key = dot == std::string::npos ? "" : key.substr(0, dot);
    }
    return top;
  }

  void record(const std::string& key, const toml::node& node, const Origin& o) {
    for (auto it = origin.lower_bound(key); it != origin.end() && is_within(it->first, key);) {
      it = origin.erase(it);
    }
    origin[key] = o;
    if (const toml::table* t = node.as_table()) {
      for (auto&& [k, v] : *t)
        record(child_key(key, k.str()), v, o);
    }
  }

  // Deep-merges `src` into `dst`: tables merge, everything else replaces.
  void overlay(toml::table& dst, const toml::table& src, const std::string& prefix,
               const Origin& o) {
    for (auto&& [k, v] : src) {
      std::string key = child_key(prefix, k.str());
      toml::table* existing = dst.get_as<toml::table>(k);
      if (existing && v.is_table()) {
        overlay(*existing, *v.as_table(), key, o);
      } else {
        dst.insert_or_assign(k, v);
        record(key, v, o);
      }
    }
  }

  void load_file(const fs::path& file, std::vector<fs::path>& stack) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open config file", file.string()));
    std::stringstream text;
    text << in.rdbuf();
    toml::table table = parse_text(text.str(), file.string());
    Origin o{file.string(), fs::absolute(file).parent_path()};
    stack.push_back(fs::weakly_canonical(file));

    if (const toml::node* ext = table.get("extends")) {
      std::vector<std::string> bases;
      if (auto s = ext->value<std::string>()) {
        bases.push_back(*s);
      } else if (const toml::array* a = ext->as_array(); a && a->is_homogeneous<std::string>()) {
        for (auto&& b : *a)
          bases.push_back(*b.value<std::string>());
      } else {
        throw Error(
            fmt::format("{}: extends: expected a file name or an array of file names, got {}",
                        o.source, type_name(*ext)));
      }
      for (const std::string& b : bases) {
        fs::path base = fs::path(b).is_absolute() ? fs::path(b) : o.dir / b;
        if (!fs::exists(base)) {
          throw Error(fmt::format("{}: extends: cannot open '{}'", o.source, base.string()));
        }
        for (const fs::path& seen : stack) {
          if (seen == fs::weakly_canonical(base)) {
            throw Error(
                fmt::format("{}: extends: '{}' is already being loaded (a cycle)", o.source, b));
          }
        }
        load_file(base, stack);
      }
      table.erase("extends");
    }
    overlay(root, table, "", o);
    stack.pop_back();
  }
};

Config::Config() : state_(std::make_shared<State>()) {
  state_->top = {"<empty>", fs::current_path()};
}

Config::Config(std::shared_ptr<State> state, std::string prefix)
    : state_(std::move(state)), prefix_(std::move(prefix)) {}

Config Config::load(const fs::path& file) {
  Config c;
  c.state_->top = {file.string(), fs::absolute(file).parent_path()};
  std::vector<fs::path> stack;
  c.state_->load_file(file, stack);
  return c;
}

Config Config::parse(const std::string& text, const std::string& source, const fs::path& base_dir) {
  Config c;
  c.state_->top = {source, base_dir.empty() ? fs::current_path() : fs::absolute(base_dir)};
  c.state_->overlay(c.state_->root, parse_text(text, source), "", c.state_->top);
  return c;
}

std::string Config::full(const std::string& key) const {
  if (key.empty()) return prefix_;
  return child_key(prefix_, key);
}

Config Config::table(const std::string& key) const {
  const toml::node* n = state_->find(full(key));
  if (n && !n->is_table()) fail(key, "expected a table, got " + type_name(*n));
  state_->tables_seen.insert(full(key));
  return Config(state_, full(key));
}

bool Config::has(const std::string& key) const {
  return state_->find(full(key)) != nullptr;
}

bool Config::empty() const {
  const toml::node* n = state_->find(prefix_);
  return !n || (n->is_table() && n->as_table()->empty());
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  if (const toml::node* n = state_->find(prefix_); n && n->is_table()) {
    for (auto&& [k, v] : *n->as_table())
      out.emplace_back(k.str());
  }
  return out;
}

std::string Config::source_of(const std::string& key) const {
  return state_->origin_of(full(key)).source;
}

void Config::mark_used(const std::string& key) const {
  state_->used.insert(full(key));
}

void Config::fail(const std::string& key, const std::string& message) const {
  throw Error(fmt::format("{}: {}: {}", source_of(key), full(key), message));
}

namespace {

// Reads a scalar of type T, or fails with "expected WHAT, got ...".
template <class T>
std::optional<T> scalar(const toml::node& n) {
  if constexpr (std::is_same_v<T, double>) {
    if (n.is_integer()) return static_cast<double>(*n.value<int64_t>());
    if (n.is_floating_point()) return *n.value<double>();
    return std::nullopt;
  } else if constexpr (std::is_same_v<T, int64_t>) {
    if (n.is_integer()) return *n.value<int64_t>();
    return std::nullopt;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (n.is_boolean()) return *n.value<bool>();
    return std::nullopt;
  } else {
    if (n.is_string()) return *n.value<std::string>();
    return std::nullopt;
  }
}

template <class T>
const char* scalar_name() {
  if constexpr (std::is_same_v<T, double>)
    return "a number";
  else if constexpr (std::is_same_v<T, int64_t>)
    return "an integer";
  else if constexpr (std::is_same_v<T, bool>)
    return "a boolean";
  else
    return "a string";
}

template <class T>
const char* list_name() {
  if constexpr (std::is_same_v<T, double>)
    return "an array of numbers";
  else if constexpr (std::is_same_v<T, int64_t>)
    return "an array of integers";
  else
    return "an array of strings";
}

}  // namespace

// The getters share one shape: look the key up, mark it read, fall back or
// fail when missing, convert or fail with the expected and actual types.
#define ZOO_CONFIG_SCALAR_GETTER(TYPE, NAME)                                           \
  TYPE Config::NAME(const std::string& key) const {                                    \
    mark_used(key);                                                                    \
    const toml::node* n = state_->find(full(key));                                     \
    if (!n) fail(key, std::string("missing, expected ") + scalar_name<TYPE>());        \
    if (auto v = scalar<TYPE>(*n)) return *v;                                          \
    fail(key, fmt::format("expected {}, got {}", scalar_name<TYPE>(), type_name(*n))); \
  }                                                                                    \
  TYPE Config::NAME(const std::string& key, TYPE fallback) const {                     \
    if (!has(key)) {                                                                   \
      mark_used(key);                                                                  \
      return fallback;                                                                 \
    }                                                                                  \
    return NAME(key);                                                                  \
  }

ZOO_CONFIG_SCALAR_GETTER(int64_t, get_int)
ZOO_CONFIG_SCALAR_GETTER(double, get_double)
ZOO_CONFIG_SCALAR_GETTER(bool, get_bool)

std::string Config::get_string(const std::string& key) const {
  mark_used(key);
  const toml::node* n = state_->find(full(key));
  if (!n) fail(key, "missing, expected a string");
  if (auto v = scalar<std::string>(*n)) return *v;
  fail(key, "expected a string, got " + type_name(*n));
}

std::string Config::get_string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) {
    mark_used(key);
    return fallback;
  }
  return get_string(key);
}

namespace {

template <class T>
std::vector<T> read_list(const Config& c, const toml::node* n, const std::string& key) {
  if (!n) c.fail(key, std::string("missing, expected ") + list_name<T>());
  const toml::array* a = n->as_array();
  if (!a) c.fail(key, fmt::format("expected {}, got {}", list_name<T>(), type_name(*n)));
  std::vector<T> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto v = scalar<T>((*a)[i]);
    if (!v) {
      c.fail(key,
             fmt::format("expected {}, got {} at index {}", list_name<T>(), type_name((*a)[i]), i));
    }
    out.push_back(*v);
  }
  return out;
}

}  // namespace

#define ZOO_CONFIG_LIST_GETTER(TYPE, NAME)                                                  \
  std::vector<TYPE> Config::NAME(const std::string& key) const {                            \
    mark_used(key);                                                                         \
    return read_list<TYPE>(*this, state_->find(full(key)), key);                            \
  }                                                                                         \
  std::vector<TYPE> Config::NAME(const std::string& key, const std::vector<TYPE>& fallback) \
      const {                                                                               \
    mark_used(key);                                                                         \
    const toml::node* n = state_->find(full(key));                                          \
    return n ? read_list<TYPE>(*this, n, key) : fallback;                                   \
  }

ZOO_CONFIG_LIST_GETTER(int64_t, get_int_list)
ZOO_CONFIG_LIST_GETTER(double, get_double_list)
ZOO_CONFIG_LIST_GETTER(std::string, get_string_list)

fs::path Config::get_path(const std::string& key) const {
  fs::path p = get_string(key);
  if (p.empty()) fail(key, "expected a path, got an empty string");
  state_->path_keys.insert(full(key));
  if (p.is_absolute()) return p;
  return (state_->origin_of(full(key)).dir / p).lexically_normal();
}

fs::path Config::get_path(const std::string& key, const fs::path& fallback) const {
  if (!has(key)) {
    mark_used(key);
    if (fallback.empty() || fallback.is_absolute()) return fallback;
    return (state_->origin_of(full(key)).dir / fallback).lexically_normal();
  }
  return get_path(key);
}

std::vector<fs::path> Config::get_path_list(const std::string& key) const {
  const toml::node* n = state_->find(full(key));
  std::vector<std::string> names =
      n && n->is_string() ? std::vector<std::string>{get_string(key)} : get_string_list(key);
  state_->path_keys.insert(full(key));
  const fs::path dir = state_->origin_of(full(key)).dir;
  std::vector<fs::path> out;
  for (const std::string& name : names) {
    if (name.empty()) fail(key, "expected paths, got an empty string");
    fs::path p(name);
    out.push_back(p.is_absolute() ? p : (dir / p).lexically_normal());
  }
  return out;
}

void Config::set(const std::string& key, const std::string& toml_value) {
  const std::string dotted = full(key);
  const std::string where = fmt::format("--set {}={}", dotted, toml_value);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + toml_value, std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    // A bare word (hypergraph, runs/x) is taken as a string.
    if (toml_value.empty() || std::string("\"'[{").find(toml_value[0]) != std::string::npos) {
      throw Error(fmt::format("{}: expected a TOML value ({})", where, e.description()));
    }
    parsed.insert_or_assign("value", toml_value);
  }
  std::vector<std::string> parts = split_key(dotted);
  if (parts.empty() || dotted.empty()) throw Error(where + ": expected a key");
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
