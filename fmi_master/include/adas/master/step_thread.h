#pragma once
/// One thread that runs one FMU's steps while the master does the rest (Jacobi's overlapped schedule). Always the
/// same thread for the same FMU, so a tool loaded into the master's process sees one thread per step, as its own
/// process would. The hand-off spins briefly before it blocks: a step that ends within microseconds costs no
/// wake-up (≈ 35 µs across cores on the target machines, DESIGN §8).
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <thread>

namespace adas::master {

class step_thread {
public:
    /// `job` is what post() runs; it is given once so that a step allocates nothing.
    explicit step_thread(std::function<void()> job);
    /// Waits for a running job, then ends the thread.
    ~step_thread();
    step_thread(const step_thread&) = delete;
    step_thread& operator=(const step_thread&) = delete;

    /// Starts the job on the thread. Precondition: the last one was waited for.
    void post();
    /// Waits until the job has run; rethrows what it threw.
    void wait();
    /// The job has run (wait() returns at once).
    bool done() const noexcept { return finished_.load(std::memory_order_acquire) == posted_.load(std::memory_order_relaxed); }

private:
    void loop();

    std::function<void()> job_;
    std::exception_ptr error_;
    std::atomic<std::uint32_t> posted_{0};
    std::atomic<std::uint32_t> finished_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

} // namespace adas::master
