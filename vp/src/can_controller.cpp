#include "adas/vp/can_controller.h"

#include <algorithm>
#include <string>
#include <utility>

namespace adas::vp {

namespace {
constexpr std::uint32_t ctrl_implemented = can_controller::ctrl_enable | can_controller::ctrl_loopback;
constexpr std::uint32_t int_tx_done_all = 0x7u;
constexpr std::uint32_t int_all = int_tx_done_all | can_controller::int_rx_pending | can_controller::int_rx_overflow |
                                  can_controller::int_error;
constexpr std::uint32_t id_word_bits = can_controller::id_ide | can_controller::id_rtr | 0x1FFF'FFFFu;

std::string mb_name(unsigned i, const char* reg) { return "MB" + std::to_string(i) + "_" + reg; }
std::string flt_name(unsigned i, const char* reg) { return "FILTER" + std::to_string(i) + "_" + reg; }

std::uint32_t bytes_word(const can_frame& f, unsigned first)
{
    std::uint32_t w = 0;
    for (unsigned i = 0; i < 4; ++i) w |= std::uint32_t{f.data[first + i]} << (8 * i);
    return w;
}
} // namespace

can_controller::mailbox::mailbox(register_bank& bank, unsigned i)
    : frame_id(bank, mb_name(i, "ID"), 0x100 + 0x20 * i, 0, reg_access::read_write, id_word_bits),
      dlc(bank, mb_name(i, "DLC"), 0x104 + 0x20 * i, 0, reg_access::read_write, 0xF),
      data_lo(bank, mb_name(i, "DATA_LO"), 0x108 + 0x20 * i, 0),
      data_hi(bank, mb_name(i, "DATA_HI"), 0x10C + 0x20 * i, 0),
      cmd(bank, mb_name(i, "CMD"), 0x110 + 0x20 * i, 0, reg_access::write_only, cmd_request | cmd_abort),
      status(bank, mb_name(i, "STATUS"), 0x114 + 0x20 * i, 0, reg_access::read_only),
      ts_lo(bank, mb_name(i, "TS_LO"), 0x118 + 0x20 * i, 0, reg_access::read_only),
      ts_hi(bank, mb_name(i, "TS_HI"), 0x11C + 0x20 * i, 0, reg_access::read_only)
{
}

can_controller::filter::filter(register_bank& bank, unsigned i)
    : id(bank, flt_name(i, "ID"), 0x300 + 0x10 * i, 0, reg_access::read_write, id_word_bits),
      mask(bank, flt_name(i, "MASK"), 0x304 + 0x10 * i, 0, reg_access::read_write, id_word_bits),
      ctrl(bank, flt_name(i, "CTRL"), 0x308 + 0x10 * i, 0, reg_access::read_write, 1)
{
}

can_controller::can_controller(sc_core::sc_module_name name, vecu_context& ctx)
    : peripheral(name, ctx), id(regs_, "ID", 0x000, magic, reg_access::read_only),
      ctrl(regs_, "CTRL", 0x004, 0, reg_access::read_write, ctrl_implemented),
      status(regs_, "STATUS", 0x008, 0, reg_access::read_only),
      int_status(regs_, "INT_STATUS", 0x00C, 0, reg_access::read_only),
      int_enable(regs_, "INT_ENABLE", 0x010, 0, reg_access::read_write, int_all),
      int_clear(regs_, "INT_CLEAR", 0x014, 0, reg_access::write_only, int_all),
      int_masked(regs_, "INT_MASKED", 0x018, 0, reg_access::read_only),
      tx_count(regs_, "TX_COUNT", 0x020, 0, reg_access::read_only),
      rx_count(regs_, "RX_COUNT", 0x024, 0, reg_access::read_only),
      rx_dropped(regs_, "RX_DROPPED", 0x028, 0, reg_access::read_only),
      rx_filtered(regs_, "RX_FILTERED", 0x02C, 0, reg_access::read_only), mb0(regs_, 0), mb1(regs_, 1), mb2(regs_, 2),
      rx_id(regs_, "RX_ID", 0x200, 0, reg_access::read_only), rx_dlc(regs_, "RX_DLC", 0x204, 0, reg_access::read_only),
      rx_data_lo(regs_, "RX_DATA_LO", 0x208, 0, reg_access::read_only),
      rx_data_hi(regs_, "RX_DATA_HI", 0x20C, 0, reg_access::read_only),
      rx_ts_lo(regs_, "RX_TS_LO", 0x210, 0, reg_access::read_only),
      rx_ts_hi(regs_, "RX_TS_HI", 0x214, 0, reg_access::read_only),
      rx_pop(regs_, "RX_POP", 0x218, 0, reg_access::write_only, 1), flt0(regs_, 0), flt1(regs_, 1), flt2(regs_, 2),
      flt3(regs_, 3), flt_{&flt0, &flt1, &flt2, &flt3}
{
    mb_[0].regs = &mb0;
    mb_[1].regs = &mb1;
    mb_[2].regs = &mb2;
    for (unsigned i = 0; i < mailboxes; ++i) wire(mb_[i], i);
    rx_event_ = std::make_unique<timed_event>(ctx_.events(), std::string(basename()) + ".rx", [this](sim_time at) { arrive(at); });

    ctrl.on_write([this](std::uint32_t v) {
        if (v & ~ctrl_implemented) warn_once("ctrl", "CTRL bits other than ENABLE and LOOPBACK are not modelled");
        ctrl.value = v & ctrl_implemented;
    });
    status.on_read([this] {
        std::uint32_t s = 0;
        if (!fifo_.empty()) s |= status_rx_pending;
        if (sticky_ & int_rx_overflow) s |= status_rx_overflow;
        for (const auto& m : mb_)
            if (m.state != mb_state::idle) s |= status_tx_busy;
        return s | (static_cast<std::uint32_t>(fifo_.size()) << status_rx_level_shift);
    });
    int_status.on_read([this] { return raw_status(); });
    int_masked.on_read([this] { return raw_status() & int_enable.value; });
    int_enable.on_write([this](std::uint32_t v) {
        int_enable.value = v & int_all;
        update_irq();
    });
    int_clear.on_write([this](std::uint32_t v) {
        sticky_ &= ~v; // RX_PENDING is a level: popping the FIFO clears it
        update_irq();
    });
    auto head = [this](auto field) {
        return [this, field]() -> std::uint32_t { return fifo_.empty() ? 0u : field(fifo_.front()); };
    };
    rx_id.on_read(head([](const rx_entry& e) { return id_word(e.frame); }));
    rx_dlc.on_read(head([](const rx_entry& e) { return std::uint32_t{e.frame.dlc}; }));
    rx_data_lo.on_read(head([](const rx_entry& e) { return bytes_word(e.frame, 0); }));
    rx_data_hi.on_read(head([](const rx_entry& e) { return bytes_word(e.frame, 4); }));
    rx_ts_lo.on_read(head([](const rx_entry& e) { return static_cast<std::uint32_t>(e.at.time_since_epoch().count()); }));
    rx_ts_hi.on_read(head([](const rx_entry& e) { return static_cast<std::uint32_t>(e.at.time_since_epoch().count() >> 32); }));
    rx_pop.on_write([this](std::uint32_t) {
        if (fifo_.empty()) {
            warn_once("pop-empty", "RX_POP with an empty receive FIFO (ignored)");
            return;
        }
        fifo_.pop_front();
        update_irq();
    });
}

can_controller::~can_controller() = default;

void can_controller::wire(mb_model& m, unsigned index)
{
    m.done = std::make_unique<timed_event>(ctx_.events(), std::string(basename()) + ".mb" + std::to_string(index),
                                           [this, &m, index](sim_time at) { tx_done(m, index, at); });
    m.regs->cmd.on_write([this, &m, index](std::uint32_t v) {
        if ((v & cmd_request) && (v & cmd_abort)) {
            warn_once("cmd-both", "mailbox CMD with REQUEST and ABORT at once: ABORT wins");
            v &= ~cmd_request;
        }
        if (v & cmd_abort) abort(m, index);
        if (v & cmd_request) request(m, index);
    });
}

std::uint32_t can_controller::id_word(const can_frame& f)
{
    return (f.extended ? id_ide : 0u) | (f.remote ? id_rtr : 0u) | f.id;
}

void can_controller::request(mb_model& m, unsigned index)
{
    auto& r = *m.regs;
    if (m.state != mb_state::idle) {
        warn_once("busy" + std::to_string(index), "mailbox " + std::to_string(index) +
                                                      " requested while still pending (ignored; wait for TX_DONE or ABORT it)");
        return;
    }
    can_frame f;
    f.extended = (r.frame_id.value & id_ide) != 0;
    f.remote = (r.frame_id.value & id_rtr) != 0;
    f.id = r.frame_id.value & (f.extended ? 0x1FFF'FFFFu : 0x7FFu);
    f.dlc = static_cast<std::uint8_t>(r.dlc.value);
    for (unsigned i = 0; i < 4; ++i) {
        f.data[i] = static_cast<std::uint8_t>(r.data_lo.value >> (8 * i));
        f.data[4 + i] = static_cast<std::uint8_t>(r.data_hi.value >> (8 * i));
    }
    std::string refused;
    if (!(ctrl.value & ctrl_enable)) refused = "the controller is disabled (CTRL.ENABLE)";
    else if (f.dlc > 8) refused = "DLC " + std::to_string(f.dlc) + " is above 8";
    else if (!f.extended && (r.frame_id.value & 0x1FFF'F800u)) refused = "standard identifier above 0x7FF (set IDE for 29 bits)";
    if (!refused.empty()) {
        warn_once("refused" + std::to_string(index), "mailbox " + std::to_string(index) + " request refused: " + refused);
        r.status.value = mb_error;
        sticky_ |= int_error;
        update_irq();
        return;
    }
    m.state = mb_state::queued;
    m.frame = f;
    r.status.value = mb_pending;
    outgoing_.push_back({f, now(), index});
}

void can_controller::abort(mb_model& m, unsigned index)
{
    switch (m.state) {
    case mb_state::idle:
    case mb_state::committed: return; // nothing to withdraw, or already on the wire: it completes
    case mb_state::queued:
        std::erase_if(outgoing_, [index](const can_tx_request& r) { return r.tag == index; });
        break;
    case mb_state::submitted: aborts_.push_back(index); break; // the bus withdraws it before its next replay
    }
    m.state = mb_state::idle;
    m.regs->status.value = mb_aborted;
}

// Both are called at every boundary; when there is nothing they only read, so the SystemC thread does not write
// into the vECU's cache lines (a cross-core transfer for the vECU's thread in the next quantum).
std::vector<can_tx_request> can_controller::take_tx_requests()
{
    if (outgoing_.empty()) return {};
    for (const auto& r : outgoing_) mb_[r.tag].state = mb_state::submitted;
    return std::exchange(outgoing_, {});
}

std::vector<std::uint32_t> can_controller::take_tx_aborts()
{
    if (aborts_.empty()) return {};
    return std::exchange(aborts_, {});
}

void can_controller::transmitted(std::uint32_t tag, sim_time at)
{
    if (tag >= mailboxes || mb_[tag].state != mb_state::submitted) return; // withdrawn by a reset meanwhile
    auto& m = mb_[tag];
    m.state = mb_state::committed;
    m.done->schedule(at);
}

void can_controller::tx_done(mb_model& m, unsigned index, sim_time at)
{
    if (m.state != mb_state::committed) return;
    m.state = mb_state::idle;
    m.regs->status.value = mb_done;
    m.regs->ts_lo.value = static_cast<std::uint32_t>(at.time_since_epoch().count());
    m.regs->ts_hi.value = static_cast<std::uint32_t>(at.time_since_epoch().count() >> 32);
    ++tx_count.value;
    sticky_ |= int_tx_done0 << index;
    if (ctrl.value & ctrl_loopback) {
        // In delivery order among frames still arriving.
        const auto pos = std::find_if(arriving_.begin(), arriving_.end(), [at](const rx_entry& e) { return e.at > at; });
        arriving_.insert(pos, {m.frame, at});
        arrive(at);
    }
    update_irq();
}

void can_controller::stop_receiving()
{
    receiving_ = false;
    arriving_.clear();
    rx_event_->cancel();
}

void can_controller::receive(const can_frame& frame, sim_time at)
{
    if (!receiving_) return;
    arriving_.push_back({frame, at});
    if (!rx_event_->pending() || at < rx_event_->time()) rx_event_->schedule(at);
}

void can_controller::arrive(sim_time at)
{
    // Everything due by `at`, in delivery order; then wait for the next one.
    while (!arriving_.empty() && arriving_.front().at <= at) {
        const rx_entry e = arriving_.front();
        arriving_.pop_front();
        if (!(ctrl.value & ctrl_enable)) continue; // not on the bus: the frame passes unseen
        if (!accepted(e.frame)) {
            ++rx_filtered.value;
            continue;
        }
        if (fifo_.size() >= rx_fifo_depth) {
            ++rx_dropped.value;
            sticky_ |= int_rx_overflow;
            continue;
        }
        fifo_.push_back(e);
        ++rx_count.value;
    }
    if (!arriving_.empty()) rx_event_->schedule(arriving_.front().at);
    update_irq();
}

bool can_controller::accepted(const can_frame& f) const
{
    bool any = false;
    const std::uint32_t w = id_word(f);
    for (const auto* flt : flt_) {
        if (!(flt->ctrl.value & 1u)) continue;
        any = true;
        if (((w ^ flt->id.value) & flt->mask.value) == 0) return true;
    }
    return !any;
}

std::uint32_t can_controller::raw_status() const { return sticky_ | (fifo_.empty() ? 0u : int_rx_pending); }

void can_controller::update_irq() { irq.set((raw_status() & int_enable.value) != 0); }

void can_controller::reset()
{
    peripheral::reset();
    for (unsigned i = 0; i < mailboxes; ++i) {
        auto& m = mb_[i];
        if (m.state == mb_state::submitted) aborts_.push_back(i);
        m.state = mb_state::idle;
        m.done->cancel();
    }
    outgoing_.clear();
    arriving_.clear();
    fifo_.clear();
    sticky_ = 0;
    receiving_ = true;
    rx_event_->cancel();
    update_irq();
}

} // namespace adas::vp
