#pragma once
/// Master algorithms: the strategy that advances all due FMUs by one base step.
#include <memory>
#include <string_view>

#include "adas/master/system.h"

namespace adas::master {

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
};

/// `name` is "jacobi" or "gauss-seidel"; threads = 0: one per core (Jacobi only). Throws on an unknown name.
std::unique_ptr<algorithm> make_algorithm(std::string_view name, unsigned threads = 0);

} // namespace adas::master
