// The NGSIM reader (datasets/ngsim.h), both layouts (the original export
// and the metric variant, told apart by the header), with its defaults and
// with auxiliary lanes clipped and a segment set.
#include <zoo/datasets/ngsim.h>

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto file = zoo::fuzz::put("input.csv", bytes);
  zoo::fuzz::expect_clean(file.string(), [&] { zoo::data::read_ngsim({file}, {}); });
  zoo::data::NgsimOptions clipped;
  clipped.auxiliary = "clip";
  clipped.min_x = 10.0, clipped.max_x = 300.0;
  zoo::fuzz::expect_clean(file.string(), [&] { zoo::data::read_ngsim({file}, clipped); });
  return 0;
}
