#pragma once
/// One virtual ECU: CPU, bus, RAM (and optional ROM), PL190 VIC, two SP804 dual timers, PL011 UART0, the
/// system controller and the CAN controller at their Versatile PB addresses (docs/vp-memory-map.md), and the loop that runs it
/// through a quantum on whatever host thread the sync strategy gives it. Everything inside is thread-confined;
/// begin_quantum()/end_quantum() are the SystemC thread's side of the boundary.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <systemc>

#include "adas/core/time.h"
#include "adas/vp/can_controller.h"
#include "adas/vp/cpu.h"
#include "adas/vp/elf_loader.h"
#include "adas/vp/memory.h"
#include "adas/vp/router.h"
#include "adas/vp/sysctrl.h"
#include "adas/vp/timer_sp804.h"
#include "adas/vp/uart_pl011.h"
#include "adas/vp/vecu_context.h"
#include "adas/vp/vic_pl190.h"

namespace adas::vp {

class gdb_server;

/// Where a vECU's UART0 output goes.
struct uart_output {
    std::filesystem::path file;   ///< empty: no file
    bool console = true;          ///< also to stdout
    std::string console_prefix;   ///< put before every console line (the platform sets "ecu0| " for N > 1)
};

/// An optional ROM region.
struct rom_config {
    std::uint64_t base = 0;
    std::uint64_t size = 0;
};

/// Parameters of one vECU.
struct vecu_config {
    std::string name = "ecu0";
    std::filesystem::path firmware;       ///< ELF32 ARM executable
    cpu_config cpu;                       ///< clock, fault policy
    std::uint64_t ram_size = 16u << 20;   ///< bytes, a multiple of 4 KiB
    std::optional<rom_config> rom;
    std::uint64_t timclk_hz = 1'000'000;  ///< SP804 reference clock
    uart_output uart;
    std::filesystem::path trace_file;     ///< trace-port records as CSV (empty: none)
    /// The task and ISR names of the trace's ids (oil-gen's os_cfg-names.json), copied beside the trace file
    /// (trace_names_beside) so that a trace reads alone wherever it is written; empty: none.
    std::filesystem::path trace_names;
    int gdb_port = 0;                     ///< 0: no GDB server
    bool gdb_wait = true;                 ///< with a GDB server: halt at reset until gdb attaches and continues
    std::string can_bus_name;             ///< the CAN bus its controller is on (empty: the platform's first)
    /// Calibration values written into the firmware image before it is loaded (docs/calibration.md).
    std::map<std::string, double> calibration;
};

/// Where a trace's names go: beside `trace_file`, "x.trace.csv" → "x.names.json" (any other "x.csv" → "x.names.json"),
/// the pair `adas-cosim report` and scripts/task_trace.py read.
std::filesystem::path trace_names_beside(const std::filesystem::path& trace_file);

/// A vECU's life.
enum class vecu_state { running, exited, faulted, killed };

/// Counters of one vECU.
struct vecu_stats {
    std::uint64_t instructions = 0;
    std::uint64_t idle_cycles = 0;
    std::uint64_t cycles = 0;
    double host_seconds = 0;      ///< wall time spent executing guest code
    sim_time local_time{};
    std::uint64_t interrupts = 0; ///< IRQ/FIQ exception entries
    std::uint64_t mmio_accesses = 0; ///< loads/stores to peripherals
};

/// The vECU module.
class vecu : public sc_core::sc_module {
public:
    /// Builds the vECU and loads `config.firmware` (if given).
    vecu(sc_core::sc_module_name name, const vecu_config& config);
    ~vecu() override;

    /// Loads the firmware image into RAM/ROM and resets the CPU at its entry point.
    void load(const elf_image& image);
    /// Loads `config.firmware` (the constructor does it when the config names one).
    void load_firmware();

    // --- SystemC thread, between quanta ---
    /// The next quantum starts at `start` (needed only when it is not where the last run_until() ended, e.g.
    /// before the first one of a platform whose kernel did not start at 0).
    void begin_quantum(sim_time start) { quantum_start_ = start; }
    /// Writes what the quantum produced (UART output, log, trace) to its sinks. Looks only at the vECU's boundary
    /// line when the quantum produced nothing and the vECU still runs (the usual case).
    void end_quantum();
    /// Flushes everything still buffered (end of the run). Throws adas::error if an output file could not be
    /// written (disk full, a file size limit), naming the vECU and the file.
    void finish();

    // --- the vECU's own thread ---
    /// Runs the vECU until its local time reaches `end` (or it stops); the quantum started where the previous
    /// call ended (or at begin_quantum()'s time).
    void run_until(sim_time end);

    // --- state ---
    /// The vECU's name (messages, console prefix).
    const std::string& name() const { return ctx_.name(); }
    /// Running, exited, faulted or killed (as of the last quantum boundary when read from another thread).
    vecu_state state() const { return boundary_.state; }
    /// The code the firmware exited with (valid when exited).
    std::uint32_t exit_code() const { return exit_code_; }
    /// The fault message, if the vECU faulted.
    const std::string& fault_message() const { return fault_message_; }
    /// Instructions, cycles, host time, local time, interrupts, MMIO accesses.
    vecu_stats stats() const;
    /// Everything the UART sent so far (kept for tests and the FMU; also written to the sinks).
    const std::string& uart_history() const { return uart_history_; }
    /// Everything the firmware wrote to the trace port so far (capped at a million records).
    const std::vector<trace_record>& trace_history() const { return trace_history_; }
    /// The loaded firmware image (symbols for tests and tools), or nullptr.
    const elf_image* image() const { return image_ ? &*image_ : nullptr; }
    /// The GDB server's port (0 if none).
    int gdb_port() const;
    /// Asks a running vECU to stop for its debugger (as Ctrl-C would). Any thread.
    void request_debug_halt() { halt_request_.store(true); }

    /// The parts, for tests and tool couplings (between quanta only: they belong to the vECU's thread).
    cpu& core() { return cpu_; }
    vecu_context& context() { return ctx_; }
    uart_pl011& uart0() { return uart0_; }
    sysctrl& system_controller() { return sysctrl_; }
    can_controller& can0() { return can0_; }
    vic_pl190& vic() { return vic_; }
    memory& ram() { return ram_; }
    /// The parameters it was built with.
    const vecu_config& config() const { return config_; }

private:
    void run_quantum(sim_time end);
    void serve_debugger();
    bool interrupt_requested();
    void on_exit(std::uint32_t code);
    void write_console(const std::string& text);
    void flush_outputs();
    void check_output_files() const;
    void note_boundary();

    vecu_config config_;
    vecu_context ctx_;
    router bus_;
    memory ram_;
    std::unique_ptr<memory> rom_;
    vic_pl190 vic_;
    timer_sp804 timer01_;
    timer_sp804 timer23_;
    uart_pl011 uart0_;
    sysctrl sysctrl_;
    can_controller can0_;
    std::optional<elf_image> image_; ///< the firmware, read before the CPU is made (it sizes its translation buffer)
    cpu cpu_;
    std::unique_ptr<gdb_server> gdb_;

    vecu_state state_ = vecu_state::running;
    std::uint32_t exit_code_ = 0;
    sim_time quantum_start_{};
    bool exit_requested_ = false;
    bool sleeping_ = false;
    bool debug_halted_ = false;
    bool debug_initial_ = false;
    bool step_armed_ = false;
    int debug_signal_ = 5;
    debug_event debug_event_;
    std::atomic<bool> halt_request_{false};
    std::chrono::steady_clock::time_point last_gdb_poll_{};
    std::uint64_t interrupts_ = 0;
    std::string fault_message_;
    std::string uart_history_;
    std::vector<trace_record> trace_history_;
    std::string console_partial_;
    std::ofstream uart_file_;
    std::ofstream trace_file_;
    /// What the thread that ends a quantum needs to know of this vECU, on a cache line of its own that the vECU's
    /// thread rewrites only when it changes: an unchanged line is read from the reader's cache, while the state_
    /// above shares a line with what changes every quantum (a cross-core transfer per boundary and vECU).
    struct alignas(64) boundary_status {
        vecu_state state = vecu_state::running;
        bool pending = false; ///< output, log or trace to flush, or stopped: end_quantum() has work
    };
    boundary_status boundary_;
};

} // namespace adas::vp
