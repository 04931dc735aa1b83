#pragma once
// zoo::Error: the one exception type of the framework. Its message is a
// single line (control characters and non-UTF-8 bytes escaped, zoo/text.h
// printable) that names the file, key or tensor at fault and what was
// expected; the `zoo` command prints it as is and exits 1.
#include <stdexcept>
#include <string>

namespace zoo {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
};

// A component refusing data that lacks what it reads (lane slots, lane
// maneuvers, road context: WindowSpec::require_*). Still an Error, one line;
// `zoo check` reports it as a layout the model does not take.
class UnsupportedData : public Error {
 public:
  using Error::Error;
  ~UnsupportedData() override;
};

}  // namespace zoo
