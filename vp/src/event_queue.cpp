#include "adas/vp/event_queue.h"

#include <algorithm>

namespace adas::vp {

timed_event::timed_event(event_queue& queue, std::string name, std::function<void(sim_time)> fire)
    : queue_(queue), name_(std::move(name)), fire_(std::move(fire))
{
    queue_.add(this);
}

timed_event::~timed_event() { queue_.remove(this); }

void timed_event::schedule(sim_time at)
{
    at_ = at;
    pending_ = true;
    queue_.scheduled(*this);
}

std::optional<sim_time> event_queue::next() const
{
    std::optional<sim_time> best;
    for (const auto* e : events_)
        if (e->pending_ && (!best || e->at_ < *best)) best = e->at_;
    return best;
}

void event_queue::run_due(sim_time now)
{
    for (;;) {
        timed_event* due = nullptr;
        for (auto* e : events_)
            if (e->pending_ && e->at_ <= now && (!due || e->at_ < due->at_)) due = e;
        if (!due) return;
        due->pending_ = false;
        due->fire_(due->at_);
    }
}

void event_queue::remove(timed_event* e) { events_.erase(std::remove(events_.begin(), events_.end(), e), events_.end()); }

void event_queue::scheduled(const timed_event& e)
{
    if (!on_earlier_) return;
    for (const auto* o : events_)
        if (o != &e && o->pending_ && o->at_ <= e.at_) return;
    on_earlier_(e.at_);
}

} // namespace adas::vp
