#pragma once
/// Master algorithms: the strategy that advances all due FMUs by one base step.
#include <cstddef>
#include <memory>
#include <string_view>

#include "adas/master/system.h"

namespace adas::master {

/// How Jacobi runs the steps of FMUs that step synchronously (docs/master.md, "Scheduling by cost"). Results do
/// not depend on it; only the wall time does.
enum class schedule {
    automatic,  ///< each FMU inline on the master's thread, unless its measured steps are long: then overlapped
    inline_all, ///< every step on the master's thread, one after another (asynchronous FMUs are waited for at once)
    overlapped, ///< every FMU on a thread of its own, all at once
};

/// "auto", "inline", "overlap" → the schedule; throws adas::error for another name.
schedule parse_schedule(std::string_view name);

/// Advances a system by one base step. Implementations: Jacobi (parallel) and Gauss-Seidel (sequential).
class algorithm {
public:
    virtual ~algorithm() = default;
    /// "jacobi" or "gauss-seidel".
    virtual std::string_view name() const = 0;
    /// Number of threads the algorithm steps FMUs on.
    virtual unsigned threads() const = 0;
    /// Steps every slave due at sys.step_index from sys.now over its step, then advances sys.now and
    /// sys.step_index by one base step and publishes the outputs valid at the new time.
    /// Throws adas::error naming the FMU, function and time of the first failure (lowest slave index).
    virtual void step(system_model& sys) = 0;
    /// How slave i's steps ran last: "inline", "overlapped" (a thread of the master) or "asynchronous" (the FMU's
    /// own, fmi2Pending).
    virtual std::string_view schedule_of(std::size_t) const { return "inline"; }
};

/// `name` is "jacobi" or "gauss-seidel"; threads = 0: one per core (Jacobi only; 1 runs everything inline).
/// Throws on an unknown name.
std::unique_ptr<algorithm> make_algorithm(std::string_view name, unsigned threads = 0,
                                          schedule how = schedule::automatic);

} // namespace adas::master
