#pragma once
/// The vECU bus: an address map from the CPU's initiator socket to memories and peripherals. Targets see
/// addresses relative to their base. Decoding is a short linear search (a vECU has a handful of regions).
#include <cstdint>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

namespace adas::vp {

/// Address decoder and interconnect.
class router : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<router> in;                ///< from the CPU
    tlm_utils::multi_passthrough_initiator_socket<router> out; ///< to the targets, one binding per region

    /// One decoded range.
    struct region {
        std::uint64_t base = 0;
        std::uint64_t size = 0;
        std::string name;
        unsigned port = 0; ///< index into `out`
        bool contains(std::uint64_t a) const { return a >= base && a - base < size; }
    };

    explicit router(sc_core::sc_module_name name);

    /// Maps [base, base + size) to `target` (binds `out` to it). Overlapping ranges are an error.
    void map(std::uint64_t base, std::uint64_t size, tlm::tlm_target_socket<32>& target, const std::string& name);
    /// Every mapped region, in mapping order.
    const std::vector<region>& regions() const { return regions_; }
    /// The region holding `addr`, or nullptr.
    const region* decode(std::uint64_t addr) const;
    /// The target interface bound for `r` (after elaboration). The CPU keeps it per MMIO page, which is what
    /// b_transport through the router would find for every access (decoding once instead of per access).
    tlm::tlm_fw_transport_if<>* target_of(const region& r) { return out[r.port]; }

private:
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    std::vector<region> regions_;
};

} // namespace adas::vp
