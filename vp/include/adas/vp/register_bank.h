#pragma once
/// Memory-mapped registers as declared members (VCML style): each has a name, an offset, a reset value, an
/// access mode and the set of bits the model implements. Touching anything unimplemented is logged once
/// (Renode's tagged bits) instead of being silently ignored.
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::vp {

class vecu_context;
class register_bank;

/// Who may access a register.
enum class reg_access { read_write, read_only, write_only };

/// One 32-bit register.
class reg {
public:
    /// Registers itself with `bank` at `offset` (word aligned).
    reg(register_bank& bank, std::string name, std::uint32_t offset, std::uint32_t reset,
        reg_access access = reg_access::read_write, std::uint32_t implemented = 0xFFFF'FFFFu);
    reg(const reg&) = delete;
    reg& operator=(const reg&) = delete;

    /// Computes the value a read returns (lazy state such as a timer counter); default: the stored value.
    /// `side_effects` marks reads that change state (e.g. acknowledging an interrupt): a debugger's read
    /// then returns the stored value instead.
    void on_read(std::function<std::uint32_t()> f, bool side_effects = false)
    {
        read_ = std::move(f);
        read_side_effects_ = side_effects;
    }
    /// Handles a write of the (already merged) 32-bit value; default: stores `v & implemented`.
    void on_write(std::function<void(std::uint32_t)> f) { write_ = std::move(f); }

    const std::string& name() const { return name_; }
    std::uint32_t offset() const { return offset_; }
    std::uint32_t reset_value() const { return reset_; }
    reg_access access() const { return access_; }
    std::uint32_t implemented() const { return implemented_; }
    /// Back to the reset value.
    void reset() { value = reset_; }

    /// The stored value (what default reads return and default writes set).
    std::uint32_t value;

private:
    friend class register_bank;
    std::uint32_t do_read(bool debug) const;
    void do_write(std::uint32_t v);

    std::string name_;
    std::uint32_t offset_;
    std::uint32_t reset_;
    reg_access access_;
    std::uint32_t implemented_;
    std::function<std::uint32_t()> read_;
    std::function<void(std::uint32_t)> write_;
    bool read_side_effects_ = false;
};

/// The registers of one peripheral and the decoding of accesses to them.
class register_bank {
public:
    /// `owner` names the peripheral in log messages ("uart0").
    register_bank(vecu_context& ctx, std::string owner) : ctx_(ctx), owner_(std::move(owner)) {}

    /// A read of `size` (1, 2 or 4) bytes at `offset`; unmapped offsets read as zero (logged once).
    std::uint32_t read(std::uint32_t offset, unsigned size, sim_time at, bool debug = false);
    /// A write; sub-word writes merge into the stored value. Unmapped offsets and read-only registers ignore
    /// it (logged once); bits outside `implemented` are logged once per register.
    void write(std::uint32_t offset, unsigned size, std::uint32_t data, sim_time at);
    /// Every register back to its reset value.
    void reset();
    /// Logs a warning once per distinct `key` (for model-specific unimplemented features).
    void warn_once(const std::string& key, const std::string& message, sim_time at);

    /// The register at `offset` (word), or nullptr.
    reg* find(std::uint32_t offset) const;
    /// All registers, in declaration order.
    const std::vector<reg*>& registers() const { return regs_; }

private:
    friend class reg;
    void add(reg* r);
    vecu_context& ctx_;
    std::string owner_;
    std::vector<reg*> regs_;
    std::map<std::uint32_t, reg*> by_offset_;
    std::vector<reg*> page_; ///< offset / 4 → register for the first 4 KiB: MMIO decoding without a search
    std::set<std::string> warned_;
};

} // namespace adas::vp
