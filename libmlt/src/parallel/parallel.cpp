#include "mlt/parallel/parallel.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <thread>

namespace mlt {

int HardwareThreads() {
    unsigned n = std::thread::hardware_concurrency();
    return n ? int(n) : 1;
}

void EnableFlushToZero() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

struct ThreadPool::Impl {
    explicit Impl(int n)
        : control(tbb::global_control::max_allowed_parallelism, size_t(n)), arena(n) {}
    tbb::global_control control;
    tbb::task_arena arena;
};

ThreadPool::ThreadPool(int threads)
    : threads_(threads > 0 ? threads : HardwareThreads()) {
    impl_ = std::make_unique<Impl>(threads_);
}

ThreadPool::~ThreadPool() = default;

void ThreadPool::ParallelFor(int64_t n, const std::function<void(int64_t)>& body) {
    impl_->arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<int64_t>(0, n, 1),
            [&](const tbb::blocked_range<int64_t>& r) {
                EnableFlushToZero();
                for (int64_t i = r.begin(); i != r.end(); ++i) body(i);
            },
            tbb::simple_partitioner());
    });
}

}  // namespace mlt
