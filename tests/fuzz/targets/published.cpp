// The published-figures readers (eval/report/published.h, published_scenes.h):
// TOML files of the numbers papers report, which an experiment sets beside
// its own. Each input goes to both.
#include "published.h"
#include "published_scenes.h"

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto file = zoo::fuzz::put("published.toml", bytes);
  zoo::fuzz::expect_clean(file.string(), [&] { zoo::cli::read_published(file); });
  zoo::fuzz::expect_clean(file.string(), [&] { zoo::cli::read_published_scenes(file); });
  return 0;
}
