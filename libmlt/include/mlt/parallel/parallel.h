#pragma once
/// The renderer's only door to TBB. Work is split into items whose results do not
/// depend on which thread runs them, so images are the same for any thread count.

#include <cstdint>
#include <functional>
#include <memory>

namespace mlt {

/// Number of hardware threads.
int HardwareThreads();

/// Limits the number of threads for its lifetime (0 = all hardware threads) and runs
/// parallel loops inside that limit. Rendering threads get flush-to-zero and
/// denormals-are-zero set (Embree's requirement, and faster float code).
class ThreadPool {
public:
    explicit ThreadPool(int threads);
    ~ThreadPool();
    int Threads() const { return threads_; }
    /// Calls body(i) for every i in [0, n), each index once, in parallel, one index per
    /// task (items should be coarse: an image tile, a Markov chain). Exceptions thrown
    /// by body are rethrown here.
    void ParallelFor(int64_t n, const std::function<void(int64_t)>& body);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int threads_;
};

/// Sets flush-to-zero and denormals-are-zero for the calling thread.
void EnableFlushToZero();

}  // namespace mlt
