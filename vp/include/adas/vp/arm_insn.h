#pragma once
/// Just enough ARM instruction decoding for the CPU wrapper: counting the instructions of a translation block
/// (ARM and Thumb-2), recognising WFI, and finding which load/store of a block faulted. The last is needed
/// because libunicorn 2.0.1 leaves the PC at the start of the block when a data access faults.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>

namespace adas::vp::arm {

/// Instructions in `bytes` bytes of code (ARM: 4 bytes each; Thumb: 16- and 32-bit encodings).
unsigned count_insns(const std::uint8_t* code, std::uint32_t bytes, bool thumb);
/// Size in bytes of the Thumb instruction whose first halfword is `hw`.
inline unsigned thumb_insn_size(std::uint16_t hw)
{
    const unsigned top = hw >> 11;
    return (top == 0x1D || top == 0x1E || top == 0x1F) ? 4 : 2;
}
/// True for the A32 encodings of WFI and WFE.
inline bool is_arm_wait(std::uint32_t insn) { return (insn & 0x0FFF'FFFEu) == 0x0320'F002u && (insn >> 28) != 0xF; }
/// True for the T32 encodings of WFI and WFE (16-bit; `next` is the following halfword for 32-bit forms).
inline bool is_thumb_wait(std::uint16_t hw, std::uint16_t next = 0)
{
    return (hw & 0xFFEF) == 0xBF20 || (hw == 0xF3AF && (next & 0xFFFE) == 0x8002);
}

/// The core registers and CPSR, as address computations need them.
struct reg_file {
    std::uint32_t r[16] = {};
    std::uint32_t cpsr = 0;
};

/// The memory range one A32 instruction accesses.
struct mem_access {
    std::uint32_t address = 0;
    std::uint32_t size = 0;
    bool read = false;
    bool write = false;
    bool contains(std::uint32_t a) const { return a - address < size; }
};

/// The access an A32 load/store at `pc` makes with registers `regs` (condition evaluated on regs.cpsr);
/// nullopt if it is not a load/store or its condition fails.
std::optional<mem_access> decode_access(std::uint32_t insn, std::uint32_t pc, const reg_file& regs);

/// True if the A32 instruction may write core register `reg` (conservative: unknown encodings say yes).
bool may_write_register(std::uint32_t insn, unsigned reg);

/// Which instruction of an A32 block faulted on a data access to `fault_address`, given the registers at the
/// fault (everything before the faulting instruction has executed, nothing after). Several instructions may
/// fit; an earlier one is ruled out when, undoing the register updates between them, it would itself have
/// touched unmapped memory (`mapped` answers that). The latest remaining one wins. Returns its index.
std::optional<unsigned> find_faulting_access(std::span<const std::uint32_t> block, std::uint32_t block_address,
                                             const reg_file& regs, std::uint32_t fault_address, bool write,
                                             const std::function<bool(std::uint32_t)>& mapped);

} // namespace adas::vp::arm
