#pragma once
/// RAM or ROM of a vECU: host memory that the CPU maps directly (TLM DMI), so guest loads and stores cost no
/// callback. The TLM socket also serves debuggers and the ELF loader (b_transport, transport_dbg).
#include <cstddef>
#include <cstdint>
#include <span>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

namespace adas::vp {

/// A block of zero-initialised, page-aligned host memory.
class memory : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<memory> in; ///< bus side (the CPU takes a DMI pointer instead)

    /// `size` must be a non-zero multiple of 4 KiB. A read-only memory (ROM) refuses guest writes; the loader
    /// and debuggers may still write it through write().
    memory(sc_core::sc_module_name name, std::uint64_t size, bool read_only = false);
    ~memory() override;
    memory(const memory&) = delete;
    memory& operator=(const memory&) = delete;

    /// Bytes.
    std::uint64_t size() const { return size_; }
    /// True for a ROM.
    bool read_only() const { return read_only_; }
    /// The host bytes (what the CPU maps).
    std::uint8_t* data() { return data_; }
    const std::uint8_t* data() const { return data_; }
    /// Copies `bytes` to `offset`; throws if it does not fit.
    void write(std::uint64_t offset, std::span<const std::uint8_t> bytes);
    /// Zero-fills [offset, offset + n); throws if it does not fit.
    void fill_zero(std::uint64_t offset, std::uint64_t n);

private:
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    bool get_direct_mem_ptr(tlm::tlm_generic_payload& tx, tlm::tlm_dmi& dmi);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    bool in_range(std::uint64_t offset, std::uint64_t n) const { return offset <= size_ && n <= size_ - offset; }

    std::uint8_t* data_ = nullptr;
    std::uint64_t size_;
    bool read_only_;
};

} // namespace adas::vp
