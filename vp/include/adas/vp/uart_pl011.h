#pragma once
/// A PL011-compatible UART. Transmission is instantaneous (no baud-rate timing): every byte written to DR is
/// appended to the output the vECU flushes at quantum boundaries (to a file and/or the console). Received bytes
/// come from receive(), called between quanta. FIFOs, the interrupt set and the ID registers follow the PL011
/// TRM; DMA, IrDA, modem lines and break/parity/framing errors are not modelled (logged when touched).
#include <deque>
#include <string>

#include "adas/vp/irq_line.h"
#include "adas/vp/peripheral.h"

namespace adas::vp {

/// The UART.
class uart_pl011 : public peripheral {
public:
    irq_line irq; ///< UARTINTR (combined interrupt)

    reg dr;    ///< 0x000 data
    reg rsr;   ///< 0x004 receive status / error clear
    reg fr;    ///< 0x018 flags (RO)
    reg ilpr;  ///< 0x020 IrDA low-power counter (not modelled)
    reg ibrd;  ///< 0x024 integer baud divisor
    reg fbrd;  ///< 0x028 fractional baud divisor
    reg lcr_h; ///< 0x02C line control
    reg cr;    ///< 0x030 control
    reg ifls;  ///< 0x034 FIFO interrupt levels
    reg imsc;  ///< 0x038 interrupt mask set/clear
    reg ris;   ///< 0x03C raw interrupt status (RO)
    reg mis;   ///< 0x040 masked interrupt status (RO)
    reg icr;   ///< 0x044 interrupt clear (WO)
    reg dmacr; ///< 0x048 DMA control (not modelled)
    reg periph_id0, periph_id1, periph_id2, periph_id3; ///< 0xFE0… PrimeCell peripheral ID
    reg pcell_id0, pcell_id1, pcell_id2, pcell_id3;     ///< 0xFF0… PrimeCell ID

    static constexpr std::uint32_t int_rx = 1u << 4;  ///< RXRIS
    static constexpr std::uint32_t int_tx = 1u << 5;  ///< TXRIS
    static constexpr std::uint32_t int_rt = 1u << 6;  ///< RTRIS (receive timeout)

    uart_pl011(sc_core::sc_module_name name, vecu_context& ctx);
    void reset() override;

    /// The bytes transmitted since the last call.
    std::string take_output();
    /// True when take_output() would return something.
    bool has_output() const { return !out_.empty(); }
    /// Queues bytes for the firmware to read (between quanta, or from a test).
    void receive(const std::string& bytes);

private:
    void update_irq();
    std::string out_;
    std::deque<unsigned char> rx_;
    std::uint32_t raw_ = 0;
};

} // namespace adas::vp
