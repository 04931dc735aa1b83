// zoo config schema NAME [--kind KIND] [--markdown | --json]: the keys a
// component declares (zoo/schema.h), as the registry checks them.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include <zoo/datasets/dataset.h>
#include <zoo/error.h>
#include <zoo/text.h>
#include <zoo/trainer.h>

#include "commands.h"
#include "experiment.h"
#include "pipeline.h"

namespace zoo::cli {
namespace {

// The tables every config has, by the name `zoo config schema` takes.
const std::vector<std::pair<std::string, Schema (*)()>>& common_tables() {
  static const std::vector<std::pair<std::string, Schema (*)()>> tables{
      {"train", &TrainOptions::schema},       {"eval", &eval_schema},
      {"dataset", &data::dataset_schema},     {"dataset.windows", &data::windows_schema},
      {"dataset.split", &data::split_schema}, {"dataset.road", &data::road_schema},
      {"experiment", &experiment_schema},
  };
  return tables;
}

void print(const Schema& schema, bool json, bool markdown) {
  if (json) {
    std::cout << schema.to_json() << "\n";
    return;
  }
  if (!schema.declared()) {
    std::cout << "declares no schema: the keys its factory reads are its schema\n";
    return;
  }
  if (markdown) {
    std::cout << schema.to_markdown();
    return;
  }
  for (const KeySpec& k : schema.keys()) {
    const std::string fallback = k.fallback.empty() ? "(no default)" : "= " + k.fallback;
    std::cout << fmt::format("  {:<20} {:<13} {:<22} {}{}\n", k.name, key_type_name(k.type),
                             fallback, k.allowed().empty() ? "" : k.allowed() + "; ", k.help);
  }
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string name, kind;
  bool markdown = false, json = false;
  po::options_description desc("options");
  desc.add_options()("name", po::value<std::string>(&name)->required(), "component name")(
      "kind", po::value<std::string>(&kind), "only this kind (model, encoder, reader, ...)")(
      "markdown", po::bool_switch(&markdown), "a Markdown table (what the READMEs show)")(
      "json", po::bool_switch(&json), "a JSON array");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("name", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  if (markdown && json) throw UsageError("--markdown and --json exclude each other");
  for (const auto& [table, schema] : common_tables()) {
    if (table != name || (!kind.empty() && kind != "table")) continue;
    if (!json && !markdown) std::cout << fmt::format("table [{}]\n", table);
    print(schema(), json, markdown);
    return kExitOk;
  }
  Session session(common);
  std::vector<std::string> kinds{"table"};
  int found = 0;
  session.registries.for_each([&](const auto& registry) {
    kinds.push_back(registry.kind());
    if (!registry.has(name) || (!kind.empty() && registry.kind() != kind)) return;
    const auto& entry = registry.entry(name);
    ++found;
    if (!json && !markdown)
      std::cout << fmt::format("{} '{}' ({})\n", registry.kind(), name, entry.origin);
    print(entry.schema, json, markdown);
  });
  if (!kind.empty() && std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    throw UsageError(fmt::format("--kind: expected one of {}, got '{}'", join(kinds, ", "), kind));
  if (found == 0)
    throw Error(fmt::format("no table or component named '{}'{} (tables: {})", name,
                            kind.empty() ? "" : " of kind " + kind, [] {
                              std::vector<std::string> names;
                              for (const auto& t : common_tables())
                                names.push_back(t.first);
                              return join(names, ", ");
                            }()));
  return kExitOk;
}

}  // namespace

Command config_schema_command() {
  return make_command(
      "config schema", "NAME",
      "print the keys a table ([train], [eval], [dataset], ...) or a component declares", run);
}

}  // namespace zoo::cli
