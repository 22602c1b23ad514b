#include "adas/vp/uart_pl011.h"

#include <cstdio>

namespace adas::vp {

namespace {
constexpr std::uint32_t fr_rxfe = 1u << 4, fr_txff = 1u << 5, fr_rxff = 1u << 6, fr_txfe = 1u << 7;
constexpr std::uint32_t cr_uarten = 1u << 0, cr_txe = 1u << 8, cr_rxe = 1u << 9;
constexpr std::size_t rx_fifo_depth = 16;
std::string hex(std::uint32_t v)
{
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%x", v);
    return buf;
}
} // namespace

uart_pl011::uart_pl011(sc_core::sc_module_name name, vecu_context& ctx)
    : peripheral(name, ctx), dr(regs_, "DR", 0x000, 0, reg_access::read_write, 0xFF),
      rsr(regs_, "RSR_ECR", 0x004, 0, reg_access::read_write, 0xFF), fr(regs_, "FR", 0x018, fr_rxfe | fr_txfe, reg_access::read_only),
      ilpr(regs_, "ILPR", 0x020, 0, reg_access::read_write, 0), ibrd(regs_, "IBRD", 0x024, 0, reg_access::read_write, 0xFFFF),
      fbrd(regs_, "FBRD", 0x028, 0, reg_access::read_write, 0x3F), lcr_h(regs_, "LCR_H", 0x02C, 0, reg_access::read_write, 0x7E),
      cr(regs_, "CR", 0x030, cr_txe | cr_rxe, reg_access::read_write, cr_uarten | cr_txe | cr_rxe | (1u << 7)),
      ifls(regs_, "IFLS", 0x034, 0x12, reg_access::read_write, 0x3F), imsc(regs_, "IMSC", 0x038, 0, reg_access::read_write, 0x7FF),
      ris(regs_, "RIS", 0x03C, 0, reg_access::read_only), mis(regs_, "MIS", 0x040, 0, reg_access::read_only),
      icr(regs_, "ICR", 0x044, 0, reg_access::write_only), dmacr(regs_, "DMACR", 0x048, 0, reg_access::read_write, 0),
      periph_id0(regs_, "PeriphID0", 0xFE0, 0x11, reg_access::read_only), periph_id1(regs_, "PeriphID1", 0xFE4, 0x10, reg_access::read_only),
      periph_id2(regs_, "PeriphID2", 0xFE8, 0x14, reg_access::read_only), periph_id3(regs_, "PeriphID3", 0xFEC, 0x00, reg_access::read_only),
      pcell_id0(regs_, "PCellID0", 0xFF0, 0x0D, reg_access::read_only), pcell_id1(regs_, "PCellID1", 0xFF4, 0xF0, reg_access::read_only),
      pcell_id2(regs_, "PCellID2", 0xFF8, 0x05, reg_access::read_only), pcell_id3(regs_, "PCellID3", 0xFFC, 0xB1, reg_access::read_only)
{
    dr.on_write([this](std::uint32_t v) {
        if ((cr.value & (cr_uarten | cr_txe)) != (cr_uarten | cr_txe))
            warn_once("tx-disabled", "transmit while CR.UARTEN or CR.TXE is clear: sent anyway (as QEMU does)");
        out_.push_back(static_cast<char>(v & 0xFF));
        raw_ |= int_tx; // the transmitter is infinitely fast: the FIFO is empty again at once
        update_irq();
    });
    dr.on_read(
        [this]() -> std::uint32_t {
            if (rx_.empty()) return 0;
            const unsigned char c = rx_.front();
            rx_.pop_front();
            if (rx_.empty()) raw_ &= ~(int_rx | int_rt);
            update_irq();
            return c;
        },
        true);
    fr.on_read([this] {
        std::uint32_t f = fr_txfe;
        if (rx_.empty()) f |= fr_rxfe;
        if (rx_.size() >= rx_fifo_depth) f |= fr_rxff;
        (void)fr_txff; // never full: transmission is instantaneous
        return f;
    });
    rsr.on_write([](std::uint32_t) {}); // ECR: clears errors, and none ever occur
    imsc.on_write([this](std::uint32_t v) {
        imsc.value = v & 0x7FF;
        update_irq();
    });
    ris.on_read([this] { return raw_; });
    mis.on_read([this] { return raw_ & imsc.value; });
    icr.on_write([this](std::uint32_t v) {
        raw_ &= ~v;
        if (!rx_.empty()) raw_ |= int_rx; // data still waiting keeps the receive interrupt
        update_irq();
    });
    lcr_h.on_write([this](std::uint32_t v) {
        if (v & 1u) warn_once("brk", "LCR_H.BRK (send break) is not modelled");
        lcr_h.value = v & 0xFF;
    });
    cr.on_write([this](std::uint32_t v) {
        const std::uint32_t unmodelled = v & ~(cr_uarten | cr_txe | cr_rxe | (1u << 7));
        if (unmodelled) warn_once("cr", "CR bits " + hex(unmodelled) + " (loopback, IrDA, modem/flow control) are not modelled");
        cr.value = v & 0xFFFF;
    });
}

void uart_pl011::reset()
{
    peripheral::reset();
    raw_ = 0;
    rx_.clear();
    update_irq();
}

void uart_pl011::update_irq() { irq.set((raw_ & imsc.value) != 0); }

std::string uart_pl011::take_output()
{
    std::string o;
    if (!out_.empty()) o.swap(out_); // no write to the vECU's lines when there is nothing (see vecu::end_quantum)
    return o;
}

void uart_pl011::receive(const std::string& bytes)
{
    for (unsigned char c : bytes) {
        if (rx_.size() >= rx_fifo_depth) {
            warn_once("overrun", "receive FIFO overrun: bytes dropped");
            break;
        }
        rx_.push_back(c);
    }
    if (!rx_.empty()) raw_ |= int_rx;
    update_irq();
}

} // namespace adas::vp
