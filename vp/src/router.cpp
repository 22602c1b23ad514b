#include "adas/vp/router.h"

#include <cstdio>

#include "adas/core/error.h"

namespace adas::vp {

namespace {
std::string hex(std::uint64_t v)
{
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%08llx", static_cast<unsigned long long>(v));
    return buf;
}
} // namespace

router::router(sc_core::sc_module_name name) : sc_core::sc_module(name), in("in"), out("out")
{
    in.register_b_transport(this, &router::b_transport);
    in.register_get_direct_mem_ptr(this, &router::get_direct_mem_ptr);
    in.register_transport_dbg(this, &router::transport_dbg);
}

void router::map(std::uint64_t base, std::uint64_t size, tlm::tlm_target_socket<32>& target, const std::string& name)
{
    if (size == 0) throw error(std::string(this->name()) + ": region " + name + " has size 0");
    for (const auto& r : regions_)
        if (base < r.base + r.size && r.base < base + size)
            throw error(std::string(this->name()) + ": region " + name + " [" + hex(base) + ", " + hex(base + size) +
                        ") overlaps " + r.name + " [" + hex(r.base) + ", " + hex(r.base + r.size) + ")");
    regions_.push_back({base, size, name, static_cast<unsigned>(regions_.size())});
    out.bind(target);
}

const router::region* router::decode(std::uint64_t addr) const
{
    for (const auto& r : regions_)
        if (r.contains(addr)) return &r;
    return nullptr;
}

void router::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay)
{
    const auto addr = tx.get_address();
    const region* r = decode(addr);
    if (!r || tx.get_data_length() > r->size - (addr - r->base)) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    tx.set_address(addr - r->base);
    out[r->port]->b_transport(tx, delay);
    tx.set_address(addr);
}

bool router::get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi)
{
    const auto addr = tx.get_address();
    const region* r = decode(addr);
    if (!r) return false;
    tx.set_address(addr - r->base);
    const bool ok = out[r->port]->get_direct_mem_ptr(tx, dmi);
    tx.set_address(addr);
    if (ok) {
        dmi.set_start_address(dmi.get_start_address() + r->base);
        dmi.set_end_address(dmi.get_end_address() + r->base);
    }
    return ok;
}

unsigned int router::transport_dbg(tlm::tlm_generic_payload& tx)
{
    const auto addr = tx.get_address();
    const region* r = decode(addr);
    if (!r) return 0;
    const auto room = r->size - (addr - r->base);
    if (tx.get_data_length() > room) tx.set_data_length(static_cast<unsigned>(room));
    tx.set_address(addr - r->base);
    const unsigned n = out[r->port]->transport_dbg(tx);
    tx.set_address(addr);
    return n;
}

} // namespace adas::vp
