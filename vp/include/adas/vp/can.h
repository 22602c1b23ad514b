#pragma once
/// CAN frames, bus nodes and the timed CAN bus (docs/vp-can.md).
///
/// Time model. Nodes (the vECUs' CAN controllers, the residual-bus node of a tool coupling) are thread-confined:
/// inside a quantum they only queue transmit requests stamped with their local time. At every quantum boundary
/// the SystemC thread calls can_bus::exchange(boundary): the bus collects the requests of every node in attach
/// order and replays the bus from where it stopped up to the boundary — a frame starts when the bus is idle and
/// it is the lowest identifier among the requests pending at that moment; losers retry at the next bus idle. A
/// frame takes its exact bit count (stuff bits included) times the bit time. A frame that *started* before the
/// boundary is committed; its end time is its delivery time to every other node (receive()) and the TX-done
/// time for its sender (transmitted()). When that time already lies behind a receiver's local time (it was
/// decided at the boundary), the receiver sees it at the boundary: latency is then rounded up to the quantum.
/// Everything happens on one thread in a fixed order, so a run is bit-identical for any host thread count.
///
/// Details fixed here: a frame's end (delivery, TX-done, trace time) is the end of its intermission, when the bus
/// is idle again; a frame starts only strictly before the boundary (one starting at the boundary could still meet
/// a request of the next quantum stamped with the boundary); aborts of a quantum are applied before its replay,
/// so an aborted request never starts in the quantum of its abort (take_tx_aborts is called before
/// take_tx_requests); two requests with identical arbitration fields go in attach order, then request order.
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::vp {

/// One classic CAN data (or remote) frame.
struct can_frame {
    std::uint32_t id = 0;      ///< 11-bit (standard) or 29-bit (extended) identifier
    bool extended = false;     ///< 29-bit identifier (IDE)
    bool remote = false;       ///< remote transmission request (no data bytes on the wire)
    std::uint8_t dlc = 0;      ///< 0..8
    std::array<std::uint8_t, 8> data{};

    friend bool operator==(const can_frame&, const can_frame&) = default;
};

/// A frame a node wants to send, stamped with the node's local time when it asked.
struct can_tx_request {
    can_frame frame;
    sim_time requested{};
    std::uint32_t tag = 0; ///< the node's handle for it (a mailbox index); comes back in transmitted()
};

/// Something attached to a bus. All calls come from the SystemC thread at quantum boundaries.
class can_node {
public:
    virtual ~can_node() = default;
    /// For the trace and messages ("ecu0", "rbs").
    virtual std::string can_node_name() const = 0;
    /// Requests made since the last call, in the order they were made.
    virtual std::vector<can_tx_request> take_tx_requests() = 0;
    /// Tags of requests the node withdrew since the last call (aborted mailboxes); only requests that have not
    /// started on the bus are withdrawn.
    virtual std::vector<std::uint32_t> take_tx_aborts() { return {}; }
    /// Request `tag` went out; its last bit was at `at`.
    virtual void transmitted(std::uint32_t tag, sim_time at) = 0;
    /// Another node's frame was completely received at `at` (≤ the boundary: then the node acts on it at the
    /// boundary; > the boundary: at `at` exactly).
    virtual void receive(const can_frame& frame, sim_time at) = 0;
};

/// Bits on the wire of `frame` from SOF to the end of the intermission, stuff bits included (computed from the
/// actual bit pattern, CRC-15 included). Throws adas::error for a DLC above 8 or an identifier out of range.
unsigned can_frame_bits(const can_frame& frame);

/// The CRC-15 (polynomial 0x4599) of `frame`'s bits from SOF to the end of the data field.
std::uint16_t can_frame_crc(const can_frame& frame);

/// The arbitration field as an ordered key: a lower key wins arbitration (bit-wise, dominant 0 first: base
/// identifier, RTR/SRR, IDE, extended identifier, RTR).
std::uint64_t can_arbitration_key(const can_frame& frame);

/// Counters of a bus.
struct can_bus_stats {
    std::uint64_t frames = 0;
    std::uint64_t bits = 0;
    std::uint64_t arbitration_losses = 0; ///< times a pending request lost to a lower identifier
    sim_duration busy{};                  ///< time the bus carried frames
};

/// One CAN bus.
class can_bus {
public:
    /// `name` appears in the trace ("can0"); `bitrate` in bit/s (1..1e9). When it does not divide 1e9, a frame
    /// lasts round(bits × 1e9 / bitrate) ns and bit_time() is rounded.
    explicit can_bus(std::string name, std::uint32_t bitrate = 500'000);
    ~can_bus();
    can_bus(const can_bus&) = delete;
    can_bus& operator=(const can_bus&) = delete;

    /// Attaches a node (not owned). Attach order breaks ties and orders the exchange.
    void attach(can_node& node);
    /// Writes every frame, at its end time, in candump log format ("(1.000250) can0 123#DEADBEEF").
    void trace_to(const std::filesystem::path& file);
    /// Runs the bus up to `boundary` (see the file comment). Call at every quantum boundary, in time order.
    void exchange(sim_time boundary);
    /// Flushes the trace. Writing a frame or flushing throws adas::error once the trace file could not be written
    /// (disk full, a file size limit), naming the bus and the file.
    void flush();

    const std::string& name() const { return name_; }
    std::uint32_t bitrate() const { return bitrate_; }
    sim_duration bit_time() const { return bit_time_; }
    const can_bus_stats& stats() const { return stats_; }
    /// Busy time over `elapsed` (0..1).
    double load(sim_duration elapsed) const;
    /// How long `frame` occupies this bus (can_frame_bits() bit times).
    sim_duration frame_duration(const can_frame& frame) const;
    /// When the bus is next idle (end of the last committed frame).
    sim_time idle_at() const { return idle_at_; }

private:
    struct pending {
        can_tx_request request;
        std::size_t node;      // index in nodes_
        std::uint64_t key;     // can_arbitration_key
    };
    void commit(std::size_t winner, sim_time start);
    sim_duration duration_of(std::int64_t bits) const;

    std::string name_;
    std::uint32_t bitrate_;
    sim_duration bit_time_;
    std::vector<can_node*> nodes_;
    std::vector<pending> pending_; // requests not yet on the bus
    sim_time idle_at_{};           // when the bus is next idle
    can_bus_stats stats_;
    std::ofstream trace_;
    std::filesystem::path trace_file_;
    void check_trace() const;
};

/// candump-format line for a frame ended at `at`: "(seconds.micro) bus ID#DATA" (3 hex digits for standard,
/// 8 for extended identifiers; "ID#R" for remote frames).
std::string candump_line(const can_frame& frame, sim_time at, const std::string& bus);

} // namespace adas::vp
