#include "mlt/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "mlt/core/error.h"

namespace mlt {

namespace fs = std::filesystem;

namespace {

/// fsync() of a file or folder, so that the rename never overtakes the data after a
/// power loss. Best effort: a failure here is not reported.
void SyncToDisk(const fs::path& p) {
    int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

void RemoveQuietly(const fs::path& p) {
    std::error_code ec;
    fs::remove(p, ec);
}

/// The temporary files being written, for RemovePendingTempFiles: a slot is claimed
/// (taken), its path copied, then published (ready); a signal handler reads only
/// published slots.
struct PendingSlot {
    std::atomic<bool> taken{false}, ready{false};
    char path[4096];
};
PendingSlot gPending[16];

/// Tracks one temporary file for the lifetime of the object.
class PendingTemp {
public:
    explicit PendingTemp(const std::string& path) {
        if (path.size() >= sizeof gPending[0].path) return;
        for (PendingSlot& s : gPending) {
            bool expected = false;
            if (!s.taken.compare_exchange_strong(expected, true)) continue;
            std::memcpy(s.path, path.c_str(), path.size() + 1);
            s.ready.store(true, std::memory_order_release);
            slot_ = &s;
            return;
        }
    }
    ~PendingTemp() {
        if (!slot_) return;
        slot_->ready.store(false, std::memory_order_release);
        slot_->taken.store(false, std::memory_order_release);
    }
    PendingTemp(const PendingTemp&) = delete;
    PendingTemp& operator=(const PendingTemp&) = delete;

private:
    PendingSlot* slot_ = nullptr;
};

}  // namespace

void RemovePendingTempFiles() noexcept {
    for (PendingSlot& s : gPending)
        if (s.ready.load(std::memory_order_acquire)) ::unlink(s.path);
}

std::string AtomicTempPath(const std::string& path) {
    static std::atomic<unsigned long> counter{0};
    fs::path target(path);
    std::string name = "." + target.stem().string() + ".tmp-" +
                       std::to_string(::getpid()) + "-" + std::to_string(counter++) +
                       target.extension().string();
    return (target.parent_path() / name).string();
}

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write) {
    std::error_code ec;
    const fs::path dir = fs::path(path).parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec))
        throw InputError(path, "", "the folder " + dir.string() + " does not exist");
    const fs::path tmp = AtomicTempPath(path);
    PendingTemp pending(tmp.string());
    try {
        write(tmp.string());
    } catch (...) {
        RemoveQuietly(tmp);
        throw;
    }
    if (!fs::is_regular_file(tmp, ec)) {
        RemoveQuietly(tmp);
        throw InputError(path, "", "the writer produced no file");
    }
    SyncToDisk(tmp);
    fs::rename(tmp, path, ec);
    if (ec) {
        RemoveQuietly(tmp);
        throw InputError(path, "", "cannot replace the file: " + ec.message());
    }
    SyncToDisk(dir.empty() ? fs::path(".") : dir);
}

}  // namespace mlt
