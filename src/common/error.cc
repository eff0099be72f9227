#include "src/common/error.h"

#include <cerrno>
#include <cstring>

namespace proofline {

void throw_os_error(const std::string& message, int errnum) {
  const std::string text = message + ": " + std::strerror(errnum);
  switch (errnum) {
    case ENOENT:
    case ENOTDIR:
    case EISDIR:
    case ELOOP:
    case ENAMETOOLONG:
      throw InputError(text);
    default:
      throw EnvironmentError(text);
  }
}

}  // namespace proofline
