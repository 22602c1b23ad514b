#include "adas/master/step_thread.h"

#include <chrono>

namespace adas::master {

namespace {

/// Spins up to 20 µs for `ready`, then sleeps on `word` until it changes from `seen`.
template <class Ready>
void spin_then_wait(const std::atomic<std::uint32_t>& word, std::uint32_t seen, Ready ready)
{
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(20);
    while (!ready()) {
        if (std::chrono::steady_clock::now() >= until) {
            while (!ready()) word.wait(seen, std::memory_order_acquire);
            return;
        }
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#else
        std::this_thread::yield();
#endif
    }
}

} // namespace

step_thread::step_thread(std::function<void()> job) : job_(std::move(job)), thread_([this] { loop(); }) {}

step_thread::~step_thread()
{
    if (!done()) {
        try {
            wait();
        } catch (...) { // a failed step was reported by the one who waited, or is moot now
        }
    }
    stop_.store(true, std::memory_order_release);
    posted_.fetch_add(1, std::memory_order_release);
    posted_.notify_one();
    thread_.join();
}

void step_thread::post()
{
    error_ = nullptr;
    posted_.fetch_add(1, std::memory_order_release);
    posted_.notify_one();
}

void step_thread::wait()
{
    const std::uint32_t target = posted_.load(std::memory_order_relaxed);
    // One job at a time: finished_ goes from target - 1 to target, nowhere else.
    spin_then_wait(finished_, target - 1, [&] { return finished_.load(std::memory_order_acquire) == target; });
    if (error_) std::rethrow_exception(error_);
}

void step_thread::loop()
{
    std::uint32_t seen = 0;
    for (;;) {
        spin_then_wait(posted_, seen, [&] { return posted_.load(std::memory_order_acquire) != seen; });
        seen = posted_.load(std::memory_order_acquire);
        if (stop_.load(std::memory_order_acquire)) return;
        try {
            job_();
        } catch (...) {
            error_ = std::current_exception();
        }
        finished_.store(seen, std::memory_order_release);
        finished_.notify_one();
    }
}

} // namespace adas::master
