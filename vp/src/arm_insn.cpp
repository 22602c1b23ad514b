#include "adas/vp/arm_insn.h"

#include <bit>
#include <cstring>
#include <vector>

namespace adas::vp::arm {

namespace {

constexpr std::uint32_t bits(std::uint32_t v, unsigned hi, unsigned lo) { return (v >> lo) & ((1u << (hi - lo + 1)) - 1u); }
constexpr bool bit(std::uint32_t v, unsigned n) { return (v >> n) & 1u; }

bool condition_passes(std::uint32_t cond, std::uint32_t cpsr)
{
    const bool n = bit(cpsr, 31), z = bit(cpsr, 30), c = bit(cpsr, 29), v = bit(cpsr, 28);
    switch (cond) {
    case 0x0: return z;
    case 0x1: return !z;
    case 0x2: return c;
    case 0x3: return !c;
    case 0x4: return n;
    case 0x5: return !n;
    case 0x6: return v;
    case 0x7: return !v;
    case 0x8: return c && !z;
    case 0x9: return !c || z;
    case 0xA: return n == v;
    case 0xB: return n != v;
    case 0xC: return !z && n == v;
    case 0xD: return z || n != v;
    default: return true; // AL and the unconditional space
    }
}

std::uint32_t reg_value(const reg_file& regs, unsigned n, std::uint32_t pc) { return n == 15 ? pc + 8 : regs.r[n]; }

/// The shifted-register offset of a single load/store (immediate shift amounts only).
std::uint32_t shifted_offset(std::uint32_t insn, const reg_file& regs, std::uint32_t pc)
{
    const std::uint32_t rm = reg_value(regs, bits(insn, 3, 0), pc);
    const unsigned imm5 = bits(insn, 11, 7);
    switch (bits(insn, 6, 5)) {
    case 0: return rm << imm5;
    case 1: return imm5 == 0 ? 0 : rm >> imm5;
    case 2: return imm5 == 0 ? ((rm & 0x8000'0000u) ? 0xFFFF'FFFFu : 0) : static_cast<std::uint32_t>(static_cast<std::int32_t>(rm) >> imm5);
    default: return imm5 == 0 ? ((bit(regs.cpsr, 29) ? 0x8000'0000u : 0) | (rm >> 1)) : std::rotr(rm, static_cast<int>(imm5));
    }
}

/// How an instruction changes register `reg`, when that is a known constant delta (for undoing it).
std::optional<std::int64_t> known_delta(std::uint32_t insn, std::uint32_t pc, const reg_file& regs, unsigned reg)
{
    if ((insn >> 28) == 0xF) return std::nullopt;
    const unsigned rn = bits(insn, 19, 16);
    // Data processing ADD/SUB with immediate, Rd == Rn == reg.
    if (bits(insn, 27, 25) == 0b001 && bits(insn, 15, 12) == reg && rn == reg) {
        const std::uint32_t imm = std::rotr(bits(insn, 7, 0), static_cast<int>(2 * bits(insn, 11, 8)));
        const unsigned op = bits(insn, 24, 21);
        if (op == 0b0100) return static_cast<std::int64_t>(imm);  // ADD
        if (op == 0b0010) return -static_cast<std::int64_t>(imm); // SUB
        return std::nullopt;
    }
    if (rn != reg) return std::nullopt;
    // Single load/store with writeback of the base (and not also loading it).
    if (bits(insn, 27, 26) == 0b01 && !(bit(insn, 25) && bit(insn, 4))) {
        const bool p = bit(insn, 24), w = bit(insn, 21), l = bit(insn, 20);
        if (p && !w) return std::nullopt;
        if (l && bits(insn, 15, 12) == reg) return std::nullopt;
        const std::uint32_t off = bit(insn, 25) ? shifted_offset(insn, regs, pc) : bits(insn, 11, 0);
        return bit(insn, 23) ? static_cast<std::int64_t>(off) : -static_cast<std::int64_t>(off);
    }
    // Load/store multiple with writeback.
    if (bits(insn, 27, 25) == 0b100 && bit(insn, 21)) {
        if (bit(insn, 20) && bit(insn, reg)) return std::nullopt;
        const std::int64_t n = 4 * std::popcount(bits(insn, 15, 0));
        return bit(insn, 23) ? n : -n;
    }
    // VFP load/store multiple with writeback.
    if (bits(insn, 27, 25) == 0b110 && (bits(insn, 11, 8) & 0xE) == 0xA && bit(insn, 21)) {
        const std::int64_t n = 4 * bits(insn, 7, 0);
        return bit(insn, 23) ? n : -n;
    }
    return std::nullopt;
}

/// The registers an instruction's address depends on.
void address_registers(std::uint32_t insn, unsigned out[2], unsigned& count)
{
    count = 0;
    out[count++] = bits(insn, 19, 16);
    const bool single_reg = bits(insn, 27, 26) == 0b01 && bit(insn, 25);
    const bool extra_reg = bits(insn, 27, 25) == 0 && bit(insn, 7) && bit(insn, 4) && !bit(insn, 22);
    if (single_reg || extra_reg) out[count++] = bits(insn, 3, 0);
}

} // namespace

unsigned count_insns(const std::uint8_t* code, std::uint32_t bytes, bool thumb)
{
    if (!thumb) return bytes / 4;
    unsigned n = 0;
    for (std::uint32_t i = 0; i + 1 < bytes;) {
        std::uint16_t hw;
        std::memcpy(&hw, code + i, 2);
        i += thumb_insn_size(hw);
        ++n;
    }
    return n;
}

std::optional<mem_access> decode_access(std::uint32_t insn, std::uint32_t pc, const reg_file& regs)
{
    const std::uint32_t cond = insn >> 28;
    const unsigned rn = bits(insn, 19, 16);
    const std::uint32_t base = reg_value(regs, rn, pc);
    const bool p = bit(insn, 24), u = bit(insn, 23), w = bit(insn, 21), l = bit(insn, 20);
    auto indexed = [&](std::uint32_t off) { return p ? (u ? base + off : base - off) : base; };

    if (cond == 0xF) {
        // RFE: loads PC and CPSR.
        if ((insn & 0xFE50'FFFFu) == 0xF810'0A00u) {
            const std::uint32_t start = u ? (p ? base + 4 : base) : (p ? base - 8 : base - 4);
            return mem_access{start, 8, true, false};
        }
        // Advanced SIMD element/structure load/store (VLD1…VST4): up to 32 bytes from Rn.
        if ((insn & 0xFF30'0000u) == 0xF400'0000u) return mem_access{base, 32, false, true};
        if ((insn & 0xFF30'0000u) == 0xF420'0000u) return mem_access{base, 32, true, false};
        return std::nullopt; // PLD/PLI, CPS, barriers, …
    }
    if (!condition_passes(cond, regs.cpsr)) return std::nullopt;

    // LDR/STR/LDRB/STRB (and the T variants).
    if (bits(insn, 27, 26) == 0b01) {
        if (bit(insn, 25) && bit(insn, 4)) return std::nullopt; // media instructions
        const std::uint32_t off = bit(insn, 25) ? shifted_offset(insn, regs, pc) : bits(insn, 11, 0);
        return mem_access{indexed(off), bit(insn, 22) ? 1u : 4u, l, !l};
    }
    // Extra load/store, synchronisation primitives, SWP.
    if (bits(insn, 27, 25) == 0b000 && bit(insn, 7) && bit(insn, 4)) {
        const unsigned op2 = bits(insn, 6, 5);
        if (op2 == 0) {
            if ((insn & 0x0FB0'0FF0u) == 0x0100'0090u) // SWP/SWPB
                return mem_access{base, bit(insn, 22) ? 1u : 4u, true, true};
            if ((insn & 0x0F80'00F0u) == 0x0180'0090u) { // LDREX/STREX{,B,H,D}
                static constexpr std::uint32_t sizes[4] = {4, 8, 1, 2};
                return mem_access{base, sizes[bits(insn, 22, 21)], l, !l};
            }
            return std::nullopt; // multiplies
        }
        const std::uint32_t off = bit(insn, 22) ? ((bits(insn, 11, 8) << 4) | bits(insn, 3, 0)) : reg_value(regs, bits(insn, 3, 0), pc);
        const std::uint32_t addr = indexed(off);
        if (op2 == 1) return mem_access{addr, 2, l, !l};                    // LDRH/STRH
        if (op2 == 2) return l ? mem_access{addr, 1, true, false} : mem_access{addr, 8, true, false};  // LDRSB/LDRD
        return l ? mem_access{addr, 2, true, false} : mem_access{addr, 8, false, true};                 // LDRSH/STRD
    }
    // LDM/STM.
    if (bits(insn, 27, 25) == 0b100) {
        const std::uint32_t n = 4u * static_cast<std::uint32_t>(std::popcount(bits(insn, 15, 0)));
        if (n == 0) return std::nullopt;
        const std::uint32_t start = u ? (p ? base + 4 : base) : (p ? base - n : base - n + 4);
        return mem_access{start, n, l, !l};
    }
    // VLDR/VSTR/VLDM/VSTM (coprocessors 10 and 11).
    if (bits(insn, 27, 25) == 0b110 && (bits(insn, 11, 8) & 0xE) == 0xA) {
        const std::uint32_t imm = bits(insn, 7, 0) * 4u;
        if (p && !w) { // VLDR/VSTR
            const std::uint32_t b = rn == 15 ? ((pc + 8) & ~3u) : base;
            return mem_access{u ? b + imm : b - imm, bits(insn, 11, 8) == 0xB ? 8u : 4u, l, !l};
        }
        if (!p && u) return mem_access{base, imm, l, !l};   // IA
        if (p && !u && w) return mem_access{base - imm, imm, l, !l}; // DB
        return std::nullopt; // 64-bit core↔extension register moves
    }
    return std::nullopt;
}

bool may_write_register(std::uint32_t insn, unsigned reg)
{
    const std::uint32_t cond = insn >> 28;
    const unsigned rd = bits(insn, 15, 12), rn = bits(insn, 19, 16);
    if (cond == 0xF) {
        if ((insn & 0xFE00'0000u) == 0xFA00'0000u) return reg == 14 || reg == 15; // BLX immediate
        if ((insn & 0xFF00'0000u) == 0xF400'0000u) return bits(insn, 3, 0) != 15 && reg == rn; // NEON LS writeback
        if ((insn & 0xFE50'FFFFu) == 0xF810'0A00u) return bit(insn, 21) && reg == rn; // RFE
        return false;
    }
    if (bits(insn, 27, 25) == 0b000 && bit(insn, 7) && bit(insn, 4)) { // multiply, extra load/store, sync
        if (bits(insn, 6, 5) != 0) {
            const bool p = bit(insn, 24), w = bit(insn, 21), l = bit(insn, 20);
            const bool loads = l || bits(insn, 6, 5) == 2; // LDRD is encoded with L = 0
            return (loads && (reg == rd || reg == rd + 1)) || ((!p || w) && reg == rn);
        }
        return reg == rd || reg == rn;
    }
    if (bits(insn, 27, 26) == 0b00) {
        if (bits(insn, 27, 23) == 0b00010 && !bit(insn, 20)) // miscellaneous: MRS, BLX, CLZ, QADD, SMLAxy, …
            return reg == rd || reg == rn || reg == 14;
        const unsigned op = bits(insn, 24, 21);
        if (bit(insn, 20) && op >= 8 && op <= 11) return false; // TST, TEQ, CMP, CMN
        return reg == rd;
    }
    if (bits(insn, 27, 26) == 0b01) {
        if (bit(insn, 25) && bit(insn, 4)) return reg == rd || reg == rn; // media
        const bool p = bit(insn, 24), w = bit(insn, 21), l = bit(insn, 20);
        return (l && reg == rd) || ((!p || w) && reg == rn);
    }
    if (bits(insn, 27, 25) == 0b100) return (bit(insn, 20) && bit(insn, reg)) || (bit(insn, 21) && reg == rn);
    if (bits(insn, 27, 25) == 0b101) return reg == 15 || (bit(insn, 24) && reg == 14);
    if (bits(insn, 27, 21) == 0b1100010) return bit(insn, 20) && (reg == rd || reg == rn); // MRRC, VMOV rt, rt2
    if (bits(insn, 27, 25) == 0b110) return bit(insn, 21) && reg == rn;
    if (bits(insn, 27, 24) == 0b1110) return bit(insn, 20) && bit(insn, 4) && reg == rd; // MRC, VMOV rt, sN, VMRS
    if (bits(insn, 27, 24) == 0b1111) return false; // SVC
    return true;
}

std::optional<unsigned> find_faulting_access(std::span<const std::uint32_t> block, std::uint32_t block_address,
                                             const reg_file& regs, std::uint32_t fault_address, bool write,
                                             const std::function<bool(std::uint32_t)>& mapped)
{
    std::vector<unsigned> candidates;
    for (unsigned i = 0; i < block.size(); ++i) {
        const auto a = decode_access(block[i], block_address + 4 * i, regs);
        if (a && a->contains(fault_address) && (write ? a->write : a->read)) candidates.push_back(i);
    }
    if (candidates.empty()) return std::nullopt;
    // Latest first: hypothesis "candidates[k] faulted" holds unless an earlier candidate, with its address
    // registers rolled back to its own execution, would already have touched unmapped memory.
    for (std::size_t k = candidates.size(); k-- > 0;) {
        const unsigned f = candidates[k];
        bool consistent = true;
        for (std::size_t j = 0; j < k && consistent; ++j) {
            const unsigned c = candidates[j];
            unsigned regs_used[2], nregs;
            address_registers(block[c], regs_used, nregs);
            reg_file then = regs;
            bool known = true;
            for (unsigned ri = 0; ri < nregs && known; ++ri) {
                const unsigned r = regs_used[ri];
                if (r == 15) continue;
                for (unsigned i = f; i-- > c;) {
                    if (!may_write_register(block[i], r)) continue;
                    const auto d = known_delta(block[i], block_address + 4 * i, then, r);
                    if (!d) {
                        known = false;
                        break;
                    }
                    then.r[r] = static_cast<std::uint32_t>(then.r[r] - *d);
                }
            }
            if (!known) continue; // cannot roll back: no evidence against the hypothesis
            const auto a = decode_access(block[c], block_address + 4 * c, then);
            if (a && (!mapped(a->address) || !mapped(a->address + a->size - 1))) consistent = false;
        }
        if (consistent) return f;
    }
    return candidates.front();
}

} // namespace adas::vp::arm
