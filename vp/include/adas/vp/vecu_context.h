#pragma once
/// What the thread-confined models of one vECU share: its name, the time base of the current quantum,
/// its event queue and a buffered log. The SystemC thread flushes the log at quantum boundaries in a fixed
/// vECU order, so stderr reads the same whatever the host thread count.
#include <string>
#include <string_view>

#include <systemc>

#include "adas/core/time.h"
#include "adas/vp/event_queue.h"
#include "adas/vp/kernel.h"

namespace adas::vp {

/// Shared services of one vECU's models.
class vecu_context {
public:
    explicit vecu_context(std::string name) : name_(std::move(name)) {}
    vecu_context(const vecu_context&) = delete;
    vecu_context& operator=(const vecu_context&) = delete;

    const std::string& name() const { return name_; }

    /// Simulated time at the start of the current quantum; a TLM delay is relative to it.
    sim_time quantum_start() const { return quantum_start_; }
    void set_quantum_start(sim_time t) { quantum_start_ = t; }
    /// Absolute time of a transaction annotated with `delay`.
    sim_time time_of(const sc_core::sc_time& delay) const { return quantum_start_ + to_sim_duration(delay); }
    /// The TLM delay that stands for absolute time `t`.
    sc_core::sc_time delay_of(sim_time t) const { return to_sc_time(t - quantum_start_); }

    event_queue& events() { return events_; }

    /// Appends "[t] <vecu>.<who>: <severity>: <message>" to the buffered log.
    void log(std::string_view severity, std::string_view who, std::string_view message, sim_time at);
    /// The buffered log since the last call (empty if nothing was logged).
    std::string take_log();
    /// True when take_log() would return something.
    bool has_log() const { return !pending_log_.empty(); }
    /// Everything logged so far (also what take_log() already returned); for tests.
    const std::string& log_history() const { return history_; }

private:
    std::string name_;
    sim_time quantum_start_{};
    event_queue events_;
    std::string pending_log_;
    std::string history_;
};

/// "1.234567 ms"-style rendering of a simulated time for messages.
std::string format_time(sim_time t);

} // namespace adas::vp
