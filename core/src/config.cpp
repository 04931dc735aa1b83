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

#include "config_state.h"

namespace zoo {
namespace fs = std::filesystem;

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

std::vector<std::string> Config::get_value_texts(const std::string& key) const {
  mark_used(key);
  const toml::node* n = state_->find(full(key));
  if (!n) fail(key, "missing, expected an array");
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("expected an array, got {}", type_name(*n)));
  std::vector<std::string> out;
  for (const toml::node& v : *a) {
    // Formatted as the value of a one-key table, "v = TEXT", then cut.
    toml::table t;
    t.insert("v", v);
    std::ostringstream os;
    os << toml::toml_formatter(t, toml::format_flags::none);
    std::string text = os.str();
    const std::size_t eq = text.find('=');
    text = text.substr(eq + 1);
    const auto first = text.find_first_not_of(" \t\n"), last = text.find_last_not_of(" \t\n");
    out.push_back(first == std::string::npos ? "" : text.substr(first, last - first + 1));
  }
  return out;
}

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

}  // namespace zoo
