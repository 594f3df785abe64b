// Output files are written to a temporary file in the same folder, flushed and
// renamed over the target, so a reader never sees half a file.
#pragma once

#include <string>

namespace cellplan {

/// InputError naming `field` unless `path` is absent or a regular file: a device, a FIFO,
/// a socket, a folder or a symbolic link is never replaced (as root, `--out /dev/null`
/// would otherwise replace the system's /dev/null). Call it for every target before the
/// first is written.
void check_output_file(const std::string& path, const std::string& field);

/// Writes `content` to `path` atomically (check_output_file first, then a fresh
/// temporary file beside it, O_EXCL | O_NOFOLLOW, flushed and renamed). Throws
/// InputError for a target that is not a regular file, std::runtime_error on I/O failure.
void write_file_atomically(const std::string& path, const std::string& content, const std::string& field = "--out");

}  // namespace cellplan
