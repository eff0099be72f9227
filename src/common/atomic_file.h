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

/// Writes all of `contents` to `fd` (retrying short writes and EINTR). Throws
/// throw_os_error("PATH: cannot write") on failure; `path` only names the file.
void write_all(int fd, std::string_view contents, const std::string& path);

/// Whether the regular file at `path` holds exactly `contents`: false when it is
/// absent, unreadable, or anything but a regular file (a link is not followed; a FIFO
/// is opened non-blocking); a file of another size is not read.
bool file_holds_exactly(const std::string& path, std::string_view contents);

}  // namespace proofline
