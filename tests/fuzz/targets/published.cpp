// The published-figures reader (eval/src/published.h): a TOML file of the
// numbers papers report, which an experiment sets beside its own.
#include "published.h"

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto file = zoo::fuzz::put("published.toml", bytes);
  zoo::fuzz::expect_clean(file.string(), [&] { zoo::cli::read_published(file); });
  return 0;
}
