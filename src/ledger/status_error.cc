#include "src/ledger/status_error.h"

#include <stdexcept>

namespace proofline::ledger {

void throw_error(const Status& status, const std::string& prefix) {
  const std::string message = prefix + status.message();
  switch (status.code()) {
    case Status::Code::kCorruption:
      throw Error(kExitNegative, message);
    case Status::Code::kNotFound:
    case Status::Code::kInvalidArgument:
    case Status::Code::kNotSupported:
      throw InputError(message);
    case Status::Code::kIoError:
    case Status::Code::kConflict:
      throw EnvironmentError(message);
    case Status::Code::kOk:
      break;
  }
  throw std::logic_error("throw_error() called with " + status.to_string());
}

void throw_unless_ok(const Status& status) {
  if (!status.ok()) throw_error(status);
}

}  // namespace proofline::ledger
