#include "adas/master/thread_pool.h"

namespace adas::master {

namespace {
inline void cpu_relax()
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
}
} // namespace

worker_pool::worker_pool(unsigned threads, std::chrono::microseconds spin) : spin_(spin)
{
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    workers_.reserve(threads - 1);
    for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

worker_pool::~worker_pool()
{
    stop_.store(true);
    generation_.fetch_add(1);
    generation_.notify_all();
    for (auto& w : workers_) w.join();
}

void worker_pool::drain()
{
    const auto& task = *task_;
    for (std::size_t i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) {
        task(i);
        done_.fetch_add(1, std::memory_order_acq_rel);
    }
}

void worker_pool::run(std::size_t count, const std::function<void(std::size_t)>& task)
{
    if (count == 0) return;
    if (workers_.empty() || count == 1) {
        for (std::size_t i = 0; i < count; ++i) task(i);
        return;
    }
    task_ = &task;
    count_ = count;
    done_.store(0);
    next_.store(0);
    const std::uint64_t g = generation_.load() + 1;
    open_.store(g);
    generation_.store(g);
    generation_.notify_all();
    drain();
    // The caller spins: the batch is short and a blocking wake-up would cost more than the wait.
    while (done_.load(std::memory_order_acquire) != count) cpu_relax();
    // Close the batch, then wait for the workers that entered it to leave (they find no task left). Sleeping
    // workers are not waited for: a worker enters only after seeing the batch still open.
    open_.store(0);
    while (busy_.load() != 0) cpu_relax();
}

void worker_pool::worker_loop()
{
    std::uint64_t seen = 0;
    for (;;) {
        // Spin a little for the next batch, then block on the generation counter.
        auto deadline = std::chrono::steady_clock::now() + spin_;
        std::uint64_t g = generation_.load(std::memory_order_acquire);
        while (g == seen && std::chrono::steady_clock::now() < deadline) {
            for (int i = 0; i < 64; ++i) cpu_relax();
            g = generation_.load(std::memory_order_acquire);
        }
        while (g == seen) {
            generation_.wait(seen, std::memory_order_acquire);
            g = generation_.load(std::memory_order_acquire);
        }
        seen = g;
        if (stop_.load()) return;
        busy_.fetch_add(1);
        if (open_.load() == g) drain();
        busy_.fetch_sub(1);
    }
}

} // namespace adas::master
