#include "zoo/error.h"

namespace zoo {

Error::Error(const std::string& message) : std::runtime_error(message) {}
Error::~Error() = default;

}  // namespace zoo
