#pragma once
/// Collects the answers of asynchronous steps for every adapter instance of the process: one thread waiting in
/// epoll on the sockets of the instances whose step is pending. fmi2DoStep arms its socket (EPOLLONESHOT, a system
/// call, no thread wake-up); the tool's answer wakes the collector, which decodes it and calls stepFinished.
///
/// Why one thread and not one per instance: a per-instance reader must be woken by fmi2DoStep (a futex wake-up
/// that, on these 2-core VMs, competes with the tool for the other core) and then again by the socket; the shared
/// collector sleeps in epoll and is woken once, by the data. With four tools it also handles answers that arrive
/// together in one wake-up. Measured in bench/fip (docs/fip.md).
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace adas::fip::adapter {

class instance;

class step_collector {
public:
    using clock = std::chrono::steady_clock;

    /// The process's collector, started on first use; it stops when the last holder lets go.
    static std::shared_ptr<step_collector> acquire();
    ~step_collector(); ///< stops and joins the thread
    step_collector(const step_collector&) = delete;
    step_collector& operator=(const step_collector&) = delete;

    /// Watch `fd` of `who` until its pending step is collected or `deadline` passes; the collector then calls
    /// who->collect_step(false) (and again after more data if the answer is not complete) and, once done,
    /// who->notify_step_finished(). Throws adas::error when epoll refuses the socket.
    void watch(instance* who, int fd, clock::time_point deadline);
    /// Takes `who`'s socket out of epoll (before the socket is closed: its number may be reused).
    void unregister(instance* who);
    /// Stops watching `who` and waits until no call into it is running (call before destroying it).
    void forget(instance* who);

    /// The longest the collector sleeps before it looks at the deadlines again.
    static constexpr std::chrono::milliseconds max_sleep{100};

private:
    step_collector();
    void run();
    void arm(instance* who, int fd, bool first);

    struct entry {
        int fd = -1;
        clock::time_point deadline;
    };

    int epoll_fd_ = -1;
    int wake_fd_ = -1; ///< eventfd: stop
    std::mutex mutex_;
    std::condition_variable idle_;
    std::map<instance*, entry> watched_;
    std::map<instance*, int> registered_; ///< fd added to epoll per instance
    instance* in_call_ = nullptr;         ///< the instance the collector is calling into right now
    bool stop_ = false;
    std::thread thread_;
};

} // namespace adas::fip::adapter
