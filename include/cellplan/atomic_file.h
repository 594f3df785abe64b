// Output files are written to a temporary file in the same folder, flushed and
// renamed over the target, so a reader never sees half a file.
#pragma once

#include <string>

namespace cellplan {

/// Writes `content` to `path` atomically. Throws std::runtime_error on I/O failure.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace cellplan
