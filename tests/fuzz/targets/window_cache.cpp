// The window cache reader (datasets/window_cache.h). The input is a cache
// file without its checksum trailer: the target appends a matching one, so
// that what is fuzzed is the layout behind it (the trailer itself is tested
// bit by bit in tests/core/checksum_test.cpp), and reads the key from the
// file so that the key check passes. A set that loads must index only
// tracks and samples that are there: every window is followed here, and
// AddressSanitizer watches.
#include <cstring>

#include <zoo/checksum.h>
#include <zoo/datasets/window_cache.h>

#include "../fuzz_target.h"

namespace {

// The key a cache file stores after its 8-byte magic ("" if none).
std::string stored_key(std::string_view bytes) {
  uint64_t n = 0;
  if (bytes.size() < 16) return "";
  std::memcpy(&n, bytes.data() + 8, sizeof n);
  if (n > bytes.size() - 16) return "";
  return std::string(bytes.substr(16, n));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string file = zoo::with_crc_trailer(std::string(bytes));
  std::string why;
  const auto set = zoo::data::parse_window_set(file, stored_key(bytes), &why);
  if (!set) return 0;
  double sum = 0.0;
  for (const zoo::data::Window& w : set->windows) {
    const auto& tracks = set->recordings.at(static_cast<std::size_t>(w.recording)).tracks;
    const auto& target = tracks.at(static_cast<std::size_t>(w.target));
    sum += target.x[static_cast<std::size_t>(w.sample)];
    for (int32_t n : w.neighbours)
      if (n >= 0) sum += static_cast<double>(tracks.at(static_cast<std::size_t>(n)).frame.size());
  }
  volatile double keep = sum;
  (void)keep;
  return 0;
}
