#include "adas/vp/sysctrl.h"

namespace adas::vp {

sysctrl::sysctrl(sc_core::sc_module_name name, vecu_context& ctx, quantum_keeper clock, std::uint32_t ram_bytes,
                 std::function<void(std::uint32_t)> on_exit)
    : peripheral(name, ctx), id(regs_, "ID", 0x00, id_value, reg_access::read_only),
      version(regs_, "VERSION", 0x04, 0x0001'0000, reg_access::read_only),
      exit_code(regs_, "EXIT", 0x08, 0, reg_access::write_only), cycle_lo(regs_, "CYCLE_LO", 0x0C, 0, reg_access::read_only),
      cycle_hi(regs_, "CYCLE_HI", 0x10, 0, reg_access::read_only), time_lo(regs_, "TIME_LO", 0x14, 0, reg_access::read_only),
      time_hi(regs_, "TIME_HI", 0x18, 0, reg_access::read_only), trace(regs_, "TRACE", 0x1C, 0, reg_access::write_only),
      clock_hz(regs_, "CLOCK_HZ", 0x20, static_cast<std::uint32_t>(clock.clock_hz()), reg_access::read_only),
      ram_size(regs_, "RAM_SIZE", 0x24, ram_bytes, reg_access::read_only), scratch(regs_, "SCRATCH", 0x28, 0),
      clock_(clock), on_exit_(std::move(on_exit))
{
    exit_code.on_write([this](std::uint32_t v) {
        if (on_exit_) on_exit_(v);
    });
    // The 64-bit counters are read low word first; the high word is latched then, so the pair is consistent.
    cycle_lo.on_read(
        [this] {
            const std::uint64_t c = clock_.cycle_at(now());
            cycle_hi_latch_ = static_cast<std::uint32_t>(c >> 32);
            return static_cast<std::uint32_t>(c);
        },
        true);
    cycle_hi.on_read([this] { return cycle_hi_latch_; });
    time_lo.on_read(
        [this] {
            const auto ns = static_cast<std::uint64_t>(now().time_since_epoch().count());
            time_hi_latch_ = static_cast<std::uint32_t>(ns >> 32);
            return static_cast<std::uint32_t>(ns);
        },
        true);
    time_hi.on_read([this] { return time_hi_latch_; });
    trace.on_write([this](std::uint32_t v) { trace_.push_back({now(), v}); });
}

std::vector<trace_record> sysctrl::take_trace()
{
    std::vector<trace_record> out;
    if (!trace_.empty()) out.swap(trace_);
    return out;
}

} // namespace adas::vp
