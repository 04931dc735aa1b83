// The main() of the replay build of a fuzz target (README.md): runs every
// file given, or every file of every folder given, through the target once,
// as libFuzzer would. No fuzzing: what CI runs over the corpus and the
// regressions, built by the project's own compiler.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

void replay(const std::filesystem::path& file, int& count) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::fprintf(stderr, "replay %s (%zu bytes)\n", file.c_str(), bytes.size());
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  ++count;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p = argv[i];
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files)
        replay(f, count);
    } else if (std::filesystem::is_regular_file(p)) {
      replay(p, count);
    } else {  // a target without regressions yet: nothing to replay there
      std::fprintf(stderr, "%s: no such file or folder, skipped\n", argv[i]);
    }
  }
  std::fprintf(stderr, "%d inputs replayed, no finding\n", count);
  return count > 0 ? 0 : 2;
}
