// The CSV tokenizer (datasets/csv.h): plain text, or gzip when the input
// starts with gzip's magic bytes; every field read as text, number and
// integer.
#include <zoo/datasets/csv.h>

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const bool gz = bytes.size() >= 2 && bytes[0] == '\x1f' && bytes[1] == '\x8b';
  const auto file = zoo::fuzz::put(gz ? "input.csv.gz" : "input.csv", bytes);
  zoo::fuzz::expect_clean(file.string(), [&] {
    zoo::data::CsvReader csv(file);
    const int columns = static_cast<int>(csv.header().size());
    csv.find("x");
    while (csv.next()) {
      for (int c = 0; c < columns; ++c) {
        (void)csv.text(c);
        (void)csv.empty(c);
        zoo::fuzz::expect_clean(file.string(), [&] { (void)csv.number(c); });
        zoo::fuzz::expect_clean(file.string(), [&] { (void)csv.integer(c); });
      }
    }
  });
  return 0;
}
