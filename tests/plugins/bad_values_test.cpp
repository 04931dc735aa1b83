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
