#include "adas/master/algorithm.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <optional>

#include "adas/core/error.h"
#include "adas/master/thread_pool.h"

namespace adas::master {

namespace {

using wall_clock = std::chrono::steady_clock;

std::int64_t elapsed_ns(wall_clock::time_point since)
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(wall_clock::now() - since).count();
}

/// Base steps until the end of a step of length h (a shortened last step ends at the stop time).
std::uint64_t base_steps(const system_model& sys, sim_duration h)
{
    return static_cast<std::uint64_t>((h + sys.base_step - sim_duration{1}) / sys.base_step);
}

/// Jacobi: every due FMU steps from the same published values; the steps run concurrently. FMUs that can run
/// asynchronously are all started first from this thread (fmi2Pending), the others go to the worker pool, then the
/// asynchronous ones are collected. Outputs become visible to others when the step's end time is reached, so the
/// result does not depend on the thread count or on which FMU finishes first. An asynchronous FMU whose step spans
/// several base steps (stepMultiple > 1) is collected only in the base step before its outputs are published: it
/// computes meanwhile while the others take their base steps (SUMO's 100 ms step overlaps 50 steps of the vehicle
/// and the VP). The results are the same; only the wall time shrinks.
class jacobi final : public algorithm {
public:
    explicit jacobi(unsigned threads)
        : threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency()))
    {
    }
    std::string_view name() const override { return "jacobi"; }
    unsigned threads() const override { return threads_; }

    void step(system_model& sys) override
    {
        const std::uint64_t k = sys.step_index;
        due_sync_.clear();
        due_async_.clear();
        for (std::size_t i = 0; i < sys.slaves.size(); ++i) {
            if (!sys.due(i, k)) continue;
            const sim_duration h = sys.step_size(i);
            if (h <= sim_duration::zero()) continue;
            sys.slaves[i].publish_at = k + base_steps(sys, h);
            sys.gather(i);
            (sys.slaves[i].fmu->asynchronous() ? due_async_ : due_sync_).push_back(i);
        }
        errors_.assign(sys.slaves.size(), nullptr);
        if (!pool_ && threads_ > 1) {
            std::size_t sync_count = 0;
            for (std::size_t i = 0; i < sys.slaves.size(); ++i)
                if (!sys.slaves[i].fmu->asynchronous()) ++sync_count;
            const unsigned n = static_cast<unsigned>(std::min<std::size_t>(threads_, std::max<std::size_t>(1, sync_count)));
            if (n > 1) pool_.emplace(n);
        }

        if (in_flight_.size() != sys.slaves.size()) {
            started_.assign(sys.slaves.size(), wall_clock::time_point{});
            pending_.assign(sys.slaves.size(), 0);
            in_flight_.assign(sys.slaves.size(), 0);
            timed_.assign(sys.slaves.size(), 0);
        }
        // 1. Start the asynchronous FMUs: their tool processes or threads compute while we do the rest.
        for (std::size_t i : due_async_) {
            slave& s = sys.slaves[i];
            if (in_flight_[i]) collect(sys, i); // its last step must be over (it always is: published before due)
            if (errors_[i]) continue;
            started_[i] = wall_clock::now();
            try {
                s.set_inputs();
                pending_[i] = s.fmu->start_step(sys.now, sys.step_size(i)) ? 0 : 1;
                in_flight_[i] = 1;
                timed_[i] = 0;
            } catch (...) {
                errors_[i] = std::current_exception();
            }
        }
        // 2. The synchronous ones, on the pool (the caller takes part).
        auto run_one = [&](std::size_t n) {
            const std::size_t i = due_sync_[n];
            slave& s = sys.slaves[i];
            const auto t0 = wall_clock::now();
            try {
                s.set_inputs();
                s.fmu->do_step(sys.now, sys.step_size(i));
                s.read_outputs(s.staged);
                s.stats.add(elapsed_ns(t0));
            } catch (...) {
                errors_[i] = std::current_exception();
            }
        };
        if (pool_) pool_->run(due_sync_.size(), run_one);
        else for (std::size_t n = 0; n < due_sync_.size(); ++n) run_one(n);
        // 3. Collect the asynchronous ones whose outputs are published at the end of this base step; the others
        //    go on computing across the next base steps. After a failure all are collected, so that none is left
        //    running when we throw.
        for (std::size_t i = 0; i < sys.slaves.size(); ++i)
            if (in_flight_[i] && sys.slaves[i].publish_at == k + 1) collect(sys, i);
        const bool failed = std::any_of(errors_.begin(), errors_.end(), [](const auto& e) { return e != nullptr; });
        for (std::size_t i = 0; i < sys.slaves.size(); ++i) {
            if (!in_flight_[i]) continue;
            if (failed) collect(sys, i);
            else if (!timed_[i] && (!pending_[i] || sys.slaves[i].fmu->step_finished())) time_step(sys, i);
        }
        for (auto& e : errors_)
            if (e) std::rethrow_exception(e); // the lowest slave index: deterministic

        sys.now += sys.base_step;
        sys.step_index = k + 1;
        for (auto& s : sys.slaves)
            if (s.publish_at == k + 1) std::swap(s.published, s.staged);
    }

private:
    /// The step's wall time, from its start to the base step in which it was seen finished.
    void time_step(system_model& sys, std::size_t i)
    {
        sys.slaves[i].stats.add(elapsed_ns(started_[i]));
        timed_[i] = 1;
    }
    /// Waits for an asynchronous FMU's step and stages its outputs; a failure goes to errors_.
    void collect(system_model& sys, std::size_t i)
    {
        slave& s = sys.slaves[i];
        in_flight_[i] = 0;
        try {
            if (pending_[i]) s.fmu->wait_step();
            s.read_outputs(s.staged);
            if (!timed_[i]) time_step(sys, i);
        } catch (...) {
            if (!errors_[i]) errors_[i] = std::current_exception();
        }
    }

    unsigned threads_;
    std::optional<worker_pool> pool_;
    std::vector<std::size_t> due_sync_, due_async_;
    std::vector<std::exception_ptr> errors_;
    std::vector<wall_clock::time_point> started_; ///< when each asynchronous FMU's step was started
    std::vector<char> pending_;   ///< its fmi2DoStep answered fmi2Pending
    std::vector<char> in_flight_; ///< started, outputs not collected yet (may span base steps)
    std::vector<char> timed_;     ///< its step's wall time is recorded
};

/// Gauss-Seidel: FMUs step one after another in connection order, each seeing the outputs of those before it in
/// the same step.
class gauss_seidel final : public algorithm {
public:
    std::string_view name() const override { return "gauss-seidel"; }
    unsigned threads() const override { return 1; }

    void step(system_model& sys) override
    {
        const std::uint64_t k = sys.step_index;
        for (std::size_t i : sys.gs_order) {
            if (!sys.due(i, k)) continue;
            const sim_duration h = sys.step_size(i);
            if (h <= sim_duration::zero()) continue;
            slave& s = sys.slaves[i];
            const auto t0 = wall_clock::now();
            sys.gather(i);
            s.set_inputs();
            s.fmu->do_step(sys.now, h);
            s.read_outputs(s.published);
            s.stats.add(elapsed_ns(t0));
        }
        sys.now += sys.base_step;
        sys.step_index = k + 1;
    }
};

} // namespace

std::unique_ptr<algorithm> make_algorithm(std::string_view name, unsigned threads)
{
    if (name == "jacobi") return std::make_unique<jacobi>(threads);
    if (name == "gauss-seidel" || name == "gauss_seidel" || name == "gs") return std::make_unique<gauss_seidel>();
    throw error("unknown master algorithm '" + std::string(name) + "' (use jacobi or gauss-seidel)");
}

} // namespace adas::master
