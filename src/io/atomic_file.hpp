// Atomic replacement of output files (summary.json, CSV tables, VTP snapshots).
//
// A run can be killed at any moment (Ctrl-C, batch-system time limit); readers such as
// ParaView or a post-processing script must then see either the previous complete file or
// the new complete file, never a truncated one. The contents go to a temporary file in the
// target's own directory (so the final rename stays on one file system, where POSIX rename
// is atomic) and only a fully written, closed file is renamed onto the target.
#pragma once

#include <filesystem>
#include <string>

namespace dustwake::io {

/// Writes `contents` to `path`, replacing any existing file atomically. Parent directories
/// are created as needed. The temporary file is named `.<filename>.tmp.<pid>.<n>` in the
/// same directory. On any failure the temporary file is removed and std::runtime_error is
/// thrown with a message naming `path`; the previous file at `path`, if any, is untouched.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace dustwake::io
