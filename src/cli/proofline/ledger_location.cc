#include "src/cli/proofline/ledger_location.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "src/ledger/signing.h"

namespace proofline::cli {
namespace {

constexpr const char* kLedgerName = "proofline.db";

bool exists(const std::filesystem::path& path, struct stat* info) {
  return ::stat(path.c_str(), info) == 0;
}

// The nearest proofline.db at or above `start` (rule 4), or "".
std::string search_upward(const std::filesystem::path& start) {
  struct stat start_info {};
  if (!exists(start, &start_info)) return "";
  std::filesystem::path directory = start;
  while (true) {
    struct stat info {};
    if (!exists(directory, &info) || info.st_dev != start_info.st_dev) return "";
    const std::filesystem::path candidate = directory / kLedgerName;
    struct stat ledger {};
    if (exists(candidate, &ledger) && S_ISREG(ledger.st_mode)) return candidate.string();
    struct stat git {};
    if (exists(directory / ".git", &git)) return "";  // the top of a repository
    if (!directory.has_parent_path() || directory.parent_path() == directory) return "";
    directory = directory.parent_path();
  }
}

}  // namespace

ProgramEnvironment read_program_environment() {
  ProgramEnvironment environment;
  if (const char* value = std::getenv("PROOFLINE_LEDGER")) environment.ledger_variable = value;
  if (const char* value = std::getenv("PROOFLINE_KEY")) environment.key_variable = value;
  std::error_code error;
  environment.working_directory = std::filesystem::current_path(error).string();
  return environment;
}

ProgramEnvironment& program_environment() {
  static ProgramEnvironment environment;
  return environment;
}

std::string key_path(const std::string& ledger_path, const std::string& flag,
                     const ProgramEnvironment& environment) {
  return ledger::key_path_for(ledger_path, flag, environment.key_variable);
}

LedgerLocation locate_ledger(const std::string& flag, const ProgramEnvironment& environment) {
  if (!flag.empty()) return {flag, LedgerSource::kCommandFlag};
  if (!environment.global_ledger.empty())
    return {environment.global_ledger, LedgerSource::kGlobalFlag};
  if (!environment.ledger_variable.empty())
    return {environment.ledger_variable, LedgerSource::kVariable};
  if (!environment.working_directory.empty()) {
    const std::string found = search_upward(environment.working_directory);
    const std::filesystem::path here = std::filesystem::path(environment.working_directory);
    if (!found.empty() && std::filesystem::path(found).parent_path() != here)
      return {found, LedgerSource::kFoundAbove};
  }
  return {kLedgerName, LedgerSource::kWorkingDirectory};
}

std::string ledger_path(const std::string& flag) { return locate_ledger(flag).path; }

void say_which_ledger(const LedgerLocation& location) {
  if (location.source != LedgerSource::kFoundAbove) return;
  std::cerr << "proofline: using the ledger " << location.path
            << " (found above the working directory; --ledger or $PROOFLINE_LEDGER choose "
               "another)\n";
}

}  // namespace proofline::cli
