// The JSON reader (zoo/json.h) as zoo report reads metrics.json and
// manifest.json: the checksum member checked, then parsed.
#include <zoo/json.h>

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  zoo::fuzz::expect_clean("runs/x/metrics.json", [&] {
    const zoo::JsonValue v = zoo::parse_checksummed_json(text, "runs/x/metrics.json");
    if (v.is_object() && v.has("windows"))
      (void)v.at("windows", "runs/x/metrics.json").as_number("runs/x/metrics.json");
  });
  return 0;
}
