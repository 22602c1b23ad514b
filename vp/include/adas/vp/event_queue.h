#pragma once
/// A vECU's own queue of timed events (timer expiries). Thread-confined: only the vECU's CPU thread uses it,
/// so it needs no lock and no SystemC kernel.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::vp {

class event_queue;

/// One event a model can schedule at an absolute simulated time; it fires at most once per schedule().
class timed_event {
public:
    /// `fire` gets the time the event was scheduled for (not the possibly later time it is noticed at).
    timed_event(event_queue& queue, std::string name, std::function<void(sim_time)> fire);
    ~timed_event();
    timed_event(const timed_event&) = delete;
    timed_event& operator=(const timed_event&) = delete;

    /// (Re)schedules the event at `at`, replacing an earlier schedule.
    void schedule(sim_time at);
    /// Unschedules the event.
    void cancel() { pending_ = false; }
    /// True while scheduled.
    bool pending() const { return pending_; }
    /// The scheduled time (valid while pending).
    sim_time time() const { return at_; }
    /// For messages.
    const std::string& name() const { return name_; }

private:
    friend class event_queue;
    event_queue& queue_;
    std::string name_;
    std::function<void(sim_time)> fire_;
    sim_time at_{};
    bool pending_ = false;
};

/// The events of one vECU. Ties fire in registration order, so runs are reproducible.
class event_queue {
public:
    /// The earliest pending event time, if any.
    std::optional<sim_time> next() const;
    /// Fires, in time order, every event due at or before `now` (including ones scheduled by handlers).
    void run_due(sim_time now);
    /// Called when a schedule() makes the earliest event earlier (the CPU then shortens its budget).
    void on_earlier_event(std::function<void(sim_time)> cb) { on_earlier_ = std::move(cb); }

private:
    friend class timed_event;
    void add(timed_event* e) { events_.push_back(e); }
    void remove(timed_event* e);
    void scheduled(const timed_event& e);
    std::vector<timed_event*> events_;
    std::function<void(sim_time)> on_earlier_;
};

} // namespace adas::vp
