#pragma once
/// An SP804-compatible dual timer with lazy counters: nothing runs per tick. A counter's value is computed
/// from the transaction time when the firmware reads it, and its expiry is one timed_event in the vECU's
/// event queue. Timing model (docs/vp-memory-map.md): a counter started with value V reads V − ⌊Δt / T⌋ and
/// expires (interrupt) after V ticks of T = prescale / TIMCLK; periodic mode then reloads TimerLoad (period =
/// Load ticks), free-running mode wraps to the maximum, one-shot mode stops at 0. The integration test
/// registers are not modelled (logged when touched).
#include <array>
#include <cstdint>
#include <memory>

#include "adas/vp/event_queue.h"
#include "adas/vp/irq_line.h"
#include "adas/vp/peripheral.h"

namespace adas::vp {

/// The dual timer (two counters, one combined interrupt line TIMINTC).
class timer_sp804 : public peripheral {
public:
    irq_line irq; ///< TIMINTC: either counter's masked interrupt

    /// The registers of one counter (offsets relative to 0x00 for timer 1 and 0x20 for timer 2).
    struct counter {
        reg load;     ///< +0x00 TimerXLoad
        reg value;    ///< +0x04 TimerXValue (RO, computed)
        reg control;  ///< +0x08 TimerXControl
        reg int_clr;  ///< +0x0C TimerXIntClr (WO)
        reg ris;      ///< +0x10 TimerXRIS (RO)
        reg mis;      ///< +0x14 TimerXMIS (RO)
        reg bg_load;  ///< +0x18 TimerXBGLoad
        counter(register_bank& bank, unsigned index, std::uint32_t base);
    };

    counter timer1; ///< 0x00…0x18
    counter timer2; ///< 0x20…0x38
    reg itcr;       ///< 0xF00 integration test control (not modelled)
    reg itop;       ///< 0xF04 integration test output (not modelled)
    reg periph_id0, periph_id1, periph_id2, periph_id3; ///< 0xFE0…
    reg pcell_id0, pcell_id1, pcell_id2, pcell_id3;     ///< 0xFF0…

    /// `timclk_hz`: the reference clock (1 MHz on the Versatile PB).
    timer_sp804(sc_core::sc_module_name name, vecu_context& ctx, std::uint64_t timclk_hz);
    ~timer_sp804() override;
    void reset() override;

    std::uint64_t timclk_hz() const { return timclk_hz_; }

private:
    /// The lazy state of one counter.
    struct state {
        counter* regs = nullptr;
        std::uint32_t held = 0xFFFF'FFFFu; ///< value while stopped, or at `start`
        sim_time start{};                  ///< when counting from `held` began
        bool running = false;
        bool raw_irq = false;
        std::unique_ptr<timed_event> expiry;
    };
    void wire(state& s, counter& c, unsigned index);
    std::uint64_t tick_ns(const state& s) const;  ///< tick period in ns, as a fraction numerator over timclk
    std::uint32_t current_value(const state& s, sim_time t) const;
    std::uint32_t max_value(const state& s) const;
    void restart(state& s, std::uint32_t value, sim_time t);
    void stop(state& s, sim_time t);
    void expired(state& s, sim_time at);
    sim_time time_after_ticks(const state& s, sim_time from, std::uint64_t ticks) const;
    void update_irq();

    std::uint64_t timclk_hz_;
    std::array<state, 2> state_;
};

} // namespace adas::vp
