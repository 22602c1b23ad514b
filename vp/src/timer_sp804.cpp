#include "adas/vp/timer_sp804.h"

#include <string>

#include "adas/core/error.h"

namespace adas::vp {

namespace {
constexpr std::uint32_t ctl_oneshot = 1u << 0;
constexpr std::uint32_t ctl_size32 = 1u << 1;
constexpr std::uint32_t ctl_prescale = 3u << 2;
constexpr std::uint32_t ctl_inten = 1u << 5;
constexpr std::uint32_t ctl_periodic = 1u << 6;
constexpr std::uint32_t ctl_enable = 1u << 7;
constexpr std::uint32_t ctl_implemented = ctl_oneshot | ctl_size32 | ctl_prescale | ctl_inten | ctl_periodic | ctl_enable;
} // namespace

timer_sp804::counter::counter(register_bank& bank, unsigned i, std::uint32_t base)
    : load(bank, "Timer" + std::to_string(i) + "Load", base + 0x00, 0),
      value(bank, "Timer" + std::to_string(i) + "Value", base + 0x04, 0xFFFF'FFFFu, reg_access::read_only),
      control(bank, "Timer" + std::to_string(i) + "Control", base + 0x08, ctl_inten, reg_access::read_write, ctl_implemented),
      int_clr(bank, "Timer" + std::to_string(i) + "IntClr", base + 0x0C, 0, reg_access::write_only),
      ris(bank, "Timer" + std::to_string(i) + "RIS", base + 0x10, 0, reg_access::read_only),
      mis(bank, "Timer" + std::to_string(i) + "MIS", base + 0x14, 0, reg_access::read_only),
      bg_load(bank, "Timer" + std::to_string(i) + "BGLoad", base + 0x18, 0)
{
}

timer_sp804::timer_sp804(sc_core::sc_module_name name, vecu_context& ctx, std::uint64_t timclk_hz)
    : peripheral(name, ctx), timer1(regs_, 1, 0x00), timer2(regs_, 2, 0x20),
      itcr(regs_, "TimerITCR", 0xF00, 0, reg_access::read_write, 0),
      itop(regs_, "TimerITOP", 0xF04, 0, reg_access::write_only, 0),
      periph_id0(regs_, "TimerPeriphID0", 0xFE0, 0x04, reg_access::read_only),
      periph_id1(regs_, "TimerPeriphID1", 0xFE4, 0x18, reg_access::read_only),
      periph_id2(regs_, "TimerPeriphID2", 0xFE8, 0x14, reg_access::read_only),
      periph_id3(regs_, "TimerPeriphID3", 0xFEC, 0x00, reg_access::read_only),
      pcell_id0(regs_, "TimerPCellID0", 0xFF0, 0x0D, reg_access::read_only),
      pcell_id1(regs_, "TimerPCellID1", 0xFF4, 0xF0, reg_access::read_only),
      pcell_id2(regs_, "TimerPCellID2", 0xFF8, 0x05, reg_access::read_only),
      pcell_id3(regs_, "TimerPCellID3", 0xFFC, 0xB1, reg_access::read_only), timclk_hz_(timclk_hz)
{
    if (timclk_hz == 0 || timclk_hz > 1'000'000'000u)
        throw error(std::string(this->name()) + ": TIMCLK of " + std::to_string(timclk_hz) + " Hz is out of range (1 Hz … 1 GHz)");
    wire(state_[0], timer1, 1);
    wire(state_[1], timer2, 2);
}

timer_sp804::~timer_sp804() = default;

void timer_sp804::wire(state& s, counter& c, unsigned index)
{
    s.regs = &c;
    s.expiry = std::make_unique<timed_event>(ctx_.events(), std::string(basename()) + ".timer" + std::to_string(index),
                                             [this, &s](sim_time at) { expired(s, at); });
    c.load.on_write([this, &s](std::uint32_t v) {
        s.regs->load.value = v;
        restart(s, v, now()); // writing Load reloads the counter at once
    });
    c.bg_load.on_write([&s](std::uint32_t v) { s.regs->load.value = v; }); // takes effect at the next reload
    c.bg_load.on_read([&s] { return s.regs->load.value; });
    c.value.on_read([this, &s] { return current_value(s, now()); });
    c.control.on_write([this, &s](std::uint32_t v) {
        const sim_time t = now();
        if ((v & ctl_prescale) == ctl_prescale) warn_once("pre3", "TimerControl prescale 0b11 is undefined: using /256");
        const std::uint32_t current = current_value(s, t);
        s.regs->control.value = v & ctl_implemented;
        if (s.regs->control.value & ctl_enable) {
            const bool halted_oneshot = (s.regs->control.value & ctl_oneshot) && !s.running && current == 0;
            if (!halted_oneshot) restart(s, current, t); // keeps the value, re-times with the new prescale/size
        } else {
            stop(s, t);
        }
        update_irq();
    });
    c.int_clr.on_write([this, &s](std::uint32_t) {
        s.raw_irq = false;
        update_irq();
    });
    c.ris.on_read([&s] { return s.raw_irq ? 1u : 0u; });
    c.mis.on_read([&s] { return (s.raw_irq && (s.regs->control.value & ctl_inten)) ? 1u : 0u; });
    itcr.on_write([this](std::uint32_t v) {
        if (v & 1u) warn_once("itcr", "integration test mode (TimerITCR) is not modelled");
    });
}

void timer_sp804::reset()
{
    peripheral::reset();
    for (auto& s : state_) {
        s.held = 0xFFFF'FFFFu;
        s.running = false;
        s.raw_irq = false;
        s.expiry->cancel();
    }
    update_irq();
}

std::uint64_t timer_sp804::tick_ns(const state& s) const
{
    switch ((s.regs->control.value & ctl_prescale) >> 2) {
    case 0: return 1;
    case 1: return 16;
    default: return 256;
    }
}

std::uint32_t timer_sp804::max_value(const state& s) const { return (s.regs->control.value & ctl_size32) ? 0xFFFF'FFFFu : 0xFFFFu; }

std::uint32_t timer_sp804::current_value(const state& s, sim_time t) const
{
    // The Value register is 32 bits in both sizes; a 16-bit counter decrements bits 15:0 and leaves 31:16 as
    // loaded (TRM: they are not cleared in 16-bit mode).
    const std::uint32_t mask = max_value(s);
    if (!s.running || t <= s.start) return s.held;
    const auto dt = static_cast<unsigned __int128>((t - s.start).count());
    const auto ticks = dt * timclk_hz_ / (static_cast<unsigned __int128>(tick_ns(s)) * 1'000'000'000u);
    const std::uint32_t counting = s.held & mask;
    const std::uint32_t left = ticks >= counting ? 0 : static_cast<std::uint32_t>(counting - ticks);
    return (s.held & ~mask) | left;
}

sim_time timer_sp804::time_after_ticks(const state& s, sim_time from, std::uint64_t ticks) const
{
    const auto num = static_cast<unsigned __int128>(ticks) * tick_ns(s) * 1'000'000'000u;
    const auto ns = (num + timclk_hz_ - 1) / timclk_hz_; // the first nanosecond at or after the tick
    return from + sim_duration{static_cast<std::int64_t>(ns)};
}

void timer_sp804::restart(state& s, std::uint32_t value, sim_time t)
{
    // All 32 bits are kept: the BSP writes Load before it sets the 32-bit mode, and the counter must then
    // start from the whole value, not from its low half.
    s.held = value;
    s.start = t;
    s.running = (s.regs->control.value & ctl_enable) != 0;
    if (s.running) s.expiry->schedule(time_after_ticks(s, t, s.held & max_value(s)));
    else s.expiry->cancel();
}

void timer_sp804::stop(state& s, sim_time t)
{
    s.held = current_value(s, t);
    s.running = false;
    s.expiry->cancel();
}

void timer_sp804::expired(state& s, sim_time at)
{
    s.raw_irq = true;
    const std::uint32_t ctl = s.regs->control.value;
    if (ctl & ctl_oneshot) {
        s.held = 0;
        s.running = false; // halts at zero until reprogrammed
    } else {
        const std::uint32_t mask = max_value(s);
        std::uint32_t next = (ctl & ctl_periodic) ? s.regs->load.value : ((s.held & ~mask) | mask);
        if ((next & mask) == 0) {
            warn_once("load0", "periodic reload of 0 would expire continuously: using a period of 1 tick");
            next |= 1;
        }
        s.held = next;
        s.start = at;
        s.expiry->schedule(time_after_ticks(s, at, next & mask));
    }
    update_irq();
}

void timer_sp804::update_irq()
{
    bool level = false;
    for (const auto& s : state_)
        if (s.raw_irq && (s.regs->control.value & ctl_inten)) level = true;
    irq.set(level);
}

} // namespace adas::vp
