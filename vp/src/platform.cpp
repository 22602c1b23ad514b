#include "adas/vp/platform.h"

#include <chrono>
#include <limits>

#include "adas/core/error.h"
#include "adas/core/first_failure.h"
#include "adas/vp/kernel.h"

namespace adas::vp {

platform::platform(const platform_config& config) : config_(config)
{
    if (config_.vecus.empty()) throw error("platform has no vECUs");
    if (config_.quantum.count() <= 0) throw error("platform quantum must be positive");
    prepare_kernel();
    const bool several = config_.vecus.size() > 1;
    for (auto vc : config_.vecus) {
        if (several && vc.uart.console && vc.uart.console_prefix.empty()) vc.uart.console_prefix = vc.name + "| ";
        vecus_.push_back(std::make_unique<vecu>(vc.name.c_str(), vc));
        vecu_ptrs_.push_back(vecus_.back().get());
    }
    for (const auto& bc : config_.can) {
        for (const auto* b : bus_ptrs_)
            if (b->name() == bc.name) throw error("platform: CAN bus name '" + bc.name + "' is used twice");
        buses_.push_back(std::make_unique<can_bus>(bc.name, bc.bitrate));
        bus_ptrs_.push_back(buses_.back().get());
        if (!bc.trace.empty()) buses_.back()->trace_to(bc.trace);
    }
    for (auto* v : vecu_ptrs_) {
        const std::string& bus = v->config().can_bus_name;
        if (bus.empty() && bus_ptrs_.empty()) continue; // no CAN at all
        if (bus.empty()) bus_ptrs_.front()->attach(v->can0());
        else find_bus(bus).attach(v->can0());
    }
    strategy_ = make_sync_strategy(config_.strategy, static_cast<unsigned>(vecus_.size()), config_.threads, config_.spin);
    // Elaboration: resolves the socket bindings and maps memory into the CPUs (cpu::end_of_elaboration).
    sc_core::sc_start(sc_core::SC_ZERO_TIME);
    now_ = kernel_time();
    for (auto* v : vecu_ptrs_) v->begin_quantum(now_); // later quanta start where the previous one ended
}

platform::~platform()
{
    try {
        finish();
    } catch (...) {
    }
    strategy_.reset(); // join the workers before the vECUs go
}

bool platform::finished() const
{
    for (const auto* v : vecu_ptrs_)
        if (v->state() == vecu_state::running) return false;
    return true;
}

vecu& platform::find(const std::string& name) const
{
    for (auto* v : vecu_ptrs_)
        if (v->name() == name) return *v;
    throw error("platform has no vECU named '" + name + "'");
}

can_bus& platform::find_bus(const std::string& name) const
{
    for (auto* b : bus_ptrs_)
        if (b->name() == name) return *b;
    std::string names;
    for (const auto* b : bus_ptrs_) names += (names.empty() ? "" : ", ") + b->name();
    throw error("platform has no CAN bus named '" + name + "' (it has: " + (names.empty() ? "none" : names) +
                "; declare it under \"can\" in the platform file)");
}

void platform::run_until(sim_time t)
{
    const auto wall0 = std::chrono::steady_clock::now();
    const auto q = config_.quantum.count();
    // Boundaries sit at multiples of the quantum, so how a caller slices run_until() does not move them.
    const auto next_end = [&](sim_time now) {
        const sim_time end{sim_duration{(now.time_since_epoch().count() / q + 1) * q}};
        return end > t ? t : end;
    };
    // The boundary without SystemC: the CAN buses exchange their frames, then outputs are flushed in vECU order.
    // The strategy runs it on whichever thread ended the quantum last; the hooks need this thread, so with hooks
    // every quantum comes back here.
    const sync_strategy::boundary_step boundary = [&](sim_time end) -> std::optional<sim_time> {
        now_ = end;
        ++quanta_;
        for (auto* b : bus_ptrs_) b->exchange(now_);
        for (auto* v : vecu_ptrs_) v->end_quantum();
        if (!hooks_.empty() || now_ >= t || finished() || stop_requested_.load()) return std::nullopt;
        return next_end(now_);
    };
    while (now_ < t && !finished() && !stop_requested_.load()) {
        strategy_->run_quanta(vecu_ptrs_, next_end(now_), boundary);
        if (!hooks_.empty()) {
            sync_kernel(); // a coupling sees the kernel at the boundary
            for (auto& h : hooks_) h(now_);
        }
    }
    sync_kernel();
    wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

void platform::sync_kernel()
{
    // Nothing in the platform is a SystemC process (the models are thread-confined and take time from the
    // annotated delay), so the kernel only has to show the platform's time whenever someone can look: before the
    // boundary hooks and when run_until() returns. One sc_start per quantum cost ≈ 0.1–0.2 µs of a 100 µs
    // quantum's ≈ 6 µs hand-off.
    const sim_time k = kernel_time();
    if (now_ > k) sc_core::sc_start(to_sc_time(now_ - k));
}

void platform::run(std::optional<sim_time> limit)
{
    // Without a limit: in slices, so that finished() and stop requests are seen at every boundary anyway.
    const sim_time forever{sim_duration{std::numeric_limits<std::int64_t>::max() / 2}};
    run_until(limit.value_or(forever));
}

void platform::finish()
{
    if (finished_output_) return;
    finished_output_ = true;
    // Every vECU and bus flushes what it has even if another one's file failed; the first failure is thrown.
    first_failure failure;
    for (auto* v : vecu_ptrs_) failure.run([v] { v->finish(); });
    for (auto* b : bus_ptrs_) failure.run([b] { b->flush(); });
    failure.rethrow();
}

} // namespace adas::vp
