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

/// Removes the temporary files of the WriteFileAtomically calls in progress. Only
/// unlink(2) on a fixed table: async-signal-safe, for a signal handler that ends the
/// process at once (a temporary file never outlives the process). At most 16 writes
/// in flight are tracked; more are written but not cleaned up this way.
void RemovePendingTempFiles() noexcept;

/// The temporary name WriteFileAtomically uses for `path`: `<dir>/.<stem>.tmp-<pid>-<n>
/// <ext>`, unique within the process. Exposed for tests.
std::string AtomicTempPath(const std::string& path);

}  // namespace mlt
