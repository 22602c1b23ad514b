#pragma once
/// The vECU's CPU: an ARM Cortex-A15 (libunicorn, QEMU's TCG as a library) wrapped as a SystemC module with a
/// TLM-2.0 initiator socket and IRQ/FIQ inputs (docs/vp.md, "CPU").
///
/// - Time: 1 instruction = 1 cycle. run() executes until the cycle count reaches a budget end; a block hook
///   counts every translation block's instructions and stops before the first block that starts at or past
///   the budget end. Counts are exact: a block left early (fault, breakpoint, exception) is corrected from
///   the PC. Budgets therefore end on block boundaries, which makes a vECU's behaviour independent of where
///   quantum boundaries fall.
/// - RAM/ROM are host memory mapped into the CPU (TLM DMI); peripherals are MMIO regions forwarded through
///   the `bus` socket by b_transport, annotated with the local time of the access's block.
/// - libunicorn has no interrupt pins: take_interrupt() performs the ARM exception entry itself.
/// - Guest faults are reported with PC and address, and either stop the CPU or enter the guest's vector.
#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "adas/core/time.h"
#include "adas/vp/irq_line.h"
#include "adas/vp/quantum_keeper.h"
#include "adas/vp/vecu_context.h"

struct uc_struct;

namespace adas::vp {

class router;

/// What a guest fault does.
enum class fault_policy {
    stop,  ///< stop the vECU and report the fault (default)
    guest, ///< enter the firmware's exception vector (undefined instruction / prefetch / data abort)
};

/// Parameters of one CPU.
struct cpu_config {
    std::uint64_t clock_hz = 100'000'000;     ///< 1 instruction = 1 cycle at this clock
    fault_policy on_fault = fault_policy::stop; ///< what a guest fault does
    bool vfp_at_reset = true;                 ///< FPEXC.EN set at reset (as a boot ROM would), so VFP/NEON work
    /// Bytes of libunicorn's translation buffer (the host code it generates); 0: the default, 32 MiB. libunicorn
    /// >= 2.1 takes the size (when full, it drops every translation and goes on); 2.0.1 always reserves 1 GiB.
    std::uint64_t translation_buffer = 0;
};

/// The libunicorn in use at run time, e.g. "2.1.1" (uc_version), and the file it was loaded from.
std::string libunicorn_version();
std::string libunicorn_library();
/// True when the libunicorn in use sizes its translation buffer as asked (>= 2.1).
bool libunicorn_sizes_translation_buffer();
/// The translation buffer a CPU with `config` asks for: its translation_buffer, or the default; what
/// libunicorn 2.0.1 takes regardless (1 GiB) when it cannot be sized.
std::uint64_t translation_buffer_bytes(const cpu_config& config);

/// A fault of the guest, as the CPU saw it.
struct guest_fault {
    std::string kind;                      ///< "data abort", "prefetch abort", "undefined instruction", …
    std::string detail;                    ///< e.g. "read of unmapped address"
    std::uint32_t pc = 0;                  ///< the faulting instruction
    bool pc_exact = true;                  ///< false: only known to lie in [pc, block_end)
    std::uint32_t block_end = 0;
    std::optional<std::uint32_t> address;  ///< data or fetch address
    sim_time time{};
    /// "ecu0: data abort at PC 0x… : read of unmapped address 0x… at t = …; what to do"
    std::string message(const std::string& vecu) const;
};

/// ARM exceptions the wrapper can enter.
enum class arm_exception { undefined, svc, prefetch_abort, data_abort, irq, fiq };

/// Why cpu::run() returned.
enum class cpu_stop {
    budget, ///< the budget end was reached, or a model asked for a stop (IRQ change, exit, earlier event)
    wfi,    ///< WFI/WFE executed: the vECU may sleep until its next event
    fault,  ///< a guest fault stopped the CPU (fault_policy::stop); see fault()
    debug,  ///< a breakpoint, watchpoint or single step (see debug_event())
};

/// What stopped the CPU for the debugger.
struct debug_event {
    enum class kind { none, breakpoint, watch_write, watch_read, watch_access, step } what = kind::none;
    std::uint32_t address = 0; ///< breakpoint PC or watched data address
};

/// The CPU module.
class cpu : public sc_core::sc_module {
public:
    tlm_utils::simple_initiator_socket<cpu> bus; ///< MMIO and debug accesses
    irq_input irq_in;                            ///< nIRQ (active high here)
    irq_input fiq_in;                            ///< nFIQ (active high here)

    /// Opens a libunicorn Cortex-A15 engine with the block, interrupt and memory-fault hooks installed.
    cpu(sc_core::sc_module_name name, vecu_context& ctx, const cpu_config& config);
    ~cpu() override;

    /// Binds `bus` to `bus_map` and, at the end of elaboration, maps its regions into the CPU: memories through
    /// DMI (no callback per access), the rest as MMIO.
    void connect(router& bus_map);
    /// Bytes of libunicorn's translation buffer this CPU reserved.
    std::uint64_t translation_buffer() const { return translation_buffer_; }
    /// Architectural reset (SVC mode, IRQ/FIQ masked) with the PC at `entry` (bit 0 set = Thumb).
    void reset(std::uint32_t entry);

    /// Runs until the cycle count reaches `budget_end` (at a block boundary), or earlier for a WFI, a fault, a
    /// debug event or a stop request.
    cpu_stop run(std::uint64_t budget_end);
    /// Makes a running budget end at `cycle` at the latest (an event was scheduled earlier).
    void limit_budget(std::uint64_t cycle)
    {
        if (cycle < budget_end_) budget_end_ = cycle;
    }
    /// Ends the running budget at the next block boundary (models call it from MMIO callbacks).
    void request_stop() { stop_requested_ = true; }

    /// Takes a pending, unmasked FIQ or IRQ (exception entry); true if one was taken.
    bool take_interrupt();
    /// True if an interrupt line is high (whether or not masked): what wakes a WFI.
    bool interrupt_pending() const { return irq_in.level() || fiq_in.level(); }
    /// Performs the exception entry for `e`; `preferred_return` is the ARM ARM's preferred return address.
    void enter_exception(arm_exception e, std::uint32_t preferred_return, bool thumb_insn32 = false);

    /// Cycles since reset (instructions + idle cycles).
    std::uint64_t cycles() const { return cycles_; }
    /// Instructions executed since reset (exact).
    std::uint64_t instructions() const { return cycles_ - idle_cycles_; }
    /// Cycles skipped asleep in WFI.
    std::uint64_t idle_cycles() const { return idle_cycles_; }
    /// Advances time without executing (WFI sleep).
    void add_idle_cycles(std::uint64_t n)
    {
        cycles_ += n;
        idle_cycles_ += n;
    }
    /// Loads and stores that went to peripherals (through the TLM bus).
    std::uint64_t mmio_accesses() const { return mmio_accesses_; }
    /// Host time spent executing guest code, in seconds.
    double host_seconds() const { return static_cast<double>(host_ns_) * 1e-9; }
    /// The clock: cycle ↔ time conversion and budgets.
    const quantum_keeper& keeper() const { return keeper_; }
    /// The CPU's local time (its cycle count as simulated time).
    sim_time local_time() const { return keeper_.time_at(cycles_); }

    /// The fault that stopped the CPU (after cpu_stop::fault).
    const std::optional<guest_fault>& fault() const { return fault_; }
    /// The parameters it was built with.
    const cpu_config& config() const { return config_; }

    // --- debugger access (only while the CPU is not running) ---
    /// The program counter.
    std::uint32_t pc() const;
    /// A 32-bit register by libunicorn id (UC_ARM_REG_*); banked registers of the current mode.
    std::uint32_t read_register(int uc_reg) const;
    /// Writes a 32-bit register; writing CPSR switches the register banks.
    void write_register(int uc_reg, std::uint32_t v);
    /// A 64-bit register (D0–D31).
    std::uint64_t read_register64(int uc_reg) const;
    /// Writes a 64-bit register (D0–D31).
    void write_register64(int uc_reg, std::uint64_t v);
    /// Reads guest memory without side effects (RAM/ROM directly, peripherals through transport_dbg);
    /// false if any byte is not mapped.
    bool read_memory(std::uint32_t addr, std::uint8_t* out, std::size_t n);
    /// Writes RAM/ROM (not peripherals) and drops translated code for the range; false if not memory.
    bool write_memory(std::uint32_t addr, const std::uint8_t* in, std::size_t n);
    /// Stops before the instruction at `addr` executes (a code hook there; memory is not patched).
    void add_breakpoint(std::uint32_t addr);
    /// Removes a breakpoint (no-op if there is none).
    void remove_breakpoint(std::uint32_t addr);
    /// `kind`: watch_write, watch_read or watch_access.
    void add_watchpoint(std::uint32_t addr, std::uint32_t len, debug_event::kind kind);
    /// Removes a watchpoint added with the same arguments.
    void remove_watchpoint(std::uint32_t addr, std::uint32_t len, debug_event::kind kind);
    /// The next run() executes exactly one instruction (interrupts are not taken) and returns debug.
    void single_step() { step_pending_ = true; }
    /// Resuming after a debug stop at the current PC: do not stop at a breakpoint there again at once.
    void resume_from_debug();
    /// What the last cpu_stop::debug was.
    const debug_event& last_debug_event() const { return debug_; }

private:
    /// Drops the cached translations of the memories (code only runs from them), so blocks are retranslated.
    void drop_translations();
    struct mmio_region {
        cpu* self;
        std::uint64_t base;
        tlm::tlm_fw_transport_if<>* target; ///< the decoded target (targets see offsets from `base`)
    };
    struct block_info {
        std::uint64_t addr = ~0ull;
        std::uint32_t size = 0;
        std::uint32_t insns = 0;
        bool thumb = false;
    };
    struct watchpoint {
        std::uint32_t addr, len;
        debug_event::kind kind;
        std::uintptr_t hook;
    };

    friend struct cpu_hooks; // the libunicorn callbacks (cpu.cpp)

    void end_of_elaboration() override;

    void on_block(std::uint64_t addr, std::uint32_t size);
    std::uint32_t count_block(std::uint64_t addr, std::uint32_t size, bool& thumb);
    bool interrupt_unmasked() const;
    std::uint64_t bus_access(const mmio_region& r, bool write, std::uint64_t offset, unsigned size, std::uint64_t value);
    /// Corrects the count when execution left the last counted block at `pc` (before its end).
    void correct_partial_block(std::uint32_t pc);
    /// Handles a stop of the guest; true = keep running this budget.
    bool handle_fault(guest_fault f, arm_exception e, std::uint32_t preferred_return, bool thumb32 = false);
    bool handle_memory_fault();
    bool handle_exception_hook(std::uint32_t pc);
    bool mapped(std::uint32_t addr) const;
    const std::uint8_t* host_pointer(std::uint32_t addr, std::size_t n) const;
    void check(int err, const char* what) const;
    void invalidate_code(std::uint32_t addr, std::uint32_t len);

    vecu_context& ctx_;
    cpu_config config_;
    std::uint64_t translation_buffer_ = 0;
    quantum_keeper keeper_;
    uc_struct* uc_ = nullptr;
    router* router_ = nullptr;
    std::vector<std::unique_ptr<mmio_region>> mmio_;
    struct host_region {
        std::uint64_t base, size;
        std::uint8_t* data;
        bool read_only;
    };
    std::vector<host_region> host_memory_;
    tlm::tlm_generic_payload tx_;
    std::array<std::uint8_t, 8> tx_data_{};

    // Time and budget (the block hook's hot state).
    std::uint64_t cycles_ = 0;
    std::uint64_t idle_cycles_ = 0;
    std::uint64_t budget_end_ = 0;
    std::uint64_t block_first_cycle_ = 0;
    bool stop_requested_ = false;
    bool stopped_at_boundary_ = false;
    bool poll_unmask_ = false;
    // The last counted block.
    bool block_valid_ = false;
    std::uint32_t block_start_ = 0, block_bytes_ = 0, block_insns_ = 0;
    bool block_thumb_ = false;
    std::vector<block_info> block_cache_;

    // What stopped the last uc_emu_start.
    std::optional<std::uint32_t> exception_intno_;
    struct memory_fault {
        int type;
        std::uint64_t address;
        int size;
    };
    std::optional<memory_fault> memory_fault_;
    std::optional<memory_fault> bus_error_;
    std::optional<guest_fault> fault_;
    std::uint64_t host_ns_ = 0;
    std::uint64_t mmio_accesses_ = 0;

    // Debugging.
    std::map<std::uint32_t, std::uintptr_t> breakpoints_;
    std::vector<watchpoint> watchpoints_;
    bool step_pending_ = false;
    bool stepping_ = false;
    unsigned step_hits_ = 0;
    std::optional<std::uint32_t> skip_breakpoint_at_;
    debug_event debug_;
    std::optional<debug_event> debug_hit_;
};

} // namespace adas::vp
