#include "adas/vp/register_bank.h"

#include <cstdio>

#include "adas/core/error.h"
#include "adas/vp/vecu_context.h"

namespace adas::vp {

namespace {
std::string hex(std::uint32_t v)
{
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08x", v);
    return buf;
}
std::string hex3(std::uint32_t v)
{
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%03x", v);
    return buf;
}
} // namespace

reg::reg(register_bank& bank, std::string name, std::uint32_t offset, std::uint32_t reset, reg_access access,
         std::uint32_t implemented)
    : value(reset), name_(std::move(name)), offset_(offset), reset_(reset), access_(access), implemented_(implemented)
{
    bank.add(this);
}

std::uint32_t reg::do_read(bool debug) const
{
    if (read_ && !(debug && read_side_effects_)) return read_();
    return value;
}

void reg::do_write(std::uint32_t v)
{
    if (write_) write_(v);
    else value = v & implemented_;
}

void register_bank::add(reg* r)
{
    if (r->offset() % 4 != 0) throw error(owner_ + ": register " + r->name() + " at unaligned offset " + hex3(r->offset()));
    if (by_offset_.count(r->offset()))
        throw error(owner_ + ": registers " + by_offset_[r->offset()]->name() + " and " + r->name() +
                    " share offset " + hex3(r->offset()));
    regs_.push_back(r);
    by_offset_[r->offset()] = r;
    if (r->offset() < 4096) {
        if (page_.empty()) page_.resize(1024, nullptr);
        page_[r->offset() / 4] = r;
    }
}

reg* register_bank::find(std::uint32_t offset) const
{
    if (offset < 4096) return page_.empty() ? nullptr : page_[offset / 4];
    auto it = by_offset_.find(offset & ~3u);
    return it == by_offset_.end() ? nullptr : it->second;
}

void register_bank::warn_once(const std::string& key, const std::string& message, sim_time at)
{
    if (warned_.insert(key).second) ctx_.log("warning", owner_, message, at);
}

std::uint32_t register_bank::read(std::uint32_t offset, unsigned size, sim_time at, bool debug)
{
    reg* r = find(offset);
    if (!r) {
        if (!debug) warn_once("r" + hex3(offset), "read of unimplemented offset " + hex3(offset) + " returns 0", at);
        return 0;
    }
    if (r->access() == reg_access::write_only) {
        if (!debug) warn_once("wo" + r->name(), "read of write-only register " + r->name() + " returns 0", at);
        return 0;
    }
    const std::uint32_t word = r->do_read(debug);
    const unsigned shift = (offset & 3u) * 8u;
    const std::uint32_t mask = size >= 4 ? 0xFFFF'FFFFu : ((1u << (8u * size)) - 1u);
    return (word >> shift) & mask;
}

void register_bank::write(std::uint32_t offset, unsigned size, std::uint32_t data, sim_time at)
{
    reg* r = find(offset);
    if (!r) {
        warn_once("w" + hex3(offset), "write of " + hex(data) + " to unimplemented offset " + hex3(offset) + " ignored", at);
        return;
    }
    if (r->access() == reg_access::read_only) {
        warn_once("ro" + r->name(), "write of " + hex(data) + " to read-only register " + r->name() + " ignored", at);
        return;
    }
    std::uint32_t v = data;
    if (size < 4) {
        const unsigned shift = (offset & 3u) * 8u;
        const std::uint32_t mask = ((1u << (8u * size)) - 1u) << shift;
        v = (r->value & ~mask) | ((data << shift) & mask);
    }
    const std::uint32_t tagged = v & ~r->implemented() & ~r->reset_value();
    if (tagged)
        warn_once("u" + r->name(), "write to " + r->name() + " sets unimplemented bits " + hex(tagged) + " (ignored)", at);
    r->do_write(v);
}

void register_bank::reset()
{
    for (auto* r : regs_) r->reset();
}

} // namespace adas::vp
