#pragma once
/// A virtual platform of N vECUs driven by the SystemC thread in quanta (docs/vp.md). Each quantum: every vECU
/// runs (on the threads its sync strategy gives it) until its local time reaches the boundary; then, on the thread
/// that finished last, the CAN buses exchange their frames (can.h) and outputs are flushed in vECU order; then, if
/// there are boundary hooks (where a tool coupling exchanges signals), the SystemC kernel advances to the boundary
/// and the hooks run on the SystemC thread. run_until() stops exactly at the requested time, so an FMU/FIP tool can
/// step the platform.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"
#include "adas/vp/can.h"
#include "adas/vp/platform_config.h"
#include "adas/vp/sync_strategy.h"
#include "adas/vp/vecu.h"

namespace adas::vp {

/// The platform.
class platform {
public:
    /// Builds and elaborates the vECUs and loads their firmware. Creates a fresh SystemC context if the current
    /// one was used before (one platform at a time per process).
    explicit platform(const platform_config& config);
    ~platform();
    platform(const platform&) = delete;
    platform& operator=(const platform&) = delete;

    /// Runs until simulated time `t` (the last quantum is shortened to end there), or until no vECU is running
    /// any more, or request_stop().
    void run_until(sim_time t);
    /// Runs until every vECU has stopped (or `limit`, or request_stop()).
    void run(std::optional<sim_time> limit = std::nullopt);
    /// Asks the run to stop at the next quantum boundary. Any thread (e.g. a signal handler).
    void request_stop() { stop_requested_.store(true); }
    /// True after request_stop().
    bool stop_requested() const { return stop_requested_.load(); }

    /// A function the SystemC thread calls at every quantum boundary with the boundary's time.
    using boundary_hook = std::function<void(sim_time)>;
    void on_quantum_boundary(boundary_hook hook) { hooks_.push_back(std::move(hook)); }

    /// Current simulated time (the last boundary).
    sim_time time() const { return now_; }
    /// True when no vECU is running (all exited, faulted or were killed).
    bool finished() const;
    /// The synchronisation quantum.
    sim_duration quantum() const { return config_.quantum; }
    /// The thread mapping in use.
    const sync_strategy& strategy() const { return *strategy_; }
    /// The configuration it was built from.
    const platform_config& config() const { return config_; }
    /// Wall time spent in run_until(), in seconds.
    double wall_seconds() const { return wall_s_; }
    /// Quanta run so far.
    std::uint64_t quanta() const { return quanta_; }

    /// The vECUs in platform-file order (the order of every exchange).
    const std::vector<vecu*>& vecus() const { return vecu_ptrs_; }
    /// The vECU named `name`; throws if there is none.
    vecu& find(const std::string& name) const;
    /// The CAN buses in platform-file order (attach a tool's node before the run).
    const std::vector<can_bus*>& can_buses() const { return bus_ptrs_; }
    /// The CAN bus named `name`; throws if there is none.
    can_bus& find_bus(const std::string& name) const;
    /// Flushes outputs still buffered (also done by the destructor).
    void finish();

private:
    /// Advances the SystemC kernel to the platform's time (it lags behind between boundary hooks).
    void sync_kernel();

    platform_config config_;
    std::vector<std::unique_ptr<vecu>> vecus_;
    std::vector<vecu*> vecu_ptrs_;
    std::vector<std::unique_ptr<can_bus>> buses_;
    std::vector<can_bus*> bus_ptrs_;
    std::unique_ptr<sync_strategy> strategy_;
    std::vector<boundary_hook> hooks_;
    sim_time now_{};
    std::atomic<bool> stop_requested_{false};
    double wall_s_ = 0;
    std::uint64_t quanta_ = 0;
    bool finished_output_ = false;
};

} // namespace adas::vp
