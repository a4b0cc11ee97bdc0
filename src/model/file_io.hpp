// Whole-file reading and writing shared by every reader and writer of the library. Private to
// the library (not installed).
#pragma once

#include <string>

namespace uavrelay::file_io {

// The whole file as bytes. Throws InputError naming `path` when it cannot be opened, is a
// folder, or fails while reading.
std::string read_text_file(const std::string& path);

// Writes `text` to `path` through a temporary file in the same folder and a rename, so that a
// reader (or a restart after a kill, or a full disk) sees the old file or the whole new one,
// never half of it. `sync`: fsync before the rename. Throws IoError naming the path. A
// device or pipe (/dev/stdout) is written in place.
void write_file_atomic(const std::string& path, const std::string& text, bool sync = false);

// True when `a` and `b` name the same existing file (same device and inode), e.g. an output
// path that would overwrite an input.
bool same_file(const std::string& a, const std::string& b);

}  // namespace uavrelay::file_io
