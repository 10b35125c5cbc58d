#pragma once
/// Crash-safe file output: write to a temporary file beside the target, then rename it
/// into place, so a reader (or a crash) never sees a half-written file.

#include <functional>
#include <string>

namespace mlt {

/// Calls `write(tmpPath)`, which must create and fully write the file `tmpPath`, then
/// flushes it to disk and renames it over `path` (an atomic replacement on POSIX: a
/// reader sees either the old file or the new one). `tmpPath` is in the same folder
/// as `path`, hidden (leading dot) and keeps the extension of `path`.
/// Throws: whatever `write` throws (the temporary file is removed first); InputError
/// naming `path` when `write` creates no file or the rename fails. Thread-safe for
/// distinct paths.
void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write);

/// The temporary name WriteFileAtomically uses for `path`: `<dir>/.<stem>.tmp-<pid>-<n>
/// <ext>`, unique within the process. Exposed for tests.
std::string AtomicTempPath(const std::string& path);

}  // namespace mlt
