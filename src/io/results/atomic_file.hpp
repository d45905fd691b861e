// Atomic file output: write to a temporary file beside the target, rename at the
// end. A writer that fails (or throws) leaves nothing at the target path.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace mvfit::io {

// Calls write(tmp_path) with a fresh temporary path in path's folder, then
// renames it to path. On any failure the temporary file is removed and
// mvfit::Error(io, "<path>: <reason>") is thrown (or write's own Error is rethrown).
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

// A spool for a file written at the end: an unlinked temporary file opened
// "w+b" in path's folder (on its disk, not in a RAM-backed /tmp; nothing is
// left behind whatever happens). Errc::io naming path if it cannot be made.
std::FILE* spool_beside(const std::string& path);

// Creates the parent folder check: throws Error(io) naming path if its folder
// does not exist or is not writable.
void check_parent_writable(const std::string& path);

}  // namespace mvfit::io
