#pragma once
// Helpers shared by the core tests.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include <zoo/error.h>

namespace zoo::test {

// The message of the zoo::Error that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const zoo::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// The bytes of `file` ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh folder under the test temp dir, removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "zoo-test-XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::filesystem::path p = path / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

// A report without its "Wall time" section: the minutes differ from run to
// run (a busy machine rounds 0.04 minutes of training up to 0.1), so tests
// that compare whole reports compare the rest.
inline std::string without_wall_time(const std::string& report) {
  const auto begin = report.find("## Wall time");
  if (begin == std::string::npos) return report;
  const auto end = report.find("\n## ", begin);
  return report.substr(0, begin) + (end == std::string::npos ? "" : report.substr(end + 1));
}

}  // namespace zoo::test
