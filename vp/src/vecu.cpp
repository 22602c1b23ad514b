#include "adas/vp/vecu.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "adas/core/error.h"
#include "adas/vp/calibration.h"
#include "adas/vp/gdb_server.h"
#include "adas/vp/memory_map.h"

namespace adas::vp {

namespace {
namespace mm = memory_map;
constexpr std::size_t uart_history_limit = 4u << 20; // what tests and the FMU can read back; the sinks get all

std::string hex(std::uint64_t v)
{
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%08llx", static_cast<unsigned long long>(v));
    return buf;
}

std::string mib(std::uint64_t bytes)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g MiB", static_cast<double>(bytes) / (1 << 20));
    return buf;
}

cpu_config sized_for(cpu_config config, const std::optional<elf_image>& firmware)
{
    if (config.translation_buffer != 0 || !firmware) return config;
    // 64 bytes of buffer per byte of executable segments, in whole MiB, 8 to 256 MiB: room for the translations
    // of all the code (docs/vp.md "Memory the host needs"), so a full buffer (every translation dropped) is rare.
    std::uint64_t code = 0;
    for (const auto& s : firmware->segments)
        if (s.flags & 1u) code += s.mem_size;
    constexpr std::uint64_t one_mib = 1u << 20;
    config.translation_buffer = std::clamp((code * 64 + one_mib - 1) / one_mib * one_mib, 8 * one_mib, 256 * one_mib);
    return config;
}

} // namespace

std::filesystem::path trace_names_beside(const std::filesystem::path& trace_file)
{
    std::string name = trace_file.filename().string();
    const std::string suffix = ".trace.csv";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        name.erase(name.size() - suffix.size());
    else
        name = trace_file.stem().string();
    return trace_file.parent_path() / (name + ".names.json");
}

vecu::vecu(sc_core::sc_module_name name, const vecu_config& config)
    : sc_core::sc_module(name), config_(config), ctx_(basename()), bus_("bus"), ram_("ram", config.ram_size),
      vic_("vic", ctx_), timer01_("timer01", ctx_, config.timclk_hz), timer23_("timer23", ctx_, config.timclk_hz),
      uart0_("uart0", ctx_),
      sysctrl_("sysctrl", ctx_, quantum_keeper(config.cpu.clock_hz), static_cast<std::uint32_t>(config.ram_size),
               [this](std::uint32_t code) { on_exit(code); }),
      can0_("can0", ctx_),
      image_(config.firmware.empty() ? std::optional<elf_image>() : std::optional<elf_image>(load_elf(config.firmware))),
      cpu_("cpu", ctx_, sized_for(config.cpu, image_))
{
    if (config.ram_size > mm::sysctrl_base)
        throw error(ctx_.name() + ": RAM of " + mib(config.ram_size) + " would overlap the peripherals at " + hex(mm::sysctrl_base));
    bus_.map(mm::ram_base, config.ram_size, ram_.in, "ram");
    if (config.rom) {
        rom_ = std::make_unique<memory>("rom", config.rom->size, true);
        bus_.map(config.rom->base, config.rom->size, rom_->in, "rom");
    }
    bus_.map(mm::sysctrl_base, mm::peripheral_size, sysctrl_.in, "sysctrl");
    bus_.map(mm::vic_base, mm::peripheral_size, vic_.in, "vic");
    bus_.map(mm::timer01_base, mm::peripheral_size, timer01_.in, "timer01");
    bus_.map(mm::timer23_base, mm::peripheral_size, timer23_.in, "timer23");
    bus_.map(mm::uart0_base, mm::peripheral_size, uart0_.in, "uart0");
    bus_.map(mm::can0_base, mm::peripheral_size, can0_.in, "can0");
    cpu_.connect(bus_);

    timer01_.irq.bind(vic_.source[mm::irq_timer01]);
    timer23_.irq.bind(vic_.source[mm::irq_timer23]);
    uart0_.irq.bind(vic_.source[mm::irq_uart0]);
    can0_.irq.bind(vic_.source[mm::irq_can0]);
    vic_.irq.bind(cpu_.irq_in);
    vic_.fiq.bind(cpu_.fiq_in);
    // A timer programmed during a budget may expire before the budget's end: shorten it.
    ctx_.events().on_earlier_event([this](sim_time t) { cpu_.limit_budget(cpu_.keeper().cycle_at(t)); });

    if (!config.uart.file.empty()) {
        uart_file_.open(config.uart.file, std::ios::binary | std::ios::trunc);
        if (!uart_file_) throw error(ctx_.name() + ": cannot write the UART output file " + config.uart.file.string());
    }
    if (!config.trace_file.empty()) {
        trace_file_.open(config.trace_file, std::ios::trunc);
        if (!trace_file_) throw error(ctx_.name() + ": cannot write the trace file " + config.trace_file.string());
        trace_file_ << "time_ns,value\n";
        if (!config.trace_names.empty()) {
            namespace fs = std::filesystem;
            const auto names = trace_names_beside(config.trace_file);
            std::error_code ec;
            const bool same = fs::equivalent(config.trace_names, names, ec); // false when names is new
            ec.clear();
            if (!same) fs::copy_file(config.trace_names, names, fs::copy_options::overwrite_existing, ec);
            if (ec)
                throw error(ctx_.name() + ": cannot copy the trace_names file " + config.trace_names.string() + " to " +
                            names.string() + ": " + ec.message() + " (oil-gen writes it when the firmware is built)");
        }
    }
    if (config.gdb_port != 0) {
        gdb_ = std::make_unique<gdb_server>(ctx_, cpu_, config.gdb_port < 0 ? 0 : config.gdb_port);
        if (config.gdb_wait) {
            debug_halted_ = true;
            debug_initial_ = true;
        }
    }
    // Loading needs no bus: the image goes straight into host memory, and the CPU maps that memory at the end
    // of elaboration.
    if (image_) {
        apply_calibration(*image_, config.calibration, ctx_.name());
        load(*image_);
    }
}

vecu::~vecu() = default;

int vecu::gdb_port() const { return gdb_ ? gdb_->port() : 0; }

void vecu::load_firmware() { load(load_elf(config_.firmware)); }

void vecu::load(const elf_image& image)
{
    for (const auto& s : image.segments) {
        memory* target = nullptr;
        std::uint64_t base = 0;
        if (std::uint64_t{s.address} + s.mem_size <= ram_.size()) {
            target = &ram_;
        } else if (rom_ && s.address >= config_.rom->base &&
                   std::uint64_t{s.address} + s.mem_size <= config_.rom->base + rom_->size()) {
            target = rom_.get();
            base = config_.rom->base;
        }
        if (!target)
            throw error(image.path + ": segment at " + hex(s.address) + " (" + std::to_string(s.mem_size) +
                        " bytes) does not fit into " + name() + "'s RAM [0, " + mib(ram_.size()) + ")" +
                        (rom_ ? " or ROM" : "") + "; raise \"ram_size\" in the platform file or link the firmware lower");
        target->write(s.address - base, s.data);
        target->fill_zero(s.address - base + s.data.size(), s.mem_size - s.data.size());
    }
    image_ = image;
    vic_.reset();
    timer01_.reset();
    timer23_.reset();
    uart0_.reset();
    can0_.reset();
    cpu_.reset(image.entry);
    state_ = vecu_state::running;
    exit_requested_ = false;
    sleeping_ = false;
    note_boundary();
}

void vecu::on_exit(std::uint32_t code)
{
    exit_requested_ = true;
    exit_code_ = code;
    cpu_.request_stop();
}

void vecu::run_until(sim_time end)
{
    // The quantum starts where the last one ended. The vECU's own thread sets it, so the SystemC thread does not
    // write into this vECU's cache lines between quanta (that cost ~1 µs a quantum on the worker's core).
    ctx_.set_quantum_start(quantum_start_);
    run_quantum(end);
    quantum_start_ = end;
    note_boundary();
}

void vecu::note_boundary()
{
    const bool pending = state_ != vecu_state::running || uart0_.has_output() || ctx_.has_log() || sysctrl_.has_trace();
    if (boundary_.pending != pending) boundary_.pending = pending;
    if (boundary_.state != state_) boundary_.state = state_;
}

void vecu::run_quantum(sim_time end)
{
    const quantum_keeper& qk = cpu_.keeper();
    const std::uint64_t end_cycle = qk.cycle_at(end);
    for (;;) {
        if (gdb_ && state_ == vecu_state::running && !debug_halted_ && interrupt_requested()) {
            debug_halted_ = true;
            debug_signal_ = 2; // SIGINT
            debug_event_ = {};
        }
        if (debug_halted_) {
            serve_debugger();
            continue;
        }
        if (state_ != vecu_state::running) return; // exited, faulted or killed: its clock stops there
        const std::uint64_t now = cpu_.cycles();
        if (now >= end_cycle) return;
        ctx_.events().run_due(cpu_.local_time());
        if (sleeping_) {
            if (cpu_.interrupt_pending() || step_armed_) {
                sleeping_ = false;
            } else {
                // WFI: skip to the next event (or the quantum end) instead of spinning the host.
                std::uint64_t until = end_cycle;
                if (const auto next = ctx_.events().next()) until = std::min(until, qk.cycle_at(*next));
                if (until > now) cpu_.add_idle_cycles(until - now);
                continue;
            }
        }
        if (!step_armed_ && cpu_.take_interrupt()) ++interrupts_;
        const cpu_stop why = cpu_.run(qk.budget_end(end, ctx_.events().next()));
        step_armed_ = false;
        if (exit_requested_) {
            state_ = vecu_state::exited;
            if (gdb_) gdb_->report_exit(exit_code_);
            continue;
        }
        switch (why) {
        case cpu_stop::budget: break;
        case cpu_stop::wfi: sleeping_ = true; break;
        case cpu_stop::fault: {
            const guest_fault& f = *cpu_.fault();
            if (gdb_ && gdb_->connected()) {
                // A debugger is attached: show it the fault as a signal instead of ending the run.
                ctx_.log("error", "", f.message(name()), f.time);
                debug_halted_ = true;
                debug_signal_ = f.kind == "undefined instruction" ? 4 : 11; // SIGILL : SIGSEGV
                debug_event_ = {};
            } else {
                state_ = vecu_state::faulted;
                fault_message_ = f.message(name());
            }
            break;
        }
        case cpu_stop::debug:
            debug_halted_ = true;
            debug_signal_ = 5; // SIGTRAP
            debug_event_ = cpu_.last_debug_event();
            break;
        }
    }
}

bool vecu::interrupt_requested()
{
    if (halt_request_.exchange(false)) return true;
    // Ctrl-C from gdb: look at the socket at most every 5 ms of wall time (a recv per budget would cost).
    const auto now = std::chrono::steady_clock::now();
    if (now - last_gdb_poll_ < std::chrono::milliseconds(5)) return false;
    last_gdb_poll_ = now;
    return gdb_->poll_interrupt();
}

void vecu::serve_debugger()
{
    const gdb_resume how = gdb_->serve_stopped(gdb_stop{debug_signal_, debug_event_}, debug_initial_);
    debug_initial_ = false;
    debug_halted_ = false;
    debug_event_ = {};
    switch (how) {
    case gdb_resume::step:
        cpu_.resume_from_debug();
        cpu_.single_step();
        step_armed_ = true; // no interrupt is taken before the stepped instruction
        break;
    case gdb_resume::run:
    case gdb_resume::detach: cpu_.resume_from_debug(); break;
    case gdb_resume::kill:
        state_ = vecu_state::killed;
        ctx_.log("info", "", "killed by gdb", cpu_.local_time());
        break;
    }
}

void vecu::write_console(const std::string& text)
{
    if (config_.uart.console_prefix.empty()) {
        std::fwrite(text.data(), 1, text.size(), stdout);
        return;
    }
    // Whole lines only, each with the prefix, so that several vECUs' output interleaves readably.
    console_partial_ += text;
    std::size_t start = 0;
    for (std::size_t nl; (nl = console_partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
        const std::string line = config_.uart.console_prefix + console_partial_.substr(start, nl + 1 - start);
        std::fwrite(line.data(), 1, line.size(), stdout);
    }
    console_partial_.erase(0, start);
}

void vecu::end_quantum()
{
    if (boundary_.pending) flush_outputs();
}

void vecu::flush_outputs()
{
    if (state_ != vecu_state::running) can0_.stop_receiving(); // nobody will run its events any more
    const std::string out = uart0_.take_output();
    if (!out.empty()) {
        if (uart_history_.size() < uart_history_limit) uart_history_ += out;
        if (uart_file_.is_open()) uart_file_.write(out.data(), static_cast<std::streamsize>(out.size()));
        if (config_.uart.console) write_console(out);
    }
    const std::string log = ctx_.take_log();
    if (!log.empty()) std::fwrite(log.data(), 1, log.size(), stderr);
    for (const auto& t : sysctrl_.take_trace()) {
        if (trace_history_.size() < (1u << 20)) trace_history_.push_back(t);
        if (trace_file_.is_open()) trace_file_ << t.time.time_since_epoch().count() << "," << t.value << "\n";
    }
    check_output_files();
}

void vecu::check_output_files() const
{
    // A stream that failed a write stays failed: what it buffered after that is lost, so the run stops here.
    const auto failed = [&](const char* what, const std::filesystem::path& file) {
        throw error(ctx_.name() + ": writing the " + what + " " + file.string() +
                    " failed (is the disk full, or the file over a size limit?)");
    };
    if (uart_file_.is_open() && !uart_file_) failed("UART output file", config_.uart.file);
    if (trace_file_.is_open() && !trace_file_) failed("trace file", config_.trace_file);
}

void vecu::finish()
{
    flush_outputs();
    if (gdb_ && gdb_->connected()) gdb_->report_exit(state_ == vecu_state::exited ? exit_code_ : 0); // the run is over
    if (config_.uart.console && !console_partial_.empty()) {
        const std::string line = config_.uart.console_prefix + console_partial_ + "\n";
        std::fwrite(line.data(), 1, line.size(), stdout);
        console_partial_.clear();
    }
    std::fflush(stdout);
    if (uart_file_.is_open()) uart_file_.flush();
    if (trace_file_.is_open()) trace_file_.flush();
    check_output_files();
}

vecu_stats vecu::stats() const
{
    vecu_stats s;
    s.instructions = cpu_.instructions();
    s.idle_cycles = cpu_.idle_cycles();
    s.cycles = cpu_.cycles();
    s.host_seconds = cpu_.host_seconds();
    s.local_time = cpu_.local_time();
    s.interrupts = interrupts_;
    s.mmio_accesses = cpu_.mmio_accesses();
    return s;
}

} // namespace adas::vp
