// The checkpoint loader (zoo/trainer.h, Trainer::inspect): the checksum
// trailer, LibTorch's zip archive reader behind it, and zoo's reads of the
// bookkeeping.
#include <zoo/trainer.h>

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto file = zoo::fuzz::put("last.pt", bytes);
  zoo::fuzz::expect_clean(file.string(), [&] { zoo::Trainer::inspect(file); });
  return 0;
}
