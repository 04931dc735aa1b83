// Each plugin README's key tables are the components' declared schemas:
// every `<!-- schema: KIND NAME -->` block equals the schema's Markdown
// (scripts/update-readme-schemas.sh rewrites them), and every component
// with a declared schema has its block in its plugin's README.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "plugin_models.h"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Block {
  std::string kind, name, text;
};

// The schema blocks of one README.
std::vector<Block> blocks_of(const std::string& readme) {
  std::vector<Block> out;
  const std::regex open(R"(<!-- schema: ([a-z ]+) ([A-Za-z0-9_-]+) -->\n)");
  auto begin = std::sregex_iterator(readme.begin(), readme.end(), open);
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::size_t from = static_cast<std::size_t>(it->position() + it->length());
    const std::size_t to = readme.find("<!-- /schema -->", from);
    out.push_back(
        {(*it)[1], (*it)[2], readme.substr(from, to == std::string::npos ? 0 : to - from)});
  }
  return out;
}

TEST(ReadmeSchemas, EveryPluginReadmeTableIsItsSchema) {
  zoo::test::PluginModels plugins;
  std::map<std::pair<std::string, std::string>, int> documented;
  for (const auto& dir : fs::directory_iterator(ZOO_TEST_SOURCE_DIR "/plugins")) {
    const fs::path readme = dir.path() / "README.md";
    if (!fs::exists(readme)) continue;
    for (const Block& b : blocks_of(slurp(readme))) {
      SCOPED_TRACE(readme.string() + ": " + b.kind + " " + b.name);
      bool found = false;
      plugins.registries.for_each([&](const auto& registry) {
        if (registry.kind() != b.kind || !registry.has(b.name)) return;
        found = true;
        EXPECT_EQ(b.text, registry.entry(b.name).schema.to_markdown())
            << "run scripts/update-readme-schemas.sh";
      });
      EXPECT_TRUE(found) << "no such component";
      ++documented[{b.kind, b.name}];
    }
  }
  int declared = 0;
  plugins.registries.for_each([&](const auto& registry) {
    for (const auto& [name, entry] : registry.entries()) {
      if (!entry.schema.declared()) continue;
      ++declared;
      const int blocks = documented[{registry.kind(), name}];
      EXPECT_EQ(blocks, 1) << registry.kind() << " '" << name << "' (" << entry.origin
                           << "): its README needs exactly one <!-- schema: " << registry.kind()
                           << " " << name << " --> block";
    }
  });
  EXPECT_GT(declared, 0);
}

}  // namespace
