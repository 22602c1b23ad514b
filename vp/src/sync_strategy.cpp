#include "adas/vp/sync_strategy.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#if defined(__linux__)
#include <sched.h>
#endif

#include "adas/core/error.h"
#include "adas/vp/vecu.h"

namespace adas::vp {

namespace {

inline void cpu_relax()
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

class single_thread final : public sync_strategy {
public:
    std::string name() const override { return "single-thread"; }
    unsigned threads() const override { return 1; }
    void run_quantum(const std::vector<vecu*>& vecus, sim_time end) override
    {
        for (auto* v : vecus) v->run_until(end);
    }
};

/// Waits until `done()`: pause-spins for up to `spin` / 2 (at most 25 µs), then yield-spins (an oversubscribed host
/// gives the core to the thread we wait for) until `spin` has passed, then calls `block()`. The pause phase is
/// long on purpose: a sched_yield costs 1–2 µs on the virtual machines we measured, more than a whole short
/// quantum's hand-off, so yielding early made the wake-up late. But when `same_core()` says the thread we wait for
/// was last seen on our core (the host put both on one core, e.g. because other processes keep the other busy),
/// pausing only delays it: then the wait yields at once. Without that, each hand-off cost the whole pause phase
/// and a loaded host fell into 30 µs quanta. The clock is first read after 64 pauses: a read costs 50–160 ns
/// under kvm-clock, and most waits of a busy platform end sooner.
template <class Done, class SameCore, class Block>
void spin_then_block(std::chrono::microseconds spin, Done done, SameCore same_core, Block block)
{
    using clock = std::chrono::steady_clock;
    clock::time_point start{};
    const auto pause_phase = std::min(spin / 2, std::chrono::microseconds{25});
    bool yielding = same_core();
    for (unsigned n = 1; !done(); ++n) {
        if (yielding || (n & 63) == 0) {
            const auto now = clock::now();
            if (start == clock::time_point{}) start = now; // the first read (after 64 pauses, or at once when yielding)
            const auto waited = now - start;
            if (waited > spin) {
                block();
                return;
            }
            yielding = yielding || waited > pause_phase || same_core();
        }
        if (yielding)
            std::this_thread::yield();
        else
            cpu_relax();
    }
}

/// The CPU the calling thread runs on, or -1 where that is unknown.
inline int current_cpu()
{
#if defined(__linux__)
    return sched_getcpu();
#else
    return -1;
#endif
}

/// Spin-then-block barrier hand-off between the SystemC thread and T − 1 workers.
///
/// Adaptive mode measures instead of guessing: each thread times its own share of the work. In parallel mode
/// the hand-off cost is a quantum's wall time minus its largest share, and the threads' gain is the sum of the
/// shares minus the wall time; when the smoothed gain turns negative, running the vECUs in turn is faster and
/// the next quanta do that (the workers go to sleep). There each vECU is timed, and threads come back when the
/// largest share plus the measured hand-off cost is clearly below the sum. Every 4096 sequential quanta a few
/// parallel ones re-measure the hand-off cost (it changes with the host's load).
class per_vecu_threads final : public sync_strategy {
public:
    per_vecu_threads(unsigned vecus, unsigned threads, std::chrono::microseconds spin, bool adaptive)
        : threads_(threads), spin_(spin), adaptive_(adaptive), errors_(vecus), busy_s_(threads), seq_share_(threads, 0.0), cpu_(threads)
    {
        for (auto& c : cpu_) c.v.store(-1);
        for (unsigned k = 1; k < threads_; ++k) workers_.emplace_back([this, k] { worker(k); });
    }
    ~per_vecu_threads() override
    {
        stop_.store(true);
        publish();
        for (auto& t : workers_) t.join();
    }
    std::string name() const override { return adaptive_ ? "adaptive" : "per-vecu-threads"; }
    unsigned threads() const override { return threads_; }

    void run_quantum(const std::vector<vecu*>& vecus, sim_time end) override
    {
        using clock = std::chrono::steady_clock;
        if (!adaptive_) {
            run_parallel(vecus, end);
            return;
        }
        // Decisions use smoothed gains (exponential averages over ~16 quanta), so one slow quantum (a
        // translation burst, the host scheduling something else) does not flip the mode.
        if (sequential_) {
            std::vector<double>& share = seq_share_;
            std::fill(share.begin(), share.end(), 0.0);
            double total = 0;
            for (std::size_t i = 0; i < vecus.size(); ++i) {
                const auto t0 = clock::now();
                vecus[i]->run_until(end);
                const double w = std::chrono::duration<double>(clock::now() - t0).count();
                share[i % threads_] += w;
                total += w;
            }
            const double largest = *std::max_element(share.begin(), share.end());
            gain_s_ = 0.94 * gain_s_ + 0.06 * (total - (largest + handoff_s_)); // what threads would save
            if ((++streak_ > 16 && gain_s_ > 0.2 * total) || ++sequential_quanta_ % 4096 == 0) switch_mode(false);
            return;
        }
        const auto t0 = clock::now();
        run_parallel(vecus, end);
        const double wall = std::chrono::duration<double>(clock::now() - t0).count();
        // The first parallel quanta after sequential ones wake sleeping workers: not the steady hand-off cost.
        if (++streak_ <= 2) return;
        double largest = 0, total = 0;
        for (const auto& [b] : busy_s_) {
            largest = std::max(largest, b);
            total += b;
        }
        const double handoff = std::max(0.0, wall - largest);
        handoff_s_ = 0.94 * handoff_s_ + 0.06 * std::min(handoff, 4 * handoff_s_ + 1e-6); // outliers clipped
        gain_s_ = 0.94 * gain_s_ + 0.06 * (total - wall); // what the threads saved
        if (streak_ > 16 && gain_s_ < 0) switch_mode(true);
    }

    /// The non-adaptive hand-off without the caller in the middle: the thread that finishes its share last runs
    /// the boundary step and publishes the next quantum itself, so every boundary costs one cross-core hand-off
    /// instead of two when a worker finishes last. Adaptive mode keeps the per-quantum path (it times the caller).
    void run_quanta(const std::vector<vecu*>& vecus, sim_time end, const boundary_step& step) override
    {
        if (adaptive_) {
            sync_strategy::run_quanta(vecus, end, step);
            return;
        }
        wait_chain_left();
        job_vecus_ = &vecus;
        job_end_ = end;
        job_step_ = &step;
        job_chained_ = true;
        job_active_ = true;
        std::uint64_t seen = publish();
        run_chain(0, seen);
        ++chains_ended_;
        job_chained_ = false;
        job_step_ = nullptr;
        if (step_error_) std::rethrow_exception(std::exchange(step_error_, nullptr));
        rethrow_vecu_error();
    }

private:
    /// Thread k's part of run_quanta(): its share of each quantum, then either the boundary (when it arrives
    /// last) or a wait for whoever arrives last to publish the next quantum. Returns when the chain ends (or, for
    /// a worker, when the strategy stops).
    void run_chain(unsigned k, std::uint64_t& seen)
    {
        for (;;) {
            run_share(k);
            if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
                // Last: every other share of this quantum happened before (the arrivals form one release
                // sequence), and nobody arrives again before the publish below.
                arrived_.store(0, std::memory_order_relaxed);
                std::optional<sim_time> next;
                if (!vecu_failed_.load(std::memory_order_relaxed)) {
                    try {
                        next = (*job_step_)(job_end_);
                    } catch (...) {
                        step_error_ = std::current_exception();
                    }
                }
                if (next) job_end_ = *next;
                else job_active_ = false;
                seen = publish();
                if (!next) break;
                continue;
            }
            wait_generation(k, seen);
            if (stop_.load()) return;
            if (!job_active_) break;
        }
        // The end of a chain needs no arrival, so the next generation could follow before a worker has seen this
        // one: each worker says it has left, and the next publish waits for that (wait_chain_left()).
        if (k != 0) left_.fetch_add(1, std::memory_order_release);
    }

    /// Before a publish: every worker has left the previous chain (usually long ago; else a short wait).
    void wait_chain_left()
    {
        left_target_ += chains_ended_ * (threads_ - 1);
        chains_ended_ = 0;
        for (unsigned n = 1; left_.load(std::memory_order_acquire) < left_target_; ++n) {
            if (n < 4096) cpu_relax();
            else std::this_thread::yield();
        }
    }

    /// Waits until the generation moves past `seen` (spin, then block), and takes the new one.
    void wait_generation(unsigned k, std::uint64_t& seen)
    {
        note_cpu(k);
        spin_then_block(
            spin_, [&] { return generation_.load(std::memory_order_acquire) != seen; },
            [&] {
                for (unsigned j = 0; j < threads_; ++j)
                    if (j != k && on_my_core(j)) return true;
                return false;
            },
            [&] {
                std::unique_lock<std::mutex> lk(m_);
                sleepers_.fetch_add(1);
                start_cv_.wait(lk, [&] { return generation_.load() != seen; });
                sleepers_.fetch_sub(1);
            });
        seen = generation_.load(std::memory_order_acquire);
    }

    void rethrow_vecu_error()
    {
        vecu_failed_.store(false, std::memory_order_relaxed);
        for (auto& e : errors_)
            if (e) {
                auto ex = e;
                for (auto& x : errors_) x = nullptr;
                std::rethrow_exception(ex);
            }
    }

    void switch_mode(bool sequential)
    {
        sequential_ = sequential;
        streak_ = 0;
        gain_s_ = 0;
    }

    void run_parallel(const std::vector<vecu*>& vecus, sim_time end)
    {
        wait_chain_left();
        job_vecus_ = &vecus;
        job_end_ = end;
        done_target_ += threads_ - 1;
        publish();
        run_share(0);
        wait_done();
        rethrow_vecu_error();
    }

    /// Starts the next generation (a quantum, a chain of quanta, or the stop) and returns its number. Sequentially
    /// consistent with the sleepers' count, so a waiter going to sleep either sees the new generation or is woken.
    std::uint64_t publish()
    {
        const std::uint64_t g = generation_.fetch_add(1) + 1;
        if (sleepers_.load() > 0) {
            std::lock_guard<std::mutex> lk(m_);
            start_cv_.notify_all();
        }
        return g;
    }

    /// Thread k runs vECUs k, k + threads, ... (a vECU keeps its thread, its core and its caches).
    void run_share(unsigned k)
    {
        note_cpu(k);
        // Timed only when adaptive: a clock read is a noticeable part of a short quantum's hand-off.
        const auto t0 = adaptive_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
        const auto& v = *job_vecus_;
        for (std::size_t i = k; i < v.size(); i += threads_) {
            try {
                v[i]->run_until(job_end_);
            } catch (...) {
                errors_[i] = std::current_exception();
                vecu_failed_.store(true, std::memory_order_relaxed);
            }
        }
        if (adaptive_) busy_s_[k].v = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    /// Thread k publishes the CPU it runs on, written only when it changed (an unchanged line stays shared and
    /// costs the reader nothing).
    void note_cpu(unsigned k)
    {
        const int c = current_cpu();
        if (cpu_[k].v.load(std::memory_order_relaxed) != c) cpu_[k].v.store(c, std::memory_order_relaxed);
    }
    /// Whether thread k was last seen on the caller's CPU.
    bool on_my_core(unsigned k) const
    {
        const int c = current_cpu();
        return c >= 0 && cpu_[k].v.load(std::memory_order_relaxed) == c;
    }

    void worker(unsigned k)
    {
        std::uint64_t seen = 0;
        for (;;) {
            // Wait for the next quantum: spin first (a blocking wake-up on another core is slow), then block.
            wait_generation(k, seen);
            if (stop_.load()) return;
            if (job_chained_) { // a chain cannot end without this worker's arrival: it is still active here
                run_chain(k, seen);
                if (stop_.load()) return;
                continue;
            }
            run_share(k);
            completed_.fetch_add(1);
            if (caller_sleeping_.load()) {
                std::lock_guard<std::mutex> lk(m_);
                done_cv_.notify_one();
            }
        }
    }

    void wait_done()
    {
        spin_then_block(
            spin_, [&] { return completed_.load(std::memory_order_acquire) >= done_target_; },
            [&] {
                for (unsigned k = 1; k < threads_; ++k)
                    if (on_my_core(k)) return true;
                return false;
            },
            [&] {
                std::unique_lock<std::mutex> lk(m_);
                caller_sleeping_.store(true);
                done_cv_.wait(lk, [&] { return completed_.load() >= done_target_; });
                caller_sleeping_.store(false);
            });
    }

    unsigned threads_;
    std::chrono::microseconds spin_;
    bool adaptive_;
    bool sequential_ = false;
    std::uint64_t sequential_quanta_ = 0;
    unsigned streak_ = 0;      ///< quanta since the last mode switch
    double gain_s_ = 0;        ///< smoothed time the current mode saves (parallel) or would save (sequential)
    double handoff_s_ = 30e-6; ///< smoothed hand-off cost of a parallel quantum (a blocking wake-up to start with)
    std::vector<std::thread> workers_;
    std::vector<std::exception_ptr> errors_; ///< per vECU, so the first in vECU order is rethrown
    /// A value on a cache line of its own: what one thread writes in a quantum must not share a line with what
    /// another thread writes (false sharing costs a cross-core transfer each time).
    template <class T>
    struct alignas(64) padded {
        T v{};
    };
    std::vector<padded<double>> busy_s_; ///< each thread's time in run_until() during the last parallel quantum
    std::vector<double> seq_share_; ///< the same, estimated from the vECUs' times in a sequential quantum
    std::vector<padded<std::atomic<int>>> cpu_; ///< the CPU each thread was last seen on (-1: not yet)
    // What the caller publishes for a quantum, on one line the workers only read.
    alignas(64) std::atomic<std::uint64_t> generation_{0};
    const std::vector<vecu*>* job_vecus_ = nullptr;
    sim_time job_end_{};
    const boundary_step* job_step_ = nullptr; ///< run_quanta()'s step, while a chain runs
    bool job_chained_ = false; ///< this generation belongs to a run_quanta() chain
    bool job_active_ = false;  ///< the chain goes on (false: the workers wait for the next generation)
    std::uint64_t done_target_ = 0; ///< what completed_ reaches when the workers are done with this quantum
    std::atomic<int> sleepers_{0};
    // What the workers report, on a line of its own.
    alignas(64) std::atomic<std::uint64_t> completed_{0}; ///< worker shares finished, ever
    std::atomic<bool> caller_sleeping_{false};
    std::atomic<bool> vecu_failed_{false}; ///< a vECU threw in this quantum: the chain ends without its step
    // Arrivals at the end of a chained quantum, on a line of its own.
    alignas(64) std::atomic<unsigned> arrived_{0};
    std::exception_ptr step_error_; ///< what the boundary step threw, rethrown by run_quanta()
    // Workers that have left a chain, ever, on a line of its own; what it must reach before the next publish.
    alignas(64) std::atomic<std::uint64_t> left_{0};
    std::uint64_t left_target_ = 0;
    std::uint64_t chains_ended_ = 0;
    std::atomic<bool> stop_{false};
    std::mutex m_;
    std::condition_variable start_cv_, done_cv_;
};

} // namespace

void sync_strategy::run_quanta(const std::vector<vecu*>& vecus, sim_time end, const boundary_step& step)
{
    for (std::optional<sim_time> e = end; e; e = step(*e)) run_quantum(vecus, *e);
}

std::vector<std::string> sync_strategy_names() { return {"per-vecu-threads", "single-thread", "adaptive"}; }

std::unique_ptr<sync_strategy> make_sync_strategy(const std::string& name, unsigned vecus, unsigned threads,
                                                  std::chrono::microseconds spin)
{
    if (name == "single-thread") return std::make_unique<single_thread>();
    if (name == "per-vecu-threads" || name == "adaptive") {
        unsigned t = threads;
        if (t == 0) t = std::max(1u, std::min(vecus, std::thread::hardware_concurrency()));
        t = std::max(1u, std::min(t, std::max(vecus, 1u))); // more threads than vECUs would only idle
        if (t == 1) return std::make_unique<single_thread>();
        return std::make_unique<per_vecu_threads>(vecus, t, spin, name == "adaptive");
    }
    throw error("unknown sync strategy '" + name + "' (use per-vecu-threads, single-thread or adaptive)");
}

} // namespace adas::vp
