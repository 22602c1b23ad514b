#pragma once
/// How the vECUs of a platform are mapped to host threads within a quantum: a strategy picked by name (QBox's
/// quantum keepers). Whatever the strategy, a vECU only touches its own state inside a quantum and everything
/// shared is exchanged at the boundary by the SystemC thread, so results are bit-identical for every strategy
/// and thread count (tests/vp/test_determinism.cpp).
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::vp {

class vecu;

/// Runs the vECUs through one quantum.
class sync_strategy {
public:
    virtual ~sync_strategy() = default;
    /// The name it is selected by ("single-thread", "per-vecu-threads", "adaptive").
    virtual std::string name() const = 0;
    /// Host threads used (including the caller's).
    virtual unsigned threads() const = 0;
    /// Runs every vECU until its local time reaches `end` and returns when all have; an exception thrown on a
    /// vECU's thread is rethrown here (the first in vECU order).
    virtual void run_quantum(const std::vector<vecu*>& vecus, sim_time end) = 0;

    /// The work at a quantum boundary, once every vECU has reached it: takes the boundary's time and returns where
    /// the next quantum ends, or nothing to hand control back to run_quanta()'s caller. It must not need the
    /// SystemC thread: it may run on whichever host thread finished its share of the quantum last.
    using boundary_step = std::function<std::optional<sim_time>(sim_time)>;
    /// Runs quanta until `step` returns nothing: the first ends at `end`, each later one where `step` said. `step`
    /// runs exactly once per quantum, after every vECU's part of it and before any of the next (the strategy's
    /// hand-off orders the memory). Saves the round trip to the caller's thread at every boundary. An exception
    /// from a vECU or from `step` ends the run and is rethrown here (a vECU's: no `step` for that quantum). The
    /// default runs run_quantum() and `step` in turn on the caller.
    virtual void run_quanta(const std::vector<vecu*>& vecus, sim_time end, const boundary_step& step);
};

/// Creates a strategy:
/// - "single-thread": every vECU in turn on the calling (SystemC) thread; no hand-off cost, best when the
///   vECUs are mostly idle.
/// - "per-vecu-threads": vECU i runs on host thread i mod `threads` (thread 0 is the caller); `threads` 0 means
///   one per vECU, at most the host's cores. The quantum barrier spins for `spin` before it blocks, because a
///   blocking wake-up on another core costs 20–35 µs on the machines we measured and a spinning one 0.2 µs.
/// - "adaptive": per-vecu-threads that measures each quantum's work and hand-off cost and runs the vECUs in
///   turn on the caller (workers asleep) while that is faster: one thread for all when the vECUs are mostly
///   idle, one per vECU when they are busy.
/// Throws adas::error for an unknown name.
std::unique_ptr<sync_strategy> make_sync_strategy(const std::string& name, unsigned vecus, unsigned threads = 0,
                                                  std::chrono::microseconds spin = std::chrono::microseconds{50});

/// The names make_sync_strategy() accepts.
std::vector<std::string> sync_strategy_names();

} // namespace adas::vp
