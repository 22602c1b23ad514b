#include "adas/master/run.h"

#include "adas/core/error.h"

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
    for (auto* o : observers) o->finished(ex, failure);
    if (!failure.empty()) throw error(failure);
}

} // namespace adas::master
