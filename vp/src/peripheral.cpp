#include "adas/vp/peripheral.h"

#include <algorithm>
#include <cstring>

namespace adas::vp {

peripheral::peripheral(sc_core::sc_module_name name, vecu_context& ctx)
    : sc_core::sc_module(name), in("in"), ctx_(ctx), regs_(ctx, basename())
{
    in.register_b_transport(this, &peripheral::b_transport);
    in.register_transport_dbg(this, &peripheral::transport_dbg);
}

void peripheral::reset() { regs_.reset(); }

void peripheral::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay)
{
    const unsigned len = tx.get_data_length();
    if (len == 0 || len > 4 || tx.get_byte_enable_ptr() || tx.get_streaming_width() < len) {
        tx.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
        return;
    }
    now_ = ctx_.time_of(delay);
    const auto offset = static_cast<std::uint32_t>(tx.get_address());
    if (tx.is_read()) {
        const std::uint32_t v = regs_.read(offset, len, now_);
        std::memcpy(tx.get_data_ptr(), &v, len);
    } else if (tx.is_write()) {
        std::uint32_t v = 0;
        std::memcpy(&v, tx.get_data_ptr(), len);
        regs_.write(offset, len, v, now_);
    }
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

unsigned int peripheral::transport_dbg(tlm::tlm_generic_payload& tx)
{
    // Debugger access (gdb 'm' packets): reads without side effects, word by word; writes are refused.
    if (!tx.is_read()) return 0;
    const unsigned len = tx.get_data_length();
    auto* out = tx.get_data_ptr();
    for (unsigned i = 0; i < len;) {
        const auto addr = static_cast<std::uint32_t>(tx.get_address()) + i;
        const unsigned chunk = std::min(4u - (addr & 3u), len - i);
        const std::uint32_t v = regs_.read(addr, chunk, now_, true);
        std::memcpy(out + i, &v, chunk);
        i += chunk;
    }
    return len;
}

} // namespace adas::vp
