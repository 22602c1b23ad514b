#include "adas/vp/cpu.h"

#include <dlfcn.h>
#include <sys/mman.h>
#include <unicorn/unicorn.h>

#include <cerrno>

#include <chrono>
#include <cstdio>
#include <cstring>

#include "adas/core/error.h"
#include "adas/vp/arm_insn.h"
#include "adas/vp/router.h"

namespace adas::vp {

namespace {

constexpr std::uint32_t cpsr_mode_mask = 0x1F;
constexpr std::uint32_t cpsr_t = 1u << 5;
constexpr std::uint32_t cpsr_f = 1u << 6;
constexpr std::uint32_t cpsr_i = 1u << 7;
constexpr std::uint32_t cpsr_a = 1u << 8;
constexpr std::uint32_t cpsr_e = 1u << 9;
constexpr std::uint32_t cpsr_it = (3u << 25) | (0x3Fu << 10);
constexpr std::uint32_t cpsr_j = 1u << 24;
constexpr std::uint32_t sctlr_v = 1u << 13;
constexpr std::uint32_t sctlr_ee = 1u << 25;
constexpr std::uint32_t sctlr_te = 1u << 30;
/// uc_emu_start's "until": above the 32-bit address space, so it never matches a guest PC.
constexpr std::uint64_t never = 1ull << 32;
constexpr std::size_t block_cache_size = 4096; // direct mapped, by block address

// libunicorn's (QEMU's) ARM exception numbers as seen by UC_HOOK_INTR.
constexpr std::uint32_t excp_udef = 1, excp_swi = 2, excp_prefetch_abort = 3, excp_data_abort = 4, excp_bkpt = 7,
                        excp_hvc = 11, excp_smc = 13;

std::string hex(std::uint64_t v)
{
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%08llx", static_cast<unsigned long long>(v));
    return buf;
}

// libunicorn 2.1 has UC_CTL_TCG_BUFFER_SIZE; 2.0.1 always reserves a 1 GiB buffer.
#if UC_API_MAJOR > 2 || (UC_API_MAJOR == 2 && UC_API_MINOR >= 1)
#define ADAS_UC_TCG_BUFFER_SIZE 1
#endif
constexpr std::uint64_t fixed_translation_buffer = std::uint64_t{1} << 30; // 2.0.1's, not sizable
constexpr std::uint64_t default_translation_buffer = std::uint64_t{32} << 20;

std::string mib_text(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

/// libunicorn reserves its translation buffer when it first needs the CPU and, if that fails (under an
/// address-space limit, ulimit -v), prints "Could not allocate dynamic translator buffer" and exits the process.
/// Reserving the same span first (no memory is committed) turns that into an error that says why.
void reserve_translation_buffer_or_throw(const std::string& vecu, std::uint64_t bytes)
{
    void* p = ::mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p != MAP_FAILED) {
        ::munmap(p, bytes);
        return;
    }
    const int err = errno;
    try {
        throw_system_error(vecu + ": cannot reserve libunicorn's " + mib_text(bytes) + " translation buffer", err);
    } catch (const resource_error& e) {
        throw resource_error(std::string(e.what()) + "; each vECU needs its RAM, the translation buffer and about " +
                             "30 MB more of address space with libunicorn " + libunicorn_version() +
                             " (docs/vp.md \"Memory the host needs\")");
    }
}

uc_arm_cp_reg cp15(std::uint32_t crn, std::uint32_t crm, std::uint32_t opc1, std::uint32_t opc2)
{
    uc_arm_cp_reg r{};
    r.cp = 15;
    r.crn = crn;
    r.crm = crm;
    r.opc1 = opc1;
    r.opc2 = opc2;
    return r;
}

} // namespace

/// The C callbacks libunicorn calls; they forward to the cpu object in `user`.
struct cpu_hooks {
    static void block(uc_engine*, std::uint64_t addr, std::uint32_t size, void* user)
    {
        static_cast<cpu*>(user)->on_block(addr, size);
    }
    static void breakpoint(uc_engine* uc, std::uint64_t addr, std::uint32_t, void* user)
    {
        auto* c = static_cast<cpu*>(user);
        if (c->stepping_) return;
        const auto a = static_cast<std::uint32_t>(addr);
        if (c->skip_breakpoint_at_ == a) {
            c->skip_breakpoint_at_.reset();
            return;
        }
        if (!c->breakpoints_.count(a)) return;
        c->debug_hit_ = debug_event{debug_event::kind::breakpoint, a};
        uc_emu_stop(uc);
    }
    static void step(uc_engine* uc, std::uint64_t addr, std::uint32_t, void* user)
    {
        auto* c = static_cast<cpu*>(user);
        if (c->step_hits_++ == 0) return; // the instruction being stepped
        c->debug_hit_ = debug_event{debug_event::kind::step, static_cast<std::uint32_t>(addr)};
        uc_emu_stop(uc);
    }
    static void interrupt(uc_engine* uc, std::uint32_t intno, void* user)
    {
        static_cast<cpu*>(user)->exception_intno_ = intno;
        uc_emu_stop(uc);
    }
    static bool invalid_memory(uc_engine*, uc_mem_type type, std::uint64_t addr, int size, std::int64_t, void* user)
    {
        static_cast<cpu*>(user)->memory_fault_ = cpu::memory_fault{static_cast<int>(type), addr, size};
        return false; // stop: the CPU turns it into an abort
    }
    static void watch(uc_engine*, uc_mem_type type, std::uint64_t addr, int, std::int64_t, void* user)
    {
        auto* c = static_cast<cpu*>(user);
        const bool write = type == UC_MEM_WRITE;
        for (const auto& w : c->watchpoints_) {
            if (addr < w.addr || addr - w.addr >= w.len) continue;
            const bool hit = w.kind == debug_event::kind::watch_access ||
                             (write ? w.kind == debug_event::kind::watch_write : w.kind == debug_event::kind::watch_read);
            if (!hit) continue;
            // Stopping inside a memory callback would lose the PC (libunicorn 2.0.1): stop after the block.
            if (!c->debug_hit_) c->debug_hit_ = debug_event{w.kind, static_cast<std::uint32_t>(addr)};
            c->stop_requested_ = true;
        }
    }
    static std::uint64_t mmio_read(uc_engine*, std::uint64_t offset, unsigned size, void* region)
    {
        auto* r = static_cast<cpu::mmio_region*>(region);
        return r->self->bus_access(*r, false, offset, size, 0);
    }
    static void mmio_write(uc_engine*, std::uint64_t offset, unsigned size, std::uint64_t value, void* region)
    {
        auto* r = static_cast<cpu::mmio_region*>(region);
        r->self->bus_access(*r, true, offset, size, value);
    }
};

std::string guest_fault::message(const std::string& vecu) const
{
    std::string m = vecu + ": " + kind + " at PC " + hex(pc);
    if (!pc_exact)
        m += block_end > pc ? " (an instruction of the block " + hex(pc) + "…" + hex(block_end - 1) + ")"
                            : std::string(" (imprecise: the access was shortly before)");
    m += ": " + detail;
    if (address) m += " " + hex(*address);
    m += " at t = " + format_time(time) + ". ";
    if (kind == "undefined instruction")
        m += "The firmware executed an encoding the Cortex-A15 does not define (or VFP/NEON while FPEXC.EN is clear)";
    else
        m += "No memory or peripheral decodes this address (memory map: docs/vp-memory-map.md)";
    m += "; debug it with vp-run --gdb PORT, or set \"on_fault\": \"guest\" to enter the firmware's exception vector.";
    return m;
}

std::string libunicorn_version()
{
    const unsigned v = uc_version(nullptr, nullptr);
    return std::to_string(v >> 24) + "." + std::to_string((v >> 16) & 0xFF) + "." + std::to_string((v >> 8) & 0xFF);
}

std::string libunicorn_library()
{
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&uc_version), &info) && info.dli_fname) return info.dli_fname;
    return "";
}

bool libunicorn_sizes_translation_buffer()
{
#ifdef ADAS_UC_TCG_BUFFER_SIZE
    return uc_version(nullptr, nullptr) >= UC_MAKE_VERSION(2, 1);
#else
    return false;
#endif
}

std::uint64_t translation_buffer_bytes(const cpu_config& config)
{
    if (!libunicorn_sizes_translation_buffer()) return fixed_translation_buffer;
    return config.translation_buffer ? config.translation_buffer : default_translation_buffer;
}

cpu::cpu(sc_core::sc_module_name name, vecu_context& ctx, const cpu_config& config)
    : sc_core::sc_module(name), bus("bus"), ctx_(ctx), config_(config), keeper_(config.clock_hz),
      block_cache_(block_cache_size)
{
    const std::uint64_t tb_bytes = translation_buffer_bytes(config_);
    translation_buffer_ = tb_bytes;
    reserve_translation_buffer_or_throw(ctx_.name(), tb_bytes);
    check(uc_open(UC_ARCH_ARM, UC_MODE_ARM, &uc_), "uc_open");
#ifdef ADAS_UC_TCG_BUFFER_SIZE
    if (libunicorn_sizes_translation_buffer())
        check(uc_ctl_set_tcg_buffer_size(uc_, static_cast<std::uint32_t>(tb_bytes)), "sizing the translation buffer");
#endif
    check(uc_ctl_set_cpu_model(uc_, UC_CPU_ARM_CORTEX_A15), "selecting the Cortex-A15 model");
    uc_hook h;
    check(uc_hook_add(uc_, &h, UC_HOOK_BLOCK, reinterpret_cast<void*>(&cpu_hooks::block), this, 1, 0), "block hook");
    check(uc_hook_add(uc_, &h, UC_HOOK_INTR, reinterpret_cast<void*>(&cpu_hooks::interrupt), this, 1, 0), "interrupt hook");
    check(uc_hook_add(uc_, &h, UC_HOOK_MEM_INVALID, reinterpret_cast<void*>(&cpu_hooks::invalid_memory), this, 1, 0),
          "memory fault hook");
    irq_in.set_handler([this](bool level) {
        if (level) request_stop();
    });
    fiq_in.set_handler([this](bool level) {
        if (level) request_stop();
    });
    tx_.set_data_ptr(tx_data_.data());
    tx_.set_byte_enable_ptr(nullptr);
    tx_.set_dmi_allowed(false);
}

cpu::~cpu()
{
    if (uc_) uc_close(uc_);
}

void cpu::check(int err, const char* what) const
{
    if (err != UC_ERR_OK)
        throw error(ctx_.name() + ": libunicorn: " + what + " failed: " + uc_strerror(static_cast<uc_err>(err)));
}

void cpu::connect(router& bus_map)
{
    router_ = &bus_map;
    bus.bind(bus_map.in);
}

void cpu::end_of_elaboration()
{
    if (!router_) throw error(ctx_.name() + ": CPU not connected to a bus");
    for (const auto& r : router_->regions()) {
        if (r.base % 4096 != 0 || r.size % 4096 != 0)
            throw error(ctx_.name() + ": region " + r.name + " is not 4 KiB aligned (libunicorn maps pages)");
        tlm::tlm_generic_payload tx;
        tlm::tlm_dmi dmi;
        tx.set_address(r.base);
        tx.set_command(tlm::TLM_READ_COMMAND);
        if (bus->get_direct_mem_ptr(tx, dmi) && dmi.get_start_address() == r.base &&
            dmi.get_end_address() == r.base + r.size - 1) {
            const bool ro = !dmi.is_write_allowed();
            check(uc_mem_map_ptr(uc_, r.base, r.size, ro ? (UC_PROT_READ | UC_PROT_EXEC) : UC_PROT_ALL, dmi.get_dmi_ptr()),
                  ("mapping " + r.name).c_str());
            host_memory_.push_back({r.base, r.size, dmi.get_dmi_ptr(), ro});
        } else {
            mmio_.push_back(std::make_unique<mmio_region>(mmio_region{this, r.base, router_->target_of(r)}));
            check(uc_mmio_map(uc_, r.base, r.size, reinterpret_cast<uc_cb_mmio_read_t>(&cpu_hooks::mmio_read), mmio_.back().get(),
                              reinterpret_cast<uc_cb_mmio_write_t>(&cpu_hooks::mmio_write), mmio_.back().get()),
                  ("mapping MMIO " + r.name).c_str());
        }
    }
}

void cpu::reset(std::uint32_t entry)
{
    // SVC mode, A/I/F masked: the A15's reset state. Banked registers of other modes stay zero.
    write_register(UC_ARM_REG_CPSR, 0x1D3);
    if (config_.vfp_at_reset) write_register(UC_ARM_REG_FPEXC, 1u << 30);
    write_register(UC_ARM_REG_PC, entry);
    fault_.reset();
    debug_hit_.reset();
}

std::uint32_t cpu::count_block(std::uint64_t addr, std::uint32_t size, bool& thumb)
{
    // A block is ARM or Thumb as a whole; the state is read only when a block is seen for the first time.
    thumb = (read_register(UC_ARM_REG_CPSR) & cpsr_t) != 0;
    if (!thumb) return size / 4;
    const std::uint8_t* code = host_pointer(static_cast<std::uint32_t>(addr), size);
    if (code) return arm::count_insns(code, size, true);
    std::vector<std::uint8_t> buf(size);
    if (uc_mem_read(uc_, addr, buf.data(), size) != UC_ERR_OK) return size / 2;
    return arm::count_insns(buf.data(), size, true);
}

void cpu::on_block(std::uint64_t addr, std::uint32_t size)
{
    const bool unmasked = poll_unmask_ && interrupt_unmasked();
    if (cycles_ >= budget_end_ || stop_requested_ || unmasked) [[unlikely]] {
        // A pending interrupt just unmasked (cpsie, exception return) ends the budget, not only this
        // uc_emu_start: the caller takes it before the next instruction.
        if (unmasked) stop_requested_ = true;
        stopped_at_boundary_ = true;
        uc_emu_stop(uc_);
        return;
    }
    block_info& b = block_cache_[(addr >> 1) & (block_cache_size - 1)];
    if (b.addr != addr || b.size != size) [[unlikely]] {
        b.addr = addr;
        b.size = size;
        b.insns = count_block(addr, size, b.thumb);
    }
    block_valid_ = true;
    block_start_ = static_cast<std::uint32_t>(addr);
    block_bytes_ = size;
    block_insns_ = b.insns;
    block_thumb_ = b.thumb;
    block_first_cycle_ = cycles_;
    cycles_ += b.insns;
}

bool cpu::interrupt_unmasked() const
{
    // The lines first: once the handler has acknowledged its device no line is high, and the CPSR (a call through
    // libunicorn's register dispatch, ≈ 50 ns) is not read at every block of the rest of the handler.
    const bool irq = irq_in.level(), fiq = fiq_in.level();
    if (!irq && !fiq) return false;
    const std::uint32_t cpsr = read_register(UC_ARM_REG_CPSR);
    return (irq && !(cpsr & cpsr_i)) || (fiq && !(cpsr & cpsr_f));
}

std::uint64_t cpu::bus_access(const mmio_region& r, bool write, std::uint64_t offset, unsigned size, std::uint64_t value)
{
    // Timed at the start of the access's block: libunicorn 2.0.1 does not tell which instruction of the block
    // is accessing, so MMIO time has block granularity (a few instructions; documented in docs/vp.md).
    ++mmio_accesses_;
    tx_.set_command(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    tx_.set_address(offset);
    tx_.set_data_length(size);
    tx_.set_streaming_width(size);
    tx_.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    std::memcpy(tx_data_.data(), &value, sizeof value);
    sc_core::sc_time delay = ctx_.delay_of(keeper_.time_at(block_first_cycle_));
    r.target->b_transport(tx_, delay); // the router's decoding, done once per page (router::target_of)
    if (tx_.is_response_error()) {
        // An external abort: taken after the block (imprecise, as external aborts on ARM often are).
        if (!bus_error_) bus_error_ = memory_fault{write ? UC_MEM_WRITE : UC_MEM_READ, r.base + offset, static_cast<int>(size)};
        stop_requested_ = true;
        return 0;
    }
    std::uint64_t v = 0;
    if (!write) std::memcpy(&v, tx_data_.data(), size);
    return v;
}

void cpu::correct_partial_block(std::uint32_t pc)
{
    if (!block_valid_ || pc < block_start_ || pc - block_start_ >= block_bytes_) return;
    const std::uint8_t* code = host_pointer(block_start_, block_bytes_);
    const unsigned done = block_thumb_ ? (code ? arm::count_insns(code, pc - block_start_, true) : (pc - block_start_) / 2)
                                       : (pc - block_start_) / 4;
    cycles_ -= block_insns_ - done;
    block_valid_ = false;
}

void cpu::drop_translations()
{
    for (const auto& m : host_memory_) uc_ctl_remove_cache(uc_, m.base, m.base + m.size);
}

cpu_stop cpu::run(std::uint64_t budget_end)
{
    const auto t0 = std::chrono::steady_clock::now();
    budget_end_ = budget_end;
    stop_requested_ = false; // requests made between budgets were handled by the caller
    cpu_stop result = cpu_stop::budget;
    std::vector<uc_hook> step_hooks;
    unsigned idle_returns = 0; // uc_emu_start calls that did nothing (a guard against spinning forever)
    if (step_pending_) {
        // One instruction: a code hook on every address that can hold code (the memories: code cannot run from
        // MMIO), with the cached translations of those memories dropped so that every block is retranslated with
        // it (uc_emu_start's count would leave a slow hook installed for good). Not a full TB flush: libunicorn
        // 2.0.1's tb_flush resets the whole 1 GiB translation buffer with a memset, 2-3 s per step.
        step_pending_ = false;
        stepping_ = true;
        step_hits_ = 0;
        for (const auto& m : host_memory_) {
            uc_hook h = 0;
            check(uc_hook_add(uc_, &h, UC_HOOK_CODE, reinterpret_cast<void*>(&cpu_hooks::step), this, m.base,
                              m.base + m.size - 1),
                  "step hook");
            step_hooks.push_back(h);
        }
        drop_translations();
        budget_end_ = ~0ull;
    }
    for (;;) {
        if (!stepping_ && (cycles_ >= budget_end_ || stop_requested_)) break;
        const std::uint32_t cpsr = read_register(UC_ARM_REG_CPSR);
        const bool thumb = cpsr & cpsr_t;
        const std::uint32_t pc_start = pc();
        if (skip_breakpoint_at_ && *skip_breakpoint_at_ != pc_start) skip_breakpoint_at_.reset();
        poll_unmask_ = !stepping_ && ((irq_in.level() && (cpsr & cpsr_i)) || (fiq_in.level() && (cpsr & cpsr_f)));
        stopped_at_boundary_ = false;
        block_valid_ = false;
        exception_intno_.reset();
        memory_fault_.reset();
        const std::uint64_t cycles_before = cycles_;
        const uc_err err = uc_emu_start(uc_, thumb ? (pc_start | 1u) : pc_start, never, 0, 0);
        const std::uint32_t pc_now = pc();

        bool keep_running = true;
        if (memory_fault_) {
            keep_running = handle_memory_fault();
            if (!keep_running) result = cpu_stop::fault;
        } else if (err == UC_ERR_INSN_INVALID) {
            correct_partial_block(pc_now);
            const bool t = read_register(UC_ARM_REG_CPSR) & cpsr_t;
            std::uint16_t hw = 0;
            read_memory(pc_now, reinterpret_cast<std::uint8_t*>(&hw), 2);
            const bool wide = t && arm::thumb_insn_size(hw) == 4;
            guest_fault f{"undefined instruction", "undefined encoding", pc_now, true, 0, std::nullopt, local_time()};
            keep_running = handle_fault(f, arm_exception::undefined, pc_now, wide);
            if (!keep_running) result = cpu_stop::fault;
        } else if (err != UC_ERR_OK) {
            correct_partial_block(pc_now);
            guest_fault f{"CPU exception", std::string("libunicorn stopped: ") + uc_strerror(err), pc_now, true, 0, std::nullopt,
                          local_time()};
            fault_ = f;
            result = cpu_stop::fault;
            keep_running = false;
        } else if (exception_intno_) {
            keep_running = handle_exception_hook(pc_now);
            if (!keep_running) result = fault_ ? cpu_stop::fault : cpu_stop::debug;
        } else if (stopped_at_boundary_) {
            // Budget end or stop request: the loop condition decides.
        } else if (debug_hit_) {
            correct_partial_block(pc_now);
        } else {
            // uc_emu_start returned on its own: WFI/WFE (libunicorn halts with the PC past it).
            correct_partial_block(pc_now);
            const bool t = read_register(UC_ARM_REG_CPSR) & cpsr_t;
            bool wait = false;
            if (t) {
                std::uint16_t hw[2] = {0, 0};
                wait = (read_memory(pc_now - 2, reinterpret_cast<std::uint8_t*>(hw), 2) && arm::is_thumb_wait(hw[0])) ||
                       (read_memory(pc_now - 4, reinterpret_cast<std::uint8_t*>(hw), 4) && arm::is_thumb_wait(hw[0], hw[1]));
            } else {
                std::uint32_t w = 0;
                wait = read_memory(pc_now - 4, reinterpret_cast<std::uint8_t*>(&w), 4) && arm::is_arm_wait(w);
            }
            if (wait) {
                result = cpu_stop::wfi;
                keep_running = false;
            } else if (cycles_ == cycles_before && pc_now == pc_start && ++idle_returns > 3) {
                fault_ = guest_fault{"CPU exception", "libunicorn returns without executing anything", pc_now, true, 0,
                                     std::nullopt, local_time()};
                result = cpu_stop::fault;
                keep_running = false;
            }
        }
        if (bus_error_ && keep_running) {
            const memory_fault b = *bus_error_;
            bus_error_.reset();
            guest_fault f{"data abort", std::string("bus error (imprecise) on ") + (b.type == UC_MEM_WRITE ? "write to" : "read of"),
                          pc_now, false, pc_now, static_cast<std::uint32_t>(b.address), local_time()};
            keep_running = handle_fault(f, arm_exception::data_abort, pc_now);
            if (!keep_running) result = cpu_stop::fault;
        }
        if (stepping_) {
            // Whatever ended the instruction (a fault entering its vector, an SVC, WFI), the step is done.
            if (result == cpu_stop::budget) result = cpu_stop::debug;
            break;
        }
        if (debug_hit_) {
            result = cpu_stop::debug;
            break;
        }
        if (!keep_running) break;
    }
    if (stepping_) {
        stepping_ = false;
        for (uc_hook h : step_hooks) uc_hook_del(uc_, h);
        drop_translations(); // and back to blocks without the per-instruction hook
        if (!debug_hit_) debug_hit_ = debug_event{debug_event::kind::step, pc()};
    }
    if (debug_hit_) {
        debug_ = *debug_hit_;
        debug_hit_.reset();
        result = cpu_stop::debug;
    }
    stop_requested_ = false;
    host_ns_ += static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
    return result;
}

bool cpu::handle_exception_hook(std::uint32_t pc_now)
{
    const std::uint32_t no = *exception_intno_;
    exception_intno_.reset();
    correct_partial_block(pc_now);
    switch (no) {
    case excp_swi:
        enter_exception(arm_exception::svc, pc_now); // the PC is already past the SVC
        return true;
    case excp_bkpt:
        // BKPT: a debugger's breakpoint when one is attached (the vECU decides), else a prefetch abort.
        return handle_fault({"prefetch abort", "BKPT instruction", pc_now, true, 0, std::nullopt, local_time()},
                            arm_exception::prefetch_abort, pc_now);
    case excp_udef:
    case excp_hvc:
    case excp_smc:
        return handle_fault({"undefined instruction", "undefined or unsupported encoding", pc_now, true, 0, std::nullopt, local_time()},
                            arm_exception::undefined, pc_now);
    case excp_prefetch_abort:
        return handle_fault({"prefetch abort", "instruction fetch fault", pc_now, true, 0, pc_now, local_time()},
                            arm_exception::prefetch_abort, pc_now);
    case excp_data_abort:
        return handle_fault({"data abort", "alignment or permission fault", pc_now, true, 0, std::nullopt, local_time()},
                            arm_exception::data_abort, pc_now);
    default:
        fault_ = guest_fault{"CPU exception", "unhandled exception number " + std::to_string(no), pc_now, true, 0,
                             std::nullopt, local_time()};
        return false;
    }
}

bool cpu::handle_memory_fault()
{
    const memory_fault m = *memory_fault_;
    memory_fault_.reset();
    const auto addr = static_cast<std::uint32_t>(m.address);
    const bool fetch = m.type == UC_MEM_FETCH_UNMAPPED || m.type == UC_MEM_FETCH_PROT;
    if (fetch) {
        // The block at the fetch address was never entered: the counted blocks all completed.
        block_valid_ = false;
        write_register(UC_ARM_REG_PC, addr);
        return handle_fault({"prefetch abort", "instruction fetch from unmapped address", addr, true, 0, addr, local_time()},
                            arm_exception::prefetch_abort, addr);
    }
    const bool write = m.type == UC_MEM_WRITE_UNMAPPED || m.type == UC_MEM_WRITE_PROT;
    const bool prot = m.type == UC_MEM_WRITE_PROT || m.type == UC_MEM_READ_PROT;
    std::string detail = std::string(write ? "write to " : "read of ") + (prot ? "read-only address" : "unmapped address");
    // libunicorn 2.0.1 leaves the PC at the start of the block: find the faulting load/store by decoding.
    std::uint32_t pc_fault = block_valid_ ? block_start_ : pc();
    bool exact = false;
    if (block_valid_ && !block_thumb_) {
        arm::reg_file regs;
        for (int i = 0; i < 13; ++i) regs.r[i] = read_register(UC_ARM_REG_R0 + i);
        regs.r[13] = read_register(UC_ARM_REG_SP);
        regs.r[14] = read_register(UC_ARM_REG_LR);
        regs.r[15] = block_start_;
        regs.cpsr = read_register(UC_ARM_REG_CPSR);
        std::vector<std::uint32_t> words(block_bytes_ / 4);
        if (read_memory(block_start_, reinterpret_cast<std::uint8_t*>(words.data()), words.size() * 4)) {
            const auto idx = arm::find_faulting_access(words, block_start_, regs, addr, write,
                                                       [this](std::uint32_t a) { return mapped(a); });
            if (idx) {
                pc_fault = block_start_ + 4 * *idx;
                exact = true;
                cycles_ -= block_insns_ - *idx;
                block_valid_ = false;
            }
        }
    }
    const std::uint32_t block_end = block_start_ + block_bytes_;
    if (!exact) block_valid_ = false; // count kept as if the block completed: off by at most one block
    write_register(UC_ARM_REG_PC, pc_fault);
    return handle_fault({"data abort", detail + " (" + std::to_string(m.size) + " bytes)", pc_fault, exact, block_end, addr,
                         local_time()},
                        arm_exception::data_abort, pc_fault);
}

bool cpu::handle_fault(guest_fault f, arm_exception e, std::uint32_t preferred_return, bool thumb32)
{
    if (config_.on_fault == fault_policy::guest) {
        if (e == arm_exception::data_abort || e == arm_exception::prefetch_abort) {
            // Fault status "synchronous external abort" (MMU off), fault address in DFAR/IFAR.
            const bool data = e == arm_exception::data_abort;
            uc_arm_cp_reg fsr = cp15(5, 0, 0, data ? 0 : 1);
            fsr.val = 0x008 | ((data && f.detail.rfind("write", 0) == 0) ? (1u << 11) : 0u);
            uc_reg_write(uc_, UC_ARM_REG_CP_REG, &fsr);
            if (f.address) {
                uc_arm_cp_reg far = cp15(6, 0, 0, data ? 0 : 2);
                far.val = *f.address;
                uc_reg_write(uc_, UC_ARM_REG_CP_REG, &far);
            }
        }
        ctx_.log("info", basename(), f.message(ctx_.name()) + " Entering the guest's vector.", f.time);
        enter_exception(e, preferred_return, thumb32);
        return true;
    }
    fault_ = f;
    return false;
}

void cpu::enter_exception(arm_exception e, std::uint32_t preferred_return, bool thumb32)
{
    const std::uint32_t cpsr = read_register(UC_ARM_REG_CPSR);
    const bool thumb = cpsr & cpsr_t;
    std::uint32_t mode = 0, vector = 0, lr = 0, mask = cpsr_i;
    switch (e) {
    case arm_exception::undefined:
        mode = 0x1B, vector = 0x04, lr = preferred_return + (thumb ? (thumb32 ? 4 : 2) : 4);
        break;
    case arm_exception::svc: mode = 0x13, vector = 0x08, lr = preferred_return; break;
    case arm_exception::prefetch_abort: mode = 0x17, vector = 0x0C, lr = preferred_return + 4, mask |= cpsr_a; break;
    case arm_exception::data_abort: mode = 0x17, vector = 0x10, lr = preferred_return + 8, mask |= cpsr_a; break;
    case arm_exception::irq: mode = 0x12, vector = 0x18, lr = preferred_return + 4, mask |= cpsr_a; break;
    case arm_exception::fiq: mode = 0x11, vector = 0x1C, lr = preferred_return + 4, mask |= cpsr_a | cpsr_f; break;
    }
    uc_arm_cp_reg sctlr = cp15(1, 0, 0, 0);
    uc_reg_read(uc_, UC_ARM_REG_CP_REG, &sctlr);
    std::uint32_t base = 0xFFFF'0000u;
    if (!(sctlr.val & sctlr_v)) {
        uc_arm_cp_reg vbar = cp15(12, 0, 0, 0);
        uc_reg_read(uc_, UC_ARM_REG_CP_REG, &vbar);
        base = static_cast<std::uint32_t>(vbar.val);
    }
    std::uint32_t new_cpsr = (cpsr & ~(cpsr_mode_mask | cpsr_t | cpsr_it | cpsr_j | cpsr_e)) | mode | mask;
    if (sctlr.val & sctlr_te) new_cpsr |= cpsr_t;
    if (sctlr.val & sctlr_ee) new_cpsr |= cpsr_e;
    // Writing CPSR switches the register banks; SPSR and LR then are the new mode's.
    write_register(UC_ARM_REG_CPSR, new_cpsr);
    write_register(UC_ARM_REG_SPSR, cpsr);
    write_register(UC_ARM_REG_LR, lr);
    write_register(UC_ARM_REG_PC, base + vector);
}

bool cpu::take_interrupt()
{
    const std::uint32_t cpsr = read_register(UC_ARM_REG_CPSR);
    if (fiq_in.level() && !(cpsr & cpsr_f)) {
        enter_exception(arm_exception::fiq, pc());
        return true;
    }
    if (irq_in.level() && !(cpsr & cpsr_i)) {
        enter_exception(arm_exception::irq, pc());
        return true;
    }
    return false;
}

std::uint32_t cpu::pc() const { return read_register(UC_ARM_REG_PC); }

std::uint32_t cpu::read_register(int r) const
{
    std::uint32_t v = 0;
    uc_reg_read(uc_, r, &v);
    return v;
}

void cpu::write_register(int r, std::uint32_t v) { check(uc_reg_write(uc_, r, &v), "register write"); }

std::uint64_t cpu::read_register64(int r) const
{
    std::uint64_t v = 0;
    uc_reg_read(uc_, r, &v);
    return v;
}

void cpu::write_register64(int r, std::uint64_t v) { check(uc_reg_write(uc_, r, &v), "register write"); }

const std::uint8_t* cpu::host_pointer(std::uint32_t addr, std::size_t n) const
{
    for (const auto& m : host_memory_)
        if (addr >= m.base && addr - m.base < m.size && n <= m.size - (addr - m.base)) return m.data + (addr - m.base);
    return nullptr;
}

bool cpu::mapped(std::uint32_t addr) const { return router_ && router_->decode(addr) != nullptr; }

bool cpu::read_memory(std::uint32_t addr, std::uint8_t* out, std::size_t n)
{
    if (n == 0) return true;
    if (const auto* p = host_pointer(addr, n)) {
        std::memcpy(out, p, n);
        return true;
    }
    // Peripherals (or a range spanning regions): debug transport, which has no side effects.
    for (std::size_t done = 0; done < n;) {
        const std::uint32_t a = addr + static_cast<std::uint32_t>(done);
        if (const auto* p = host_pointer(a, 1)) {
            out[done++] = *p;
            continue;
        }
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_READ_COMMAND);
        tx.set_address(a);
        tx.set_data_ptr(out + done);
        tx.set_data_length(static_cast<unsigned>(n - done));
        tx.set_streaming_width(static_cast<unsigned>(n - done));
        const unsigned got = bus->transport_dbg(tx);
        if (got == 0) return false;
        done += got;
    }
    return true;
}

bool cpu::write_memory(std::uint32_t addr, const std::uint8_t* in, std::size_t n)
{
    for (const auto& m : host_memory_)
        if (addr >= m.base && addr - m.base < m.size && n <= m.size - (addr - m.base)) {
            std::memcpy(m.data + (addr - m.base), in, n);
            invalidate_code(addr, static_cast<std::uint32_t>(n));
            return true;
        }
    return false;
}

void cpu::invalidate_code(std::uint32_t addr, std::uint32_t len)
{
    uc_ctl_remove_cache(uc_, addr, static_cast<std::uint64_t>(addr) + len);
    for (auto& b : block_cache_)
        if (b.addr < static_cast<std::uint64_t>(addr) + len && addr < b.addr + b.size) b = block_info{};
}

void cpu::add_breakpoint(std::uint32_t addr)
{
    if (breakpoints_.count(addr)) return;
    uc_hook h;
    check(uc_hook_add(uc_, &h, UC_HOOK_CODE, reinterpret_cast<void*>(&cpu_hooks::breakpoint), this, addr, addr), "breakpoint");
    breakpoints_[addr] = h;
    uc_ctl_remove_cache(uc_, addr, static_cast<std::uint64_t>(addr) + 4); // retranslate with the hook
}

void cpu::remove_breakpoint(std::uint32_t addr)
{
    auto it = breakpoints_.find(addr);
    if (it == breakpoints_.end()) return;
    uc_hook_del(uc_, it->second);
    breakpoints_.erase(it);
    uc_ctl_remove_cache(uc_, addr, static_cast<std::uint64_t>(addr) + 4);
}

void cpu::add_watchpoint(std::uint32_t addr, std::uint32_t len, debug_event::kind kind)
{
    const int type = kind == debug_event::kind::watch_write  ? UC_HOOK_MEM_WRITE
                     : kind == debug_event::kind::watch_read ? UC_HOOK_MEM_READ
                                                             : (UC_HOOK_MEM_READ | UC_HOOK_MEM_WRITE);
    uc_hook h;
    check(uc_hook_add(uc_, &h, type, reinterpret_cast<void*>(&cpu_hooks::watch), this, addr,
                      static_cast<std::uint64_t>(addr) + (len ? len : 1) - 1),
          "watchpoint");
    watchpoints_.push_back({addr, len ? len : 1, kind, h});
}

void cpu::remove_watchpoint(std::uint32_t addr, std::uint32_t len, debug_event::kind kind)
{
    for (auto it = watchpoints_.begin(); it != watchpoints_.end(); ++it)
        if (it->addr == addr && it->len == (len ? len : 1) && it->kind == kind) {
            uc_hook_del(uc_, it->hook);
            watchpoints_.erase(it);
            return;
        }
}

void cpu::resume_from_debug() { skip_breakpoint_at_ = pc(); }

} // namespace adas::vp
