#include "adas/master/run.h"

#include "adas/core/error.h"
#include "adas/core/first_failure.h"

namespace adas::master {

void run_to_end(execution& ex, std::span<observer* const> observers, const std::atomic<bool>* cancel)
{
    std::string failure;
    try {
        ex.initialize();
        for (auto* o : observers) o->started(ex);
        while (!ex.finished()) {
            if (cancel && cancel->load(std::memory_order_relaxed)) {
                failure = "interrupted at t=" + std::to_string(to_seconds(ex.time())) + " s";
                break;
            }
            ex.step();
            for (auto* o : observers) o->stepped(ex);
        }
        if (failure.empty()) {
            for (auto* o : observers) o->ending(ex);
            ex.terminate();
        }
    } catch (const std::exception& e) {
        failure = e.what();
    }
    // Every observer hears the end, even if one of them fails to (a summary that cannot be written): the first such
    // failure is thrown after them all; its message carries the run's own error, if there was one.
    first_failure observer_failure;
    for (auto* o : observers) observer_failure.run([&] { o->finished(ex, failure); });
    observer_failure.rethrow();
    if (!failure.empty()) throw error(failure);
}

} // namespace adas::master
