// Schema and Options: a component's keys declared once, checked by the
// registry, read through the declaration.
#include "zoo/schema.h"

#include <cmath>

#include <fmt/format.h>

#include "zoo/error.h"
#include "zoo/json.h"
#include "zoo/text.h"

namespace zoo {

const char* key_type_name(KeyType type) {
  switch (type) {
    case KeyType::kInt:
      return "integer";
    case KeyType::kNumber:
      return "number";
    case KeyType::kBool:
      return "bool";
    case KeyType::kString:
      return "string";
    case KeyType::kChoice:
      return "choice";
    case KeyType::kIntList:
      return "integer list";
    case KeyType::kNumberList:
      return "number list";
    case KeyType::kStringList:
      return "string list";
    case KeyType::kPath:
      return "path";
    case KeyType::kPathList:
      return "path list";
    case KeyType::kTable:
      return "table";
    case KeyType::kStage:
      return "stage";
  }
  return "?";
}

namespace {

// 60.0 rather than 60: a number key reads as one.
std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
    return fmt::format("{:.1f}", v);
  return fmt::format("{}", v);
}

}  // namespace

std::string KeySpec::allowed() const {
  if (type == KeyType::kChoice) return either_of(choices);
  auto integer_text = [](double v) { return std::to_string(static_cast<int64_t>(v)); };
  const std::string each = type == KeyType::kIntList ? "each " : "";
  if (min && max) return fmt::format("{}{} to {}", each, integer_text(*min), integer_text(*max));
  if (max) return fmt::format("{}<= {}", each, integer_text(*max));
  if (!min) return "";
  const std::string bound = type == KeyType::kInt ? integer_text(*min) : fmt::format("{}", *min);
  return fmt::format("{} {}", min_exclusive ? ">" : ">=", bound);
}

Schema& Schema::add(KeySpec spec) {
  if (spec.name.empty() || spec.name == "name" || find(spec.name)) {
    throw Error(fmt::format("schema: key '{}' declared twice, empty or reserved", spec.name));
  }
  keys_.push_back(std::move(spec));
  return *this;
}

Schema& Schema::integer(const std::string& name, int64_t fallback, int64_t min,
                        const std::string& help) {
  if (fallback < min) throw Error(fmt::format("schema: '{}' defaults below its minimum", name));
  return add({name,
              KeyType::kInt,
              std::to_string(fallback),
              static_cast<double>(min),
              false,
              {},
              help,
              std::nullopt});
}

Schema& Schema::integer(const std::string& name, int64_t fallback, int64_t min, int64_t max,
                        const std::string& help) {
  if (fallback > max) throw Error(fmt::format("schema: '{}' defaults above its maximum", name));
  integer(name, fallback, min, help);
  keys_.back().max = static_cast<double>(max);
  return *this;
}

Schema& Schema::required_integer(const std::string& name, int64_t min, const std::string& help) {
  return add({name, KeyType::kInt, "", static_cast<double>(min), false, {}, help, std::nullopt});
}

Schema& Schema::required_integer(const std::string& name, int64_t min, int64_t max,
                                 const std::string& help) {
  required_integer(name, min, help);
  keys_.back().max = static_cast<double>(max);
  return *this;
}

Schema& Schema::number(const std::string& name, double fallback, const std::string& help) {
  return add(
      {name, KeyType::kNumber, number_text(fallback), std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::positive(const std::string& name, double fallback, const std::string& help) {
  if (!(fallback > 0)) throw Error(fmt::format("schema: '{}' defaults to {} <= 0", name, fallback));
  return add({name, KeyType::kNumber, number_text(fallback), 0.0, true, {}, help, std::nullopt});
}

Schema& Schema::non_negative(const std::string& name, double fallback, const std::string& help) {
  if (!(fallback >= 0)) throw Error(fmt::format("schema: '{}' defaults to {} < 0", name, fallback));
  return add({name, KeyType::kNumber, number_text(fallback), 0.0, false, {}, help, std::nullopt});
}

Schema& Schema::flag(const std::string& name, bool fallback, const std::string& help) {
  return add({name,
              KeyType::kBool,
              fallback ? "true" : "false",
              std::nullopt,
              false,
              {},
              help,
              std::nullopt});
}

Schema& Schema::text(const std::string& name, const std::string& fallback,
                     const std::string& help) {
  return add({name, KeyType::kString, fallback, std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::choice(const std::string& name, const std::vector<std::string>& choices,
                       const std::string& fallback, const std::string& help) {
  bool listed = false;
  for (const std::string& c : choices)
    listed = listed || c == fallback;
  if (!listed) {
    throw Error(
        fmt::format("schema: the default '{}' of '{}' is not one of its choices", fallback, name));
  }
  return add({name, KeyType::kChoice, fallback, std::nullopt, false, choices, help, std::nullopt});
}

Schema& Schema::integers(const std::string& name, const std::vector<int64_t>& fallback,
                         const std::string& help) {
  std::vector<std::string> items;
  for (int64_t v : fallback)
    items.push_back(std::to_string(v));
  return add({name,
              KeyType::kIntList,
              "[" + join(items, ", ") + "]",
              std::nullopt,
              false,
              {},
              help,
              std::nullopt});
}

Schema& Schema::integers(const std::string& name, const std::vector<int64_t>& fallback, int64_t min,
                         int64_t max, const std::string& help) {
  for (int64_t v : fallback)
    if (v < min || v > max)
      throw Error(fmt::format("schema: '{}' defaults out of {} to {}", name, min, max));
  integers(name, fallback, help);
  keys_.back().min = static_cast<double>(min);
  keys_.back().max = static_cast<double>(max);
  return *this;
}

Schema& Schema::numbers(const std::string& name, const std::string& help) {
  return add({name, KeyType::kNumberList, "", std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::texts(const std::string& name, const std::vector<std::string>& fallback,
                      const std::string& help) {
  std::vector<std::string> items;
  for (const std::string& v : fallback)
    items.push_back("\"" + v + "\"");
  return add({name,
              KeyType::kStringList,
              "[" + join(items, ", ") + "]",
              std::nullopt,
              false,
              {},
              help,
              std::nullopt});
}

Schema& Schema::paths(const std::string& name, const std::string& help) {
  return add({name, KeyType::kPathList, "", std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::path(const std::string& name, const std::string& help) {
  return add({name, KeyType::kPath, "", std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::table(const std::string& name, const std::string& help) {
  return add({name, KeyType::kTable, "", std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::stage(const std::string& name, const std::string& help) {
  return add({name, KeyType::kStage, "", std::nullopt, false, {}, help, std::nullopt});
}

Schema& Schema::extend(const Schema& other) {
  for (const KeySpec& k : other.keys_)
    add(k);
  return *this;
}

const KeySpec* Schema::find(const std::string& name) const {
  for (const KeySpec& k : keys_)
    if (k.name == name) return &k;
  return nullptr;
}

const KeySpec* Schema::first_of(KeyType type) const {
  for (const KeySpec& k : keys_)
    if (k.type == type) return &k;
  return nullptr;
}

void Schema::check(const Config& table, const std::string& component) const {
  std::vector<std::string> names;
  for (const KeySpec& k : keys_)
    names.push_back(k.name);
  for (const std::string& key : table.keys()) {
    if (key == "name" || find(key)) continue;
    const std::string hint = closest_match(key, names);
    table.fail(key,
               fmt::format("{} has no key '{}' ({}its keys: {})", component, key,
                           hint.empty() ? "" : "did you mean '" + hint + "'? ", join(names, ", ")));
  }
  // Every declared key the table sets is checked against its type and range
  // here, whether or not the component goes on to read it: a key read only
  // in some settings (a Gaussian head's width under output = "mse") would
  // otherwise take any value unseen.
  const Options options(table, *this);
  for (const KeySpec& k : keys_) {
    if (!table.has(k.name)) continue;
    switch (k.type) {
      case KeyType::kInt:
        options.integer(k.name);
        break;
      case KeyType::kNumber:
        options.number(k.name);
        break;
      case KeyType::kBool:
        options.flag(k.name);
        break;
      case KeyType::kString:
        options.text(k.name);
        break;
      case KeyType::kChoice:
        options.choice(k.name);
        break;
      case KeyType::kIntList:
        options.integers(k.name);
        break;
      case KeyType::kPath:
        options.path(k.name);
        break;
      case KeyType::kNumberList:
        options.numbers(k.name);
        break;
      case KeyType::kStringList:
        options.texts(k.name);
        break;
      case KeyType::kPathList:
        options.paths(k.name);
        break;
      case KeyType::kTable:
      case KeyType::kStage:
        break;  // checked by their own readers
    }
  }
}

std::string Schema::to_json() const {
  JsonWriter w;
  w.begin_array();
  for (const KeySpec& k : keys_) {
    w.begin_object().key("key").value(k.name).key("type").value(key_type_name(k.type));
    w.key("default").value(k.fallback).key("allowed").value(k.allowed());
    w.key("help").value(k.help).end_object();
  }
  w.end_array();
  return w.str();
}

std::string Schema::to_markdown() const {
  std::string out = "| key | type | default | allowed | help |\n|---|---|---|---|---|\n";
  for (const KeySpec& k : keys_) {
    std::string fallback = k.fallback;
    const bool quoted = k.type == KeyType::kString || k.type == KeyType::kChoice;
    if (quoted) fallback = "\"" + fallback + "\"";
    if (k.fallback.empty() && !quoted) fallback = "";
    out += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.name, key_type_name(k.type),
                       fallback.empty() ? "" : "`" + fallback + "`", k.allowed(), k.help);
  }
  return out;
}

Options::Options(const Config& table, const Schema& schema) : table_(table), schema_(schema) {}

const KeySpec& Options::spec(const std::string& key, std::initializer_list<KeyType> types) const {
  const KeySpec* k = schema_.find(key);
  if (!k)
    throw Error(fmt::format("{}: the component reads '{}', which it does not declare",
                            table_.prefix(), key));
  for (KeyType t : types)
    if (k->type == t) return *k;
  throw Error(
      fmt::format("{}: '{}' is declared as {}", table_.prefix(), key, key_type_name(k->type)));
}

int64_t Options::integer(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kInt});
  const int64_t v = k.fallback.empty() ? table_.get_int_at_least(key, static_cast<int64_t>(*k.min))
                                       : table_.get_int_at_least(key, static_cast<int64_t>(*k.min),
                                                                 std::stoll(k.fallback));
  if (k.max && static_cast<double>(v) > *k.max)
    table_.fail(key, fmt::format("expected an integer from {} to {}, got {}",
                                 static_cast<int64_t>(*k.min), static_cast<int64_t>(*k.max), v));
  return v;
}

double Options::number(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kNumber});
  const double v =
      k.fallback.empty() ? table_.get_double(key) : table_.get_double(key, std::stod(k.fallback));
  const bool ok = std::isfinite(v) && (!k.min || (k.min_exclusive ? v > *k.min : v >= *k.min));
  if (!ok)
    table_.fail(key, fmt::format("expected a number{}, got {}",
                                 k.min ? " " + k.allowed() : " (finite)", v));
  return v;
}

bool Options::flag(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kBool});
  return table_.get_bool(key, k.fallback == "true");
}

std::string Options::text(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kString});
  return table_.get_string(key, k.fallback);
}

std::string Options::choice(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kChoice});
  return table_.get_choice(key, k.choices, k.fallback);
}

std::vector<int64_t> Options::integers(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kIntList});
  std::vector<int64_t> fallback;
  const Config parsed = Config::parse("v = " + k.fallback, "schema");
  fallback = parsed.get_int_list("v");
  std::vector<int64_t> values = table_.get_int_list(key, fallback);
  for (int64_t v : values) {
    const bool below = k.min && static_cast<double>(v) < *k.min;
    if (below || (k.max && static_cast<double>(v) > *k.max))
      table_.fail(key, fmt::format("expected each integer from {} to {}, got {}",
                                   static_cast<int64_t>(k.min.value_or(0)),
                                   static_cast<int64_t>(k.max.value_or(1e18)), v));
  }
  return values;
}

std::vector<double> Options::numbers(const std::string& key) const {
  spec(key, {KeyType::kNumberList});
  std::vector<double> values = table_.get_double_list(key, {});
  for (double v : values)
    if (!std::isfinite(v)) table_.fail(key, fmt::format("expected finite numbers, got {}", v));
  return values;
}

std::vector<std::string> Options::texts(const std::string& key) const {
  const KeySpec& k = spec(key, {KeyType::kStringList});
  const Config parsed = Config::parse("v = " + k.fallback, "schema");
  return table_.get_string_list(key, parsed.get_string_list("v"));
}

std::vector<std::filesystem::path> Options::paths(const std::string& key) const {
  spec(key, {KeyType::kPathList});
  return table_.has(key) ? table_.get_path_list(key) : std::vector<std::filesystem::path>{};
}

std::filesystem::path Options::path(const std::string& key) const {
  spec(key, {KeyType::kPath});
  return table_.has(key) ? table_.get_path(key) : std::filesystem::path();
}

Config Options::table(const std::string& key) const {
  spec(key, {KeyType::kTable, KeyType::kStage});
  return table_.table(key);
}

}  // namespace zoo
