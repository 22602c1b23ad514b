#include "step_collector.h"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <vector>

#include "adapter_instance.h"
#include "adas/core/error.h"

namespace adas::fip::adapter {

namespace {
std::mutex registry_mutex;
std::weak_ptr<step_collector> registry;
} // namespace

std::shared_ptr<step_collector> step_collector::acquire()
{
    std::lock_guard lock(registry_mutex);
    if (auto c = registry.lock()) return c;
    std::shared_ptr<step_collector> c(new step_collector());
    registry = c;
    return c;
}

step_collector::step_collector()
{
    epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
    if (epoll_fd_ < 0) throw_system_error("FIP adapter: cannot create the step collector's epoll instance", errno);
    wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (wake_fd_ < 0) {
        const int err = errno;
        ::close(epoll_fd_);
        throw_system_error("FIP adapter: cannot create the step collector's eventfd", err);
    }
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.ptr = nullptr; // nullptr = the stop signal
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);
    thread_ = std::thread([this] { run(); });
}

step_collector::~step_collector()
{
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] auto n = ::write(wake_fd_, &one, sizeof one);
    if (thread_.get_id() == std::this_thread::get_id()) thread_.detach(); // freed from within stepFinished
    else if (thread_.joinable()) thread_.join();
    ::close(wake_fd_);
    ::close(epoll_fd_);
}

void step_collector::arm(instance* who, int fd, bool first)
{
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
    ev.data.ptr = who;
    // Level-triggered at arming time: an answer that is already there fires at once.
    if (::epoll_ctl(epoll_fd_, first ? EPOLL_CTL_ADD : EPOLL_CTL_MOD, fd, &ev) != 0)
        throw error(std::string("FIP adapter: epoll_ctl on the tool's socket failed: ") + std::strerror(errno));
}

void step_collector::watch(instance* who, int fd, clock::time_point deadline)
{
    std::lock_guard lock(mutex_);
    auto reg = registered_.find(who);
    const bool first = reg == registered_.end();
    watched_[who] = {fd, deadline};
    arm(who, fd, first);
    registered_[who] = fd;
    // No wake-up for the deadline: the collector looks at the deadlines at least every max_sleep (time-outs are
    // seconds; waking the collector per step would cost what it exists to save).
}

void step_collector::unregister(instance* who)
{
    std::lock_guard lock(mutex_);
    if (auto reg = registered_.find(who); reg != registered_.end()) {
        ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, reg->second, nullptr);
        registered_.erase(reg);
    }
}

void step_collector::forget(instance* who)
{
    std::unique_lock lock(mutex_);
    watched_.erase(who);
    if (auto reg = registered_.find(who); reg != registered_.end()) {
        ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, reg->second, nullptr); // fails harmlessly for a closed socket
        registered_.erase(reg);
    }
    if (std::this_thread::get_id() != thread_.get_id()) idle_.wait(lock, [&] { return in_call_ != who; });
}

void step_collector::run()
{
    std::vector<epoll_event> events(16);
    std::vector<instance*> due;
    std::unique_lock lock(mutex_);
    while (!stop_) {
        // Sleep until data arrives, the nearest deadline passes, or max_sleep has gone by.
        long long timeout_ms = max_sleep.count();
        const auto now = clock::now();
        for (const auto& [who, e] : watched_) {
            const long long left = std::chrono::duration_cast<std::chrono::milliseconds>(e.deadline - now).count() + 1;
            timeout_ms = std::min(timeout_ms, std::max(0LL, left));
        }
        lock.unlock();
        // No spinning here: measured, polling for the next answers did not beat sleeping on two cores, where a
        // spinning collector takes the CPU a tool needs (docs/fip.md, "Benchmark").
        const int n =
            ::epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()), static_cast<int>(timeout_ms));
        lock.lock();
        if (stop_) break;
        due.clear();
        for (int i = 0; i < n; ++i) {
            if (!events[static_cast<std::size_t>(i)].data.ptr) {
                std::uint64_t drained;
                [[maybe_unused]] auto r = ::read(wake_fd_, &drained, sizeof drained);
                continue;
            }
            due.push_back(static_cast<instance*>(events[static_cast<std::size_t>(i)].data.ptr));
        }
        const auto later = clock::now();
        for (const auto& [who, e] : watched_)
            if (e.deadline <= later) due.push_back(who);

        for (instance* who : due) {
            auto it = watched_.find(who);
            if (it == watched_.end()) continue; // forgotten meanwhile, or already handled in this round
            const int fd = it->second.fd;
            in_call_ = who; // forget(who) waits while this is set
            lock.unlock();
            // collect_step() reads what is there (a time-out past the deadline); it never blocks or throws.
            const bool done = who->collect_step(false);
            lock.lock();
            if (!done) {
                try {
                    arm(who, fd, false); // a partial answer: wait for the rest
                } catch (const std::exception&) {
                    // cannot happen while the socket is open; should it, the deadline still ends the step
                }
            } else {
                // Done with this step before the importer hears of it: once notified it may start the next step,
                // whose watch() must not be undone here.
                watched_.erase(who);
                lock.unlock();
                who->notify_step_finished();
                lock.lock();
            }
            in_call_ = nullptr;
            idle_.notify_all();
        }
    }
}

} // namespace adas::fip::adapter
