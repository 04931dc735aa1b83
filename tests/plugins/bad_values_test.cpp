// Bad values for every declared key (issue 20), generated from the schemas
// of every component the shipped plugins register: the wrong type, below
// the minimum, NaN, infinities, a number too large for TOML's integers, an
// unknown choice. Each gives one zoo::Error line naming the file and the
// key, never a crash or a silently accepted value. Models are built end to
// end (the registry checks before it builds); other components through the
// schema check their registry runs.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include <zoo/schema.h>

#include "plugin_models.h"
#include "test_util.h"

namespace {

// TOML values that `key` must refuse.
std::vector<std::string> bad_values(const zoo::KeySpec& key) {
  using zoo::KeyType;
  std::vector<std::string> out;
  auto below_minimum = [&] {
    if (!key.min || !std::isfinite(*key.min)) return;
    const double min = *key.min;
    if (key.type == KeyType::kInt) {
      if (min > static_cast<double>(std::numeric_limits<int64_t>::min()) + 1)
        out.push_back(std::to_string(static_cast<int64_t>(min) - 1));
    } else {
      out.push_back(key.min_exclusive ? std::to_string(min) : std::to_string(min - 1.0));
    }
  };
  switch (key.type) {
    case KeyType::kInt:
      out = {"'seven'", "1.5", "[1]", "true", "99999999999999999999"};
      below_minimum();
      if (key.max) out.push_back(std::to_string(static_cast<int64_t>(*key.max) + 1));
      break;
    case KeyType::kNumber:
      out = {"'x'", "nan", "inf", "-inf", "[0.5]", "1e400"};
      below_minimum();
      break;
    case KeyType::kBool:
      out = {"1", "'yes'", "[true]"};
      break;
    case KeyType::kString:
      out = {"1", "[1]", "{ a = 1 }"};
      break;
    case KeyType::kChoice:
      out = {"'not-one-of-them'", "1", "['" + key.fallback + "']"};
      break;
    case KeyType::kIntList:
      out = {"'x'", "[1.5]", "['a']", "3", "[99999999999999999999]"};
      if (key.max) out.push_back("[" + std::to_string(static_cast<int64_t>(*key.max) + 1) + "]");
      break;
    case KeyType::kPath:
      out = {"1", "[1]"};
      break;
    default:
      break;
  }
  return out;
}

struct Case {
  std::string kind, component, key, value;
};

// "FILE: dotted.key: ..." on one line (or the TOML parser's "FILE:LINE:..."
// for a value TOML itself refuses).
void expect_one_line_naming(const std::string& message, const std::string& file,
                            const std::string& key, const Case& c) {
  SCOPED_TRACE(c.kind + " '" + c.component + "' " + c.key + " = " + c.value);
  EXPECT_NE(message, "(no error)");
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_NE(message.find(file), std::string::npos) << message;
  // toml++'s messages: "FILE:LINE:COLUMN: Error while parsing ..."
  const bool toml_refused = message.rfind(file + ":", 0) == 0 && message.size() > file.size() + 1 &&
                            std::isdigit(static_cast<unsigned char>(message[file.size() + 1]));
  if (!toml_refused) {
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
}

}  // namespace

TEST(BadValues, EveryDeclaredKeyRefusesValuesOfTheWrongTypeOrRange) {
  zoo::test::PluginModels plugins;
  int cases = 0, components = 0;
  plugins.registries.for_each([&](const auto& registry) {
    for (const auto& [name, entry] : registry.entries()) {
      if (!entry.schema.declared()) continue;
      ++components;
      for (const zoo::KeySpec& key : entry.schema.keys()) {
        for (const std::string& value : bad_values(key)) {
          const Case c{registry.kind(), name, key.name, value};
          ++cases;
          const std::string file = name + ".toml";
          std::string message;
          if (registry.kind() == "model") {
            message =
                zoo::test::error_of([&] { plugins.build(name, key.name + " = " + value + "\n"); });
            expect_one_line_naming(message, file, "model." + key.name, c);
          } else {
            message = zoo::test::error_of([&] {
              const zoo::Config table =
                  zoo::Config::parse("[c]\n" + key.name + " = " + value + "\n", file).table("c");
              entry.schema.check(table, registry.kind() + " '" + name + "'");
            });
            expect_one_line_naming(message, file, "c." + key.name, c);
          }
        }
      }
    }
  });
  EXPECT_GT(components, 10);
  EXPECT_GT(cases, 300);
}

// Every integer key of every shipped component declares its largest value:
// a width, a count or a grid size typed with extra digits is refused by the
// schema check, before anything is allocated.
TEST(BadValues, EveryIntegerKeyDeclaresAMaximum) {
  zoo::test::PluginModels plugins;
  int keys = 0;
  plugins.registries.for_each([&](const auto& registry) {
    for (const auto& [name, entry] : registry.entries()) {
      for (const zoo::KeySpec& key : entry.schema.keys()) {
        if (key.type != zoo::KeyType::kInt && key.type != zoo::KeyType::kIntList) continue;
        ++keys;
        EXPECT_TRUE(key.max.has_value()) << registry.kind() << " '" << name << "': " << key.name;
      }
    }
  });
  EXPECT_GT(keys, 50);
}

namespace {

// Every dotted key of an integer (or integer-list) key that a component
// built from `table` (and the components of its sub-tables) declares.
void size_keys(const zoo::Registries& r, const zoo::Config& table, const std::string& prefix,
               std::vector<std::pair<std::string, bool>>& out) {
  if (table.has("name")) {
    const std::string name = table.get_string("name");
    r.for_each([&](const auto& registry) {
      if (!registry.has(name)) return;
      for (const zoo::KeySpec& key : registry.entry(name).schema.keys())
        if (key.type == zoo::KeyType::kInt || key.type == zoo::KeyType::kIntList)
          out.emplace_back(prefix + key.name, key.type == zoo::KeyType::kIntList);
    });
  }
  for (const std::string& k : table.keys()) {
    zoo::Config sub;
    try {
      sub = table.table(k);
    } catch (const zoo::Error&) {
      continue;  // a value, not a table
    }
    if (!sub.empty() && sub.has("name")) size_keys(r, sub, prefix + k + ".", out);
  }
}

}  // namespace

// The shipped model configs (found, not listed), each size key set to
// 999999999 as `zoo config check --set` would: one line naming the key,
// from the schema check that runs before the component is built.
TEST(BadValues, EveryShippedModelRefusesAHugeSizeNamingTheKey) {
  zoo::test::PluginModels plugins;
  int cases = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(ZOO_TEST_SOURCE_DIR "/configs/models")) {
    if (entry.path().extension() != ".toml") continue;
    const std::string file = entry.path().string();
    std::vector<std::pair<std::string, bool>> keys;
    size_keys(plugins.registries, zoo::Config::load(file).table("model"), "model.", keys);
    ASSERT_FALSE(keys.empty()) << file;
    for (const auto& [key, list] : keys) {
      zoo::Config config = zoo::Config::load(file);
      config.set(key, list ? "[999999999]" : "999999999");
      const std::string message =
          zoo::test::error_of([&] { plugins.registries.create_model(config, zoo::WindowSpec{}); });
      SCOPED_TRACE(file + ": " + key);
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.find(key + ": expected "), std::string::npos) << message;
      EXPECT_NE(message.find("999999999"), std::string::npos) << message;
      ++cases;
    }
  }
  EXPECT_GT(cases, 100);
}
