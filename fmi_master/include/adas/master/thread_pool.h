#pragma once
/// A fixed pool of worker threads that runs one batch of indexed tasks at a time, the caller taking part.
/// Workers spin briefly before blocking: on these machines waking a thread on the other core costs ≈ 20–35 µs,
/// while a spinning hand-off costs well under a microsecond (DESIGN §8).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

namespace adas::master {

/// Runs batches of tasks `task(i)` for i in [0, count) on `threads` threads (the caller is one of them).
class worker_pool {
public:
    /// `threads` = 0 means one per core. `spin` is how long an idle worker polls before it blocks.
    explicit worker_pool(unsigned threads = 0, std::chrono::microseconds spin = std::chrono::microseconds{50});
    ~worker_pool();
    worker_pool(const worker_pool&) = delete;
    worker_pool& operator=(const worker_pool&) = delete;

    /// Number of threads taking part in a batch, the caller included.
    unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }

    /// Runs task(0) … task(count-1), returns when all are done. Tasks must not throw (catch inside).
    void run(std::size_t count, const std::function<void(std::size_t)>& task);

private:
    void worker_loop();
    void drain();

    std::vector<std::thread> workers_;
    std::chrono::microseconds spin_;
    const std::function<void(std::size_t)>* task_ = nullptr;
    std::size_t count_ = 0;
    std::atomic<std::uint64_t> generation_{0}; ///< bumped per batch; workers wait on it
    std::atomic<std::size_t> next_{0};         ///< next task index to take
    std::atomic<std::size_t> done_{0};         ///< tasks finished in this batch
    std::atomic<std::uint64_t> open_{0};       ///< generation of the open batch, 0 when none is open
    std::atomic<unsigned> busy_{0};            ///< workers inside a batch right now
    std::atomic<bool> stop_{false};
};

} // namespace adas::master
