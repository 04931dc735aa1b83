#pragma once
// Internals shared by config.cpp (loading, views, getters) and
// config_edit.cpp (overrides, profiles, merging, unknown keys, writing).
#include <toml++/toml.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "zoo/config.h"

// Everything here is internal to libzoo_core (this header is not installed).
namespace zoo {
namespace fs = std::filesystem;

// Where a key was set: the name used in messages and the folder that its
// relative paths resolve against.
struct Origin {
  std::string source;
  fs::path dir;
};

inline std::string type_name(const toml::node& n) {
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

inline std::vector<std::string> split_key(const std::string& dotted) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(dotted);
  while (std::getline(in, part, '.'))
    parts.push_back(part);
  return parts;
}

inline std::string child_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

inline bool is_within(const std::string& key, const std::string& ancestor) {
  return ancestor.empty() || key == ancestor ||
         (key.size() > ancestor.size() && key.compare(0, ancestor.size(), ancestor) == 0 &&
          key[ancestor.size()] == '.');
}

inline toml::table parse_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}:{}: {}", source, e.source().begin.line, e.source().begin.column,
                            e.description()));
  }
}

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

  // `o` by value: it may be an entry of `origin` that the erase below
  // removes (apply_profile's origin of [profile.NAME] when the profile sets
  // `profile` itself: found by fuzzing under AddressSanitizer).
  void record(const std::string& key, const toml::node& node, Origin o) {
    for (auto it = origin.lower_bound(key); it != origin.end() && is_within(it->first, key);) {
      it = origin.erase(it);
    }
    origin[key] = o;
    if (const toml::table* t = node.as_table()) {
      for (auto&& [k, v] : *t)
        record(child_key(key, k.str()), v, o);
    }
  }

  // Deep-merges `src` into `dst`: tables merge, everything else replaces; a
  // table holding `_replace = true` replaces the table it lands on whole
  // (the marker itself is dropped), so an extending file can swap a
  // component together with all of its keys.
  void overlay(toml::table& dst, const toml::table& src, const std::string& prefix,
               Origin o) {  // by value, as record's
    for (auto&& [k, v] : src) {
      std::string key = child_key(prefix, k.str());
      toml::table* existing = dst.get_as<toml::table>(k);
      const toml::table* incoming = v.as_table();
      if (incoming && incoming->get("_replace")) {
        const toml::node* marker = incoming->get("_replace");
        if (!marker->is_boolean())
          throw Error(fmt::format("{}: {}._replace: expected a boolean, got {}", o.source, key,
                                  type_name(*marker)));
        toml::table copy = *incoming;
        copy.erase("_replace");
        if (marker->value<bool>().value_or(false) || !existing) {
          dst.insert_or_assign(k, copy);
          record(key, copy, o);
        } else {
          overlay(*existing, copy, key, o);
        }
      } else if (existing && v.is_table()) {
        overlay(*existing, *v.as_table(), key, o);
      } else {
        dst.insert_or_assign(k, v);
        record(key, v, o);
      }
    }
  }

  // The path as a key of the extends stack; never throws (a name too long
  // for the file system is one, found by fuzzing).
  static fs::path canonical_or_same(const fs::path& file) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(file, ec);
    return ec ? file : c;
  }

  void load_file(const fs::path& file, std::vector<fs::path>& stack) {
    std::error_code ec;
    if (fs::is_directory(file, ec))
      throw Error(fmt::format("{}: is a folder, not a config file", file.string()));
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot open config file", file.string()));
    std::stringstream text;
    text << in.rdbuf();
    toml::table table = parse_text(text.str(), file.string());
    Origin o{file.string(), fs::absolute(file).parent_path()};
    stack.push_back(canonical_or_same(file));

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
        if (!fs::exists(base, ec) || ec) {
          throw Error(fmt::format("{}: extends: cannot open '{}'{}", o.source, base.string(),
                                  ec ? " (" + ec.message() + ")" : ""));
        }
        for (const fs::path& seen : stack) {
          if (seen == canonical_or_same(base)) {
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

}  // namespace zoo
