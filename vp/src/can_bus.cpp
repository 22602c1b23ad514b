#include "adas/vp/can.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "adas/core/error.h"

namespace adas::vp {

namespace {

/// The bits of a frame from SOF to the end of the CRC sequence, before stuffing (true = recessive 1). At most
/// 1 + 32 + 6 + 64 + 15 = 118 bits: a fixed array, no allocation (the bus computes this for every frame it carries).
class bit_pattern {
public:
    static constexpr unsigned capacity = 128;
    void put(std::uint32_t value, unsigned width)
    {
        for (unsigned i = width; i-- > 0;) bits_[size_++] = ((value >> i) & 1u) != 0;
    }
    const bool* begin() const { return bits_.data(); }
    const bool* end() const { return bits_.data() + size_; }
    unsigned size() const { return size_; }

private:
    std::array<bool, capacity> bits_{};
    unsigned size_ = 0;
};

void check(const can_frame& f)
{
    if (f.dlc > 8)
        throw error("CAN frame " + std::to_string(f.id) + ": DLC " + std::to_string(f.dlc) +
                    " is not a classic CAN length (0..8)");
    if (f.id >= (f.extended ? (1u << 29) : (1u << 11)))
        throw error("CAN frame: identifier 0x" + [&] {
            char b[16];
            std::snprintf(b, sizeof b, "%X", f.id);
            return std::string(b);
        }() + (f.extended ? " does not fit 29 bits" : " does not fit 11 bits (set extended for a 29-bit identifier)"));
}

/// SOF .. end of the data field.
bit_pattern head_of(const can_frame& f)
{
    check(f);
    bit_pattern p;
    p.put(0, 1); // SOF
    if (f.extended) {
        p.put(f.id >> 18, 11);        // base identifier
        p.put(1, 1);                  // SRR (recessive)
        p.put(1, 1);                  // IDE (recessive: extended)
        p.put(f.id & 0x3FFFFu, 18);   // identifier extension
        p.put(f.remote ? 1 : 0, 1);   // RTR
        p.put(0, 2);                  // r1, r0
    } else {
        p.put(f.id, 11);
        p.put(f.remote ? 1 : 0, 1); // RTR
        p.put(0, 1);                // IDE (dominant: standard)
        p.put(0, 1);                // r0
    }
    p.put(f.dlc, 4);
    if (!f.remote)
        for (unsigned i = 0; i < f.dlc; ++i) p.put(f.data[i], 8);
    return p;
}

std::uint16_t crc15(const bit_pattern& bits)
{
    std::uint16_t crc = 0;
    for (bool b : bits) {
        const bool next = b != (((crc >> 14) & 1u) != 0);
        crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFFu);
        if (next) crc ^= 0x4599u;
    }
    return crc;
}

/// CRC delimiter, ACK slot, ACK delimiter, 7 bits EOF, 3 bits intermission: fixed form, never stuffed.
constexpr unsigned unstuffed_tail_bits = 1 + 1 + 1 + 7 + 3;

} // namespace

std::uint16_t can_frame_crc(const can_frame& frame) { return crc15(head_of(frame)); }

unsigned can_frame_bits(const can_frame& frame)
{
    auto p = head_of(frame);
    p.put(crc15(p), 15);
    // A stuff bit (the complement) follows every run of 5 equal bits; it starts the next run itself.
    unsigned stuffed = 0, run = 0;
    bool last = false;
    for (bool b : p) {
        if (run > 0 && b == last) {
            ++run;
        } else {
            last = b;
            run = 1;
        }
        if (run == 5) {
            ++stuffed;
            last = !b;
            run = 1;
        }
    }
    return p.size() + stuffed + unstuffed_tail_bits;
}

std::uint64_t can_arbitration_key(const can_frame& f)
{
    check(f);
    // 11 base bits, RTR (standard) or SRR (extended, recessive), IDE, 18 extension bits, RTR (extended).
    // Bits a standard frame does not send stay 0: it has already won or lost by IDE.
    const std::uint64_t base = f.extended ? (f.id >> 18) : f.id;
    std::uint64_t key = base << 21;
    if (f.extended) {
        key |= 1ull << 20; // SRR
        key |= 1ull << 19; // IDE
        key |= static_cast<std::uint64_t>(f.id & 0x3FFFFu) << 1;
        key |= f.remote ? 1u : 0u;
    } else {
        key |= static_cast<std::uint64_t>(f.remote ? 1u : 0u) << 20;
    }
    return key;
}

std::string candump_line(const can_frame& frame, sim_time at, const std::string& bus)
{
    const auto us = at.time_since_epoch().count() / 1000;
    char head[64];
    std::snprintf(head, sizeof head, "(%010lld.%06lld) ", static_cast<long long>(us / 1'000'000),
                  static_cast<long long>(us % 1'000'000));
    std::string s = head + bus + " ";
    char id[16];
    std::snprintf(id, sizeof id, frame.extended ? "%08X#" : "%03X#", frame.id);
    s += id;
    if (frame.remote) {
        s += 'R';
        if (frame.dlc > 0 && frame.dlc <= 8) s += static_cast<char>('0' + frame.dlc); // can-utils: "123#R4"
    } else {
        static constexpr char hex[] = "0123456789ABCDEF";
        for (unsigned i = 0; i < frame.dlc && i < 8; ++i) {
            s += hex[frame.data[i] >> 4];
            s += hex[frame.data[i] & 0xF];
        }
    }
    return s;
}

can_bus::can_bus(std::string name, std::uint32_t bitrate) : name_(std::move(name)), bitrate_(bitrate)
{
    if (bitrate_ == 0 || bitrate_ > 1'000'000'000u)
        throw error("CAN bus " + name_ + ": bitrate " + std::to_string(bitrate_) +
                    " bit/s is out of range (1 .. 1e9; classic CAN: up to 1000000)");
    bit_time_ = sim_duration{(1'000'000'000ll + bitrate_ / 2) / bitrate_};
}

can_bus::~can_bus() = default;

void can_bus::attach(can_node& node) { nodes_.push_back(&node); }

void can_bus::trace_to(const std::filesystem::path& file)
{
    trace_.close();
    trace_.clear();
    trace_.open(file, std::ios::out | std::ios::trunc);
    trace_file_ = file;
    if (!trace_)
        throw error("CAN bus " + name_ + ": cannot write the trace file " + file.string() +
                    " (does its directory exist and is it writable?)");
}

sim_duration can_bus::frame_duration(const can_frame& frame) const { return duration_of(can_frame_bits(frame)); }

sim_duration can_bus::duration_of(std::int64_t bits) const
{
    if (1'000'000'000ll % bitrate_ == 0) return bits * bit_time_;
    return sim_duration{(bits * 1'000'000'000ll + bitrate_ / 2) / bitrate_};
}

void can_bus::exchange(sim_time boundary)
{
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
        const auto aborts = nodes_[n]->take_tx_aborts();
        if (aborts.empty()) continue;
        std::erase_if(pending_, [&](const pending& p) {
            return p.node == n && std::find(aborts.begin(), aborts.end(), p.request.tag) != aborts.end();
        });
    }
    for (std::size_t n = 0; n < nodes_.size(); ++n)
        for (auto& r : nodes_[n]->take_tx_requests()) {
            const auto key = can_arbitration_key(r.frame); // validates the frame
            pending_.push_back({std::move(r), n, key});
        }

    while (!pending_.empty()) {
        // The bus is next free at idle_at_; if nobody waits then, it starts with the earliest request.
        sim_time start = pending_.front().request.requested;
        for (const auto& p : pending_) start = std::min(start, p.request.requested);
        start = std::max(start, idle_at_);
        if (start >= boundary) break;
        std::size_t winner = pending_.size();
        std::uint64_t contenders = 0;
        for (std::size_t i = 0; i < pending_.size(); ++i) {
            if (pending_[i].request.requested > start) continue;
            ++contenders;
            if (winner == pending_.size() || pending_[i].key < pending_[winner].key) winner = i; // first of equals
        }
        stats_.arbitration_losses += contenders - 1;
        commit(winner, start);
    }
}

void can_bus::commit(std::size_t winner, sim_time start)
{
    const pending p = pending_[winner];
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(winner));
    const auto bits = can_frame_bits(p.request.frame);
    const auto length = duration_of(bits);
    const sim_time end = start + length;
    idle_at_ = end;
    ++stats_.frames;
    stats_.bits += bits;
    stats_.busy += length;
    if (trace_.is_open()) {
        trace_ << candump_line(p.request.frame, end, name_) << '\n';
        check_trace();
    }
    for (std::size_t n = 0; n < nodes_.size(); ++n)
        if (n == p.node)
            nodes_[n]->transmitted(p.request.tag, end);
        else
            nodes_[n]->receive(p.request.frame, end);
}

void can_bus::flush()
{
    if (!trace_.is_open()) return;
    trace_.flush();
    check_trace();
}

void can_bus::check_trace() const
{
    if (!trace_)
        throw error("CAN bus " + name_ + ": writing the trace file " + trace_file_.string() +
                    " failed (is the disk full, or the file over a size limit?)");
}

double can_bus::load(sim_duration elapsed) const
{
    if (elapsed <= sim_duration::zero()) return 0.0;
    return std::min(1.0, static_cast<double>(stats_.busy.count()) / static_cast<double>(elapsed.count()));
}

} // namespace adas::vp
