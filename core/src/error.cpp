#include "zoo/error.h"

#include "zoo/text.h"

namespace zoo {

// Always one line: a value quoted from a damaged file may hold a newline,
// a control character or bytes that are not UTF-8 (found by fuzzing).
Error::Error(const std::string& message) : std::runtime_error(printable(message)) {}
Error::~Error() = default;
UnsupportedData::~UnsupportedData() = default;

}  // namespace zoo
