// The HighD reader (datasets/highd.h): an input is the three files of one
// recording, XX_tracks.csv, XX_tracksMeta.csv and XX_recordingMeta.csv,
// separated by "\n#####\n"; read at 25 Hz (as recorded) and resampled to 10.
#include <zoo/datasets/highd.h>

#include "../fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto parts = zoo::fuzz::split_files(bytes, 3);
  const auto tracks = zoo::fuzz::put("01_tracks.csv", parts[0]);
  zoo::fuzz::put("01_tracksMeta.csv", parts[1]);
  zoo::fuzz::put("01_recordingMeta.csv", parts[2]);
  // Every message names one of the three files: all are in scratch().
  const std::string folder = zoo::fuzz::scratch().string();
  for (double rate : {10.0, 25.0}) {
    zoo::data::HighdOptions options;
    options.frame_rate = rate;
    zoo::fuzz::expect_clean(folder, [&] { zoo::data::read_highd({tracks}, options); });
  }
  return 0;
}
