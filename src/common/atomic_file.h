#pragma once
// Output files that are either whole or absent.

#include <string>
#include <string_view>

namespace proofline {

/// Writes `contents` to a temporary file beside `path`, flushes it to disk and
/// renames it over `path`. A crash or error leaves either the old file or none,
/// never a half-written one. Throws naming the path on failure: InputError when the
/// directory is not there, EnvironmentError when the system refuses (throw_os_error).
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace proofline
