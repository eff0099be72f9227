#pragma once
// A failed Status carried as an exception through code that has no Status to
// return (the run loop's per-job callbacks, the claim registry's loaders), so that
// the ledger's own code (kIoError: the environment; kConflict: another writer;
// kCorruption: a damaged file) reaches the program's edge unchanged. The program
// turns it into an exit status in one place (proofline's: cli::fail()).

#include <stdexcept>
#include <utility>

#include "src/ledger/ledger.h"

namespace proofline::ledger {

class StatusError : public std::runtime_error {
 public:
  /// `status` must not be OK. what() is its message.
  explicit StatusError(Status status)
      : std::runtime_error(status.message()), status_(std::move(status)) {}
  const Status& status() const { return status_; }

 private:
  Status status_;
};

}  // namespace proofline::ledger
