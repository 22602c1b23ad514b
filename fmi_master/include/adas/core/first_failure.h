#pragma once
/// Runs a series of calls that must all happen (flush every file, notify every observer) even when some of them
/// throw, and rethrows the first exception once they are done.
#include <exception>
#include <utility>

namespace adas {

class first_failure {
public:
    /// Calls `f`; an exception it throws is kept if it is the first, and does not stop the series.
    template <class F>
    void run(F&& f) noexcept
    {
        try {
            std::forward<F>(f)();
        } catch (...) {
            if (!first_) first_ = std::current_exception();
        }
    }
    /// Rethrows the first exception kept, if any.
    void rethrow() const
    {
        if (first_) std::rethrow_exception(first_);
    }

private:
    std::exception_ptr first_;
};

} // namespace adas
