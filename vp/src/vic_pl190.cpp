#include "adas/vp/vic_pl190.h"

#include <string>

namespace adas::vp {

namespace {
constexpr std::uint32_t cntl_enable = 1u << 5;
}

vic_pl190::vic_pl190(sc_core::sc_module_name name, vecu_context& ctx)
    : peripheral(name, ctx), irq_status(regs_, "IRQSTATUS", 0x000, 0, reg_access::read_only),
      fiq_status(regs_, "FIQSTATUS", 0x004, 0, reg_access::read_only), raw_intr(regs_, "RAWINTR", 0x008, 0, reg_access::read_only),
      int_select(regs_, "INTSELECT", 0x00C, 0), int_enable(regs_, "INTENABLE", 0x010, 0),
      int_en_clear(regs_, "INTENCLEAR", 0x014, 0, reg_access::write_only), soft_int(regs_, "SOFTINT", 0x018, 0),
      soft_int_clear(regs_, "SOFTINTCLEAR", 0x01C, 0, reg_access::write_only),
      protection(regs_, "PROTECTION", 0x020, 0, reg_access::read_write, 0), vect_addr(regs_, "VECTADDR", 0x030, 0),
      def_vect_addr(regs_, "DEFVECTADDR", 0x034, 0), itcr(regs_, "ITCR", 0x300, 0, reg_access::read_write, 0),
      periph_id0(regs_, "PeriphID0", 0xFE0, 0x90, reg_access::read_only), periph_id1(regs_, "PeriphID1", 0xFE4, 0x11, reg_access::read_only),
      periph_id2(regs_, "PeriphID2", 0xFE8, 0x04, reg_access::read_only), periph_id3(regs_, "PeriphID3", 0xFEC, 0x00, reg_access::read_only),
      pcell_id0(regs_, "PCellID0", 0xFF0, 0x0D, reg_access::read_only), pcell_id1(regs_, "PCellID1", 0xFF4, 0xF0, reg_access::read_only),
      pcell_id2(regs_, "PCellID2", 0xFF8, 0x05, reg_access::read_only), pcell_id3(regs_, "PCellID3", 0xFFC, 0xB1, reg_access::read_only)
{
    for (unsigned i = 0; i < slots; ++i) {
        vect_addrs.emplace_back(regs_, "VECTADDR" + std::to_string(i), 0x100 + 4 * i, 0);
        vect_cntls.emplace_back(regs_, "VECTCNTL" + std::to_string(i), 0x200 + 4 * i, 0, reg_access::read_write, 0x3F);
        vect_cntls.back().on_write([this, i](std::uint32_t v) {
            vect_cntls[i].value = v & 0x3F;
            update_irq();
        });
    }
    for (unsigned s = 0; s < sources; ++s)
        source[s].set_handler([this, s](bool level) {
            if (level) hw_level_ |= 1u << s;
            else hw_level_ &= ~(1u << s);
            update_irq();
        });

    irq_status.on_read([this] { return active_irqs(); });
    fiq_status.on_read([this] { return (hw_level_ | soft_int.value) & int_enable.value & int_select.value; });
    raw_intr.on_read([this] { return hw_level_ | soft_int.value; });
    int_select.on_write([this](std::uint32_t v) {
        int_select.value = v;
        update_irq();
    });
    int_enable.on_write([this](std::uint32_t v) {
        int_enable.value |= v;
        update_irq();
    });
    int_en_clear.on_write([this](std::uint32_t v) {
        int_enable.value &= ~v;
        update_irq();
    });
    soft_int.on_write([this](std::uint32_t v) {
        soft_int.value |= v;
        update_irq();
    });
    soft_int_clear.on_write([this](std::uint32_t v) {
        soft_int.value &= ~v;
        update_irq();
    });
    vect_addr.on_read([this] { return acknowledge(); }, true);
    vect_addr.on_write([this](std::uint32_t) {
        // End of service of the current priority (any value): the one below it becomes current again.
        if (!service_.empty()) service_.pop_back();
        update_irq();
    });
    itcr.on_write([this](std::uint32_t v) {
        if (v & 1u) warn_once("itcr", "ITCR test mode is not modelled");
    });
}

void vic_pl190::reset()
{
    peripheral::reset();
    service_.clear();
    update_irq();
}

std::uint32_t vic_pl190::active_irqs() const { return (hw_level_ | soft_int.value) & int_enable.value & ~int_select.value; }

std::uint32_t vic_pl190::priority_mask(unsigned level) const
{
    if (level > slots) return 0xFFFF'FFFFu; // nothing in service: every request counts
    std::uint32_t m = 0;
    for (unsigned i = 0; i < level && i < slots; ++i)
        if (vect_cntls[i].value & cntl_enable) m |= 1u << (vect_cntls[i].value & 0x1F);
    return m;
}

std::uint32_t vic_pl190::acknowledge()
{
    const std::uint32_t active = active_irqs();
    const unsigned cur = current_priority();
    for (unsigned i = 0; i < slots && i < cur; ++i) {
        const std::uint32_t c = vect_cntls[i].value;
        if ((c & cntl_enable) && (active & (1u << (c & 0x1F)))) {
            service_.push_back(i);
            vect_addr.value = vect_addrs[i].value;
            update_irq();
            return vect_addr.value;
        }
    }
    // A non-vectored request (lowest priority) when nothing at or above it is in service.
    if (cur > slots && active) {
        service_.push_back(slots);
        vect_addr.value = def_vect_addr.value;
        update_irq();
        return vect_addr.value;
    }
    return def_vect_addr.value; // spurious: nothing to acknowledge
}

void vic_pl190::update_irq()
{
    irq.set((active_irqs() & priority_mask(current_priority())) != 0);
    fiq.set(((hw_level_ | soft_int.value) & int_enable.value & int_select.value) != 0);
}

} // namespace adas::vp
