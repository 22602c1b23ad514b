#include "adas/master/algorithm.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <optional>

#include "adas/core/error.h"
#include "adas/master/step_thread.h"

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

/// Runs one step of slave `s`: its own asynchronous step is waited for here.
void run_step(slave& s, sim_time t, sim_duration h)
{
    if (!s.fmu->asynchronous()) s.fmu->do_step(t, h);
    else if (!s.fmu->start_step(t, h)) s.fmu->wait_step();
}

/// Jacobi: every due FMU steps from the same published values. Outputs become visible to others when the step's end
/// time is reached, so the result depends neither on the thread count, nor on the schedule, nor on which FMU finishes
/// first; only the wall time does.
///
/// Each FMU's steps run one of three ways (docs/master.md, "Scheduling by cost"):
/// - inline: on the master's thread, one after another. No hand-off to another thread, which costs ≈ 35 µs across
///   cores on the target machines: the right place for steps of tens of microseconds (an in-process vehicle, VP).
/// - overlapped: on a thread of its own (step_thread), started before the inline ones and collected when its outputs
///   are due — for long steps (SUMO's), which then overlap the others' work. A step spanning several base steps
///   (stepMultiple > 1) overlaps all of them.
/// - asynchronous: the FMU's own (fmi2Pending, stepFinished): a tool process computes while the master goes on;
///   collected like an overlapped one.
/// The automatic schedule runs every FMU inline for its first steps, measures them, and overlaps the ones whose mean
/// step is long; an FMU that answers fmi2Pending is asynchronous from then on.
class jacobi final : public algorithm {
public:
    jacobi(unsigned threads, schedule how)
        : threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())), how_(how)
    {
    }
    std::string_view name() const override { return "jacobi"; }
    unsigned threads() const override { return threads_; }
    std::string_view schedule_of(std::size_t i) const override
    {
        if (i >= slots_.size()) return "inline";
        switch (slots_[i].how) {
        case mode::overlapped: return "overlapped";
        case mode::asynchronous: return "asynchronous";
        default: return "inline";
        }
    }

    void step(system_model& sys) override
    {
        const std::uint64_t k = sys.step_index;
        if (slots_.size() != sys.slaves.size()) prepare(sys);
        due_.clear();
        for (std::size_t i = 0; i < sys.slaves.size(); ++i) {
            if (!sys.due(i, k)) continue;
            const sim_duration h = sys.step_size(i);
            if (h <= sim_duration::zero()) continue;
            sys.slaves[i].publish_at = k + base_steps(sys, h);
            sys.gather(i);
            due_.push_back(i);
        }
        for (auto& sl : slots_) sl.error = nullptr;

        // 1. Start the asynchronous and overlapped steps: they compute while this thread does the rest.
        for (std::size_t i : due_) {
            slot& sl = slots_[i];
            if (sl.how != mode::asynchronous && sl.how != mode::overlapped) continue;
            if (sl.in_flight) collect(sys, i); // its last step is over (it always is: published before due)
            if (sl.error) continue;
            slave& s = sys.slaves[i];
            sl.started = wall_clock::now();
            sl.t = sys.now;
            sl.h = sys.step_size(i);
            sl.timed = false;
            try {
                if (sl.how == mode::overlapped) {
                    sl.worker->post();
                    sl.pending = true;
                } else {
                    s.set_inputs();
                    sl.pending = !s.fmu->start_step(sl.t, sl.h);
                }
                sl.in_flight = true;
            } catch (...) {
                sl.error = std::current_exception();
            }
        }
        // 2. The inline ones, here.
        for (std::size_t i : due_) {
            slot& sl = slots_[i];
            if (sl.how != mode::probing && sl.how != mode::inline_step) continue;
            run_inline(sys, i);
        }
        // 3. Collect the steps whose outputs are published at the end of this base step; the others go on
        //    computing across the next base steps. After a failure all are collected, so that none is left running
        //    when we throw.
        for (std::size_t i = 0; i < sys.slaves.size(); ++i)
            if (slots_[i].in_flight && sys.slaves[i].publish_at == k + 1) collect(sys, i);
        const bool failed = std::any_of(slots_.begin(), slots_.end(), [](const slot& sl) { return sl.error != nullptr; });
        for (std::size_t i = 0; i < sys.slaves.size(); ++i) {
            slot& sl = slots_[i];
            if (!sl.in_flight) continue;
            if (failed) collect(sys, i);
            else if (!sl.timed && finished(sys, i)) time_step(sys, i);
        }
        for (const auto& sl : slots_)
            if (sl.error) std::rethrow_exception(sl.error); // the lowest slave index: deterministic

        sys.now += sys.base_step;
        sys.step_index = k + 1;
        for (auto& s : sys.slaves)
            if (s.publish_at == k + 1) std::swap(s.published, s.staged);
    }

private:
    enum class mode : unsigned char { probing, inline_step, overlapped, asynchronous };

    /// Steps measured inline before the automatic schedule decides (after the first ones, which load, translate
    /// and allocate), and the mean step from which it overlaps: a step must be worth several hand-offs to another
    /// thread (≈ 35 µs each).
    static constexpr std::uint32_t warm_up_steps = 3;
    static constexpr std::uint32_t probe_steps = 8;
    static constexpr std::int64_t overlap_from_ns = 150'000;

    struct slot {
        mode how = mode::probing;
        bool in_flight = false; ///< started, outputs not collected yet (may span base steps)
        bool pending = false;   ///< still computing when started (its own fmi2Pending, or on its thread)
        bool timed = false;     ///< its step's wall time is recorded
        wall_clock::time_point started{};
        sim_time t{};
        sim_duration h{};
        std::exception_ptr error;
        std::uint32_t probed = 0;
        std::int64_t probed_ns = 0;
        std::unique_ptr<step_thread> worker;
    };

    void prepare(system_model& sys)
    {
        slots_.clear();
        slots_.resize(sys.slaves.size());
        for (std::size_t i = 0; i < sys.slaves.size(); ++i) {
            if (how_ == schedule::inline_all) slots_[i].how = mode::inline_step;
            else if (how_ == schedule::overlapped && threads_ > 1) overlap(sys, i);
        }
    }

    /// From now on slave i steps on a thread of its own.
    void overlap(system_model& sys, std::size_t i)
    {
        slot& sl = slots_[i];
        sl.how = mode::overlapped;
        slave& s = sys.slaves[i];
        sl.worker = std::make_unique<step_thread>([&s, &sl] {
            s.set_inputs();
            run_step(s, sl.t, sl.h);
            s.read_outputs(s.staged);
        });
    }

    void run_inline(system_model& sys, std::size_t i)
    {
        slot& sl = slots_[i];
        slave& s = sys.slaves[i];
        const sim_duration h = sys.step_size(i);
        const auto t0 = wall_clock::now();
        try {
            s.set_inputs();
            if (sl.how == mode::probing && s.fmu->asynchronous() && how_ != schedule::inline_all) {
                if (!s.fmu->start_step(sys.now, h)) {
                    // It computes on its own (a tool process): let it, from now on.
                    sl.how = mode::asynchronous;
                    sl.started = t0;
                    sl.in_flight = sl.pending = true;
                    sl.timed = false;
                    return;
                }
            } else {
                run_step(s, sys.now, h);
            }
            s.read_outputs(s.staged);
            const std::int64_t ns = elapsed_ns(t0);
            s.stats.add(ns);
            if (sl.how == mode::probing && ++sl.probed > warm_up_steps) {
                sl.probed_ns += ns;
                if (sl.probed == warm_up_steps + probe_steps) {
                    const bool long_steps = sl.probed_ns / probe_steps >= overlap_from_ns;
                    if (long_steps && threads_ > 1) overlap(sys, i);
                    else sl.how = mode::inline_step;
                }
            }
        } catch (...) {
            sl.error = std::current_exception();
        }
    }

    bool finished(system_model& sys, std::size_t i) const
    {
        const slot& sl = slots_[i];
        if (!sl.pending) return true;
        return sl.how == mode::overlapped ? sl.worker->done() : sys.slaves[i].fmu->step_finished();
    }

    /// The step's wall time, from its start to the base step in which it was seen finished.
    void time_step(system_model& sys, std::size_t i)
    {
        sys.slaves[i].stats.add(elapsed_ns(slots_[i].started));
        slots_[i].timed = true;
    }

    /// Waits for an overlapped or asynchronous step and stages its outputs; a failure goes to the slot's error.
    void collect(system_model& sys, std::size_t i)
    {
        slot& sl = slots_[i];
        slave& s = sys.slaves[i];
        sl.in_flight = false;
        try {
            if (sl.how == mode::overlapped) {
                sl.worker->wait(); // it read the outputs itself
            } else {
                if (sl.pending) s.fmu->wait_step();
                s.read_outputs(s.staged);
            }
            if (!sl.timed) time_step(sys, i);
        } catch (...) {
            if (!sl.error) sl.error = std::current_exception();
        }
    }

    unsigned threads_;
    schedule how_;
    std::vector<slot> slots_;
    std::vector<std::size_t> due_;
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

schedule parse_schedule(std::string_view name)
{
    if (name == "auto" || name == "automatic") return schedule::automatic;
    if (name == "inline") return schedule::inline_all;
    if (name == "overlap" || name == "overlapped") return schedule::overlapped;
    throw error("unknown schedule '" + std::string(name) + "' (use auto, inline or overlap)");
}

std::unique_ptr<algorithm> make_algorithm(std::string_view name, unsigned threads, schedule how)
{
    if (name == "jacobi") return std::make_unique<jacobi>(threads, how);
    if (name == "gauss-seidel" || name == "gauss_seidel" || name == "gs") return std::make_unique<gauss_seidel>();
    throw error("unknown master algorithm '" + std::string(name) + "' (use jacobi or gauss-seidel)");
}

} // namespace adas::master
