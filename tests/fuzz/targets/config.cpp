// The TOML config loader (zoo/config.h): an input is an override line and
// a config file ("KEY=VALUE\n#####\nTOML"); the file may extend base.toml
// (written here) and name profiles. Loaded, overridden, every profile
// applied, and the resolved config must read back as itself:
// parse(to_toml()) gives the same to_toml().
#include <zoo/config.h>

#include "../fuzz_target.h"

namespace {

void round_trip(const zoo::Config& config) {
  const std::string text = config.to_toml();
  const std::string again = zoo::Config::parse(text, "resolved").to_toml();
  if (again != text) zoo::fuzz::finding("to_toml() does not read back as itself:\n" + text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto parts = zoo::fuzz::split_files(bytes, 2);
  zoo::fuzz::put("base.toml",
                 "[model]\nname = \"vlstm\"\nhidden = 64\n[train]\nepochs = 2\n"
                 "[profile.quick.train]\nepochs = 1\n");
  const auto file = zoo::fuzz::put("input.toml", parts[1]);
  zoo::Config config;
  if (!zoo::fuzz::expect_clean(file.string(), [&] { config = zoo::Config::load(file); })) return 0;
  const std::string assignment(parts[0]);
  // A bad override names "--set".
  if (!assignment.empty() &&
      !zoo::fuzz::expect_clean("--set", [&] { config.set_assignment(assignment); }))
    return 0;
  zoo::fuzz::expect_clean("resolved", [&] { round_trip(config); });
  std::vector<std::string> profiles;  // "profile" may be a value that is no table
  // After an override, what --set gave is named as "--set".
  if (!zoo::fuzz::expect_clean(
          file.string(), [&] { profiles = config.table("profile").keys(); }, "--set"))
    return 0;
  for (const std::string& profile : profiles) {
    zoo::Config profiled = config;
    if (zoo::fuzz::expect_clean(
            file.string(), [&] { profiled.apply_profile(profile); }, "--set"))
      zoo::fuzz::expect_clean("resolved", [&] { round_trip(profiled); });
  }
  return 0;
}
