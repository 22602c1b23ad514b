#pragma once
/// The vECU's CAN controller (our own register map, docs/vp-can.md): 3 transmit mailboxes, a 16-deep receive
/// FIFO with frame-end timestamps, 4 acceptance filters, TX/RX counters and one interrupt line (VIC 24).
/// It is a can_node on one can_bus. Thread-confined like the other peripherals: the firmware's accesses come from
/// the vECU's CPU thread; the bus calls (take_tx_requests, transmitted, receive) come from the SystemC thread at
/// quantum boundaries while that thread is parked. A frame the bus delivers becomes visible to the firmware at its
/// delivery time through a timed_event; when that time is already past (the frame was decided at the boundary), the
/// event fires as soon as the vECU resumes, i.e. at the boundary. TX-done works the same way.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "adas/vp/can.h"
#include "adas/vp/event_queue.h"
#include "adas/vp/irq_line.h"
#include "adas/vp/peripheral.h"

namespace adas::vp {

/// The CAN controller.
class can_controller : public peripheral, public can_node {
public:
    irq_line irq; ///< masked interrupt status != 0

    static constexpr std::uint32_t magic = 0x4341'4E31u;   ///< ID register: "CAN1"
    static constexpr unsigned mailboxes = 3;                ///< transmit mailboxes
    static constexpr unsigned rx_fifo_depth = 16;           ///< receive FIFO entries
    static constexpr unsigned filters = 4;                  ///< acceptance filters

    // CTRL bits
    static constexpr std::uint32_t ctrl_enable = 1u << 0;   ///< takes part in the bus
    static constexpr std::uint32_t ctrl_loopback = 1u << 1; ///< own transmitted frames also enter the RX FIFO
    // STATUS bits (RO)
    static constexpr std::uint32_t status_rx_pending = 1u << 0;  ///< the FIFO holds a frame
    static constexpr std::uint32_t status_rx_overflow = 1u << 1; ///< a frame was lost since INT_CLEAR.RX_OVERFLOW
    static constexpr std::uint32_t status_tx_busy = 1u << 2;     ///< a mailbox is pending
    static constexpr unsigned status_rx_level_shift = 8;         ///< bits 8..12: FIFO fill level
    // INT_* bits
    static constexpr std::uint32_t int_tx_done0 = 1u << 0;  ///< mailbox 0 (1, 2: bits 1, 2) transmitted
    static constexpr std::uint32_t int_rx_pending = 1u << 4; ///< level: the FIFO is not empty (pop to clear)
    static constexpr std::uint32_t int_rx_overflow = 1u << 5; ///< a frame arrived at a full FIFO
    static constexpr std::uint32_t int_error = 1u << 6;      ///< a mailbox request was refused (see its STATUS)
    // ID word (mailbox, RX FIFO, filters)
    static constexpr std::uint32_t id_ide = 1u << 31;        ///< extended (29-bit) identifier
    static constexpr std::uint32_t id_rtr = 1u << 30;        ///< remote frame
    // Mailbox CMD (WO) and STATUS (RO) bits
    static constexpr std::uint32_t cmd_request = 1u << 0;    ///< send the mailbox's frame
    static constexpr std::uint32_t cmd_abort = 1u << 1;      ///< withdraw it if it has not started
    static constexpr std::uint32_t mb_pending = 1u << 0;     ///< requested, not yet transmitted
    static constexpr std::uint32_t mb_done = 1u << 1;        ///< the last request went out (TIMESTAMP: its end)
    static constexpr std::uint32_t mb_aborted = 1u << 2;     ///< the last request was withdrawn
    static constexpr std::uint32_t mb_error = 1u << 3;       ///< the last request was refused (disabled, DLC > 8, ID)

    reg id;          ///< 0x000 magic (RO)
    reg ctrl;        ///< 0x004 enable, loopback
    reg status;      ///< 0x008 (RO)
    reg int_status;  ///< 0x00C raw interrupt status (RO)
    reg int_enable;  ///< 0x010
    reg int_clear;   ///< 0x014 write 1 to clear TX_DONEn, RX_OVERFLOW, ERROR (WO)
    reg int_masked;  ///< 0x018 INT_STATUS & INT_ENABLE (RO)
    reg tx_count;    ///< 0x020 frames transmitted (RO)
    reg rx_count;    ///< 0x024 frames accepted into the FIFO (RO)
    reg rx_dropped;  ///< 0x028 frames lost to a full FIFO (RO)
    reg rx_filtered; ///< 0x02C frames rejected by the acceptance filters (RO)

    /// The registers of one transmit mailbox (at 0x100 + 0x20 × n).
    struct mailbox {
        reg frame_id; ///< +0x00 identifier, IDE (bit 31), RTR (bit 30)
        reg dlc;      ///< +0x04 0..8
        reg data_lo;  ///< +0x08 bytes 0..3 (byte 0 in bits 7..0)
        reg data_hi;  ///< +0x0C bytes 4..7
        reg cmd;      ///< +0x10 REQUEST / ABORT (WO)
        reg status;   ///< +0x14 PENDING / DONE / ABORTED / ERROR (RO)
        reg ts_lo;    ///< +0x18 end of the last transmitted frame, ns, low word (RO)
        reg ts_hi;    ///< +0x1C high word (RO)
        mailbox(register_bank& bank, unsigned index);
    };
    mailbox mb0, mb1, mb2;

    reg rx_id;      ///< 0x200 head of the RX FIFO: identifier, IDE, RTR (RO; 0 when empty)
    reg rx_dlc;     ///< 0x204 (RO)
    reg rx_data_lo; ///< 0x208 (RO)
    reg rx_data_hi; ///< 0x20C (RO)
    reg rx_ts_lo;   ///< 0x210 end of the frame on the bus, ns, low word (RO)
    reg rx_ts_hi;   ///< 0x214 high word (RO)
    reg rx_pop;     ///< 0x218 write: drop the head (WO)

    /// One acceptance filter (at 0x300 + 0x10 × n): accepts a frame when (word ^ ID) & MASK == 0, with word in
    /// the ID-register format. No filter enabled: every frame is accepted.
    struct filter {
        reg id;   ///< +0x0
        reg mask; ///< +0x4
        reg ctrl; ///< +0x8 bit 0: enabled
        filter(register_bank& bank, unsigned index);
    };
    filter flt0, flt1, flt2, flt3;

    can_controller(sc_core::sc_module_name name, vecu_context& ctx);
    ~can_controller() override;
    void reset() override;

    // --- can_node (SystemC thread, at quantum boundaries) ---
    std::string can_node_name() const override { return ctx_.name(); }
    std::vector<can_tx_request> take_tx_requests() override;
    std::vector<std::uint32_t> take_tx_aborts() override;
    void transmitted(std::uint32_t tag, sim_time at) override;
    void receive(const can_frame& frame, sim_time at) override;

    /// The ID-register word of a frame (IDE bit 31, RTR bit 30, identifier).
    static std::uint32_t id_word(const can_frame& f);

private:
    /// Where a mailbox's request is.
    enum class mb_state { idle, queued, submitted, committed };
    struct mb_model {
        mailbox* regs = nullptr;
        mb_state state = mb_state::idle;
        can_frame frame;  ///< what was requested (for loopback)
        std::unique_ptr<timed_event> done;
    };
    struct rx_entry {
        can_frame frame;
        sim_time at;
    };
    void wire(mb_model& m, unsigned index);
    void request(mb_model& m, unsigned index);
    void abort(mb_model& m, unsigned index);
    void tx_done(mb_model& m, unsigned index, sim_time at);
    void arrive(sim_time at);
    bool accepted(const can_frame& f) const;
    std::uint32_t raw_status() const;
    void update_irq();

    std::array<filter*, filters> flt_;
    std::array<mb_model, mailboxes> mb_;
    std::vector<can_tx_request> outgoing_;
    std::vector<std::uint32_t> aborts_;
    std::deque<rx_entry> arriving_;  ///< delivered by the bus, not yet visible (time order)
    std::deque<rx_entry> fifo_;
    std::uint32_t sticky_ = 0;       ///< TX_DONEn, RX_OVERFLOW, ERROR
    std::unique_ptr<timed_event> rx_event_;
};

} // namespace adas::vp
