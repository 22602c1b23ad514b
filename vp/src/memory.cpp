#include "adas/vp/memory.h"

#include <sys/mman.h>

#include <cstring>
#include <string>

#include "adas/core/error.h"

namespace adas::vp {

memory::memory(sc_core::sc_module_name name, std::uint64_t size, bool read_only)
    : sc_core::sc_module(name), in("in"), size_(size), read_only_(read_only)
{
    if (size == 0 || size % 4096 != 0)
        throw error(std::string(this->name()) + ": memory size " + std::to_string(size) +
                    " is not a non-zero multiple of 4096 bytes");
    // mmap: page aligned (libunicorn needs it) and lazily committed, so a large RAM costs nothing untouched.
    void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
        throw error(std::string(this->name()) + ": cannot allocate " + std::to_string(size >> 20) + " MiB of host memory");
    data_ = static_cast<std::uint8_t*>(p);
    in.register_b_transport(this, &memory::b_transport);
    in.register_get_direct_mem_ptr(this, &memory::get_direct_mem_ptr);
    in.register_transport_dbg(this, &memory::transport_dbg);
}

memory::~memory() { ::munmap(data_, size_); }

void memory::write(std::uint64_t offset, std::span<const std::uint8_t> bytes)
{
    if (!in_range(offset, bytes.size()))
        throw error(std::string(name()) + ": write of " + std::to_string(bytes.size()) + " bytes at offset " +
                    std::to_string(offset) + " does not fit into " + std::to_string(size_) + " bytes");
    std::memcpy(data_ + offset, bytes.data(), bytes.size());
}

void memory::fill_zero(std::uint64_t offset, std::uint64_t n)
{
    if (!in_range(offset, n))
        throw error(std::string(name()) + ": zero fill of " + std::to_string(n) + " bytes at offset " +
                    std::to_string(offset) + " does not fit into " + std::to_string(size_) + " bytes");
    std::memset(data_ + offset, 0, n);
}

void memory::b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time&)
{
    const auto offset = tx.get_address();
    const unsigned len = tx.get_data_length();
    if (!in_range(offset, len) || tx.get_byte_enable_ptr()) {
        tx.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
        return;
    }
    if (tx.is_read()) std::memcpy(tx.get_data_ptr(), data_ + offset, len);
    else if (tx.is_write()) {
        if (read_only_) {
            tx.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
            return;
        }
        std::memcpy(data_ + offset, tx.get_data_ptr(), len);
    }
    tx.set_dmi_allowed(true);
    tx.set_response_status(tlm::TLM_OK_RESPONSE);
}

bool memory::get_direct_mem_ptr(tlm::tlm_generic_payload&, tlm::tlm_dmi& dmi)
{
    dmi.set_dmi_ptr(data_);
    dmi.set_start_address(0);
    dmi.set_end_address(size_ - 1);
    dmi.set_granted_access(read_only_ ? tlm::tlm_dmi::DMI_ACCESS_READ : tlm::tlm_dmi::DMI_ACCESS_READ_WRITE);
    dmi.set_read_latency(sc_core::SC_ZERO_TIME);
    dmi.set_write_latency(sc_core::SC_ZERO_TIME);
    return true;
}

unsigned int memory::transport_dbg(tlm::tlm_generic_payload& tx)
{
    const auto offset = tx.get_address();
    if (offset >= size_) return 0;
    const unsigned len = static_cast<unsigned>(std::min<std::uint64_t>(tx.get_data_length(), size_ - offset));
    if (tx.is_read()) std::memcpy(tx.get_data_ptr(), data_ + offset, len);
    else std::memcpy(data_ + offset, tx.get_data_ptr(), len); // debuggers may patch ROM too
    return len;
}

} // namespace adas::vp
