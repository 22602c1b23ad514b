#pragma once
/// A PL190-compatible vectored interrupt controller: 32 sources, 16 vectored slots with priorities (slot 0
/// highest), a default vector, FIQ selection and software interrupts. Reading VICVECTADDR acknowledges the
/// highest-priority request and masks that priority and all lower ones until VICVECTADDR is written; the
/// in-service priorities form a stack, which is what nested interrupts need. The test registers (ITCR, ITIP,
/// ITOP) and the user-mode protection are not modelled (logged when touched).
#include <array>
#include <deque>
#include <vector>

#include "adas/vp/irq_line.h"
#include "adas/vp/peripheral.h"

namespace adas::vp {

/// The interrupt controller.
class vic_pl190 : public peripheral {
public:
    static constexpr unsigned sources = 32;
    static constexpr unsigned slots = 16;

    std::array<irq_input, sources> source; ///< interrupt request inputs (Versatile PB numbering)
    irq_line irq;                      ///< nVICIRQ to the CPU
    irq_line fiq;                      ///< nVICFIQ to the CPU

    reg irq_status;   ///< 0x000 IRQ status (RO)
    reg fiq_status;   ///< 0x004 FIQ status (RO)
    reg raw_intr;     ///< 0x008 raw interrupt status (RO)
    reg int_select;   ///< 0x00C 1 = FIQ
    reg int_enable;   ///< 0x010 read: enabled sources; write: enables
    reg int_en_clear; ///< 0x014 write: disables (WO)
    reg soft_int;     ///< 0x018 read: software requests; write: raises
    reg soft_int_clear; ///< 0x01C write: clears software requests (WO)
    reg protection;   ///< 0x020 user-mode access protection (not enforced)
    reg vect_addr;    ///< 0x030 current vector address: read acknowledges, write ends service
    reg def_vect_addr; ///< 0x034 default (non-vectored) vector address
    std::deque<reg> vect_addrs; ///< 0x100 + 4·i: slot i's vector address
    std::deque<reg> vect_cntls; ///< 0x200 + 4·i: slot i's control (bit 5 enable, bits 4:0 source)
    reg itcr;         ///< 0x300 test control (not modelled)
    reg periph_id0, periph_id1, periph_id2, periph_id3; ///< 0xFE0…
    reg pcell_id0, pcell_id1, pcell_id2, pcell_id3;     ///< 0xFF0…

    vic_pl190(sc_core::sc_module_name name, vecu_context& ctx);
    void reset() override;

    /// The priority being serviced: 0…15 a vectored slot, 16 a non-vectored IRQ, 17 none.
    unsigned current_priority() const { return service_.empty() ? 17u : service_.back(); }

private:
    void update_irq();
    std::uint32_t active_irqs() const;
    /// Sources of the enabled vectored slots with a priority above `level`.
    std::uint32_t priority_mask(unsigned level) const;
    std::uint32_t acknowledge();

    std::uint32_t hw_level_ = 0;
    std::vector<unsigned> service_; ///< the in-service priority stack (nested interrupts)
};

} // namespace adas::vp
