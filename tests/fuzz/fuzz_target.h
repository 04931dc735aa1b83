#pragma once
// What every fuzz target here checks (README.md): on any input a reader
// returns, or throws zoo::Error whose message is one line naming the file
// it read. Anything else is a finding: another exception (std::terminate),
// a crash, a hang, or a sanitizer's report.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <zoo/error.h>

namespace zoo::fuzz {

// A folder of this process for the files an input is written to (in
// memory where /dev/shm exists), removed at exit.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    std::string pattern = (base / "zoo-fuzz-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) std::abort();
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch(), ignored);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// Writes `bytes` to scratch()/name and returns its path.
inline std::filesystem::path put(const std::string& name, std::string_view bytes) {
  const std::filesystem::path file = scratch() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();
  return file;
}

// Aborts (a finding) with `why` on stderr.
[[noreturn]] inline void finding(const std::string& why) {
  std::fprintf(stderr, "zoo fuzz finding: %s\n", why.c_str());
  std::abort();
}

// Runs `read`; a zoo::Error must be one line that names `source` (or
// `other`, when given: a config key set by --set is named as "--set").
// Returns whether `read` returned normally.
template <class Read>
bool expect_clean(std::string_view source, Read&& read, std::string_view other = {}) {
  try {
    read();
    return true;
  } catch (const zoo::Error& e) {
    const std::string_view what = e.what();
    if (what.find('\n') != std::string_view::npos)
      finding("a message of several lines: " + std::string(what));
    if (what.find(source) == std::string_view::npos &&
        (other.empty() || what.find(other) == std::string_view::npos))
      finding("a message that does not name " + std::string(source) + ": " + std::string(what));
    return false;
  }
}

// Splits `data` at each "\n#####\n" (the separator of inputs that are
// several files), into at most `parts` pieces.
inline std::vector<std::string_view> split_files(std::string_view data, std::size_t parts) {
  std::vector<std::string_view> out;
  constexpr std::string_view kSeparator = "\n#####\n";
  while (out.size() + 1 < parts) {
    const std::size_t at = data.find(kSeparator);
    if (at == std::string_view::npos) break;
    out.push_back(data.substr(0, at));
    data.remove_prefix(at + kSeparator.size());
  }
  out.push_back(data);
  out.resize(parts);
  return out;
}

}  // namespace zoo::fuzz
