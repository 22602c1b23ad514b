#pragma once
/// CAN log replay (docs/resim.md "CAN log replay"): the frames of a candump log file (the format the bus trace
/// and can-utils' candump -l write, canplayer reads) put back onto a bus by a node of their own, each at the time it
/// went out in the recording, in place of the node that sent them then (the residual bus's sensor frames).
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "adas/vp/can.h"

namespace adas::vp {

/// One frame of a candump log: its time (the end of the frame, as the bus trace writes it) and the frame.
struct logged_frame {
    sim_time at{};
    can_frame frame;
};

/// Reads a candump log file: lines "(SECONDS) BUS ID#DATA" ("ID#R" remote; 3 hex digits standard, 8 extended).
/// Only frames of `bus` (empty: any). Throws adas::error naming the file and line of a malformed line.
std::vector<logged_frame> read_candump(const std::filesystem::path& file, const std::string& bus = "");

/// Plays logged frames onto a bus. A frame is requested at the quantum boundary of the quantum it started in
/// (its end minus its duration on `bus`), where the residual bus asked for it in the recording, so arbitration
/// and timing repeat. Only frames whose identifiers are in `ids` (id, extended) are played.
class can_log_player final : public can_node {
public:
    can_log_player(std::vector<logged_frame> log, const std::set<std::pair<std::uint32_t, bool>>& ids,
                   const can_bus& bus, sim_duration quantum);

    /// Releases the frames requested before `t` (call at every quantum boundary with the next boundary).
    void release_before(sim_time t);
    std::size_t played() const { return played_; }
    std::size_t total() const { return frames_.size(); }

    std::string can_node_name() const override { return "can-log"; }
    std::vector<can_tx_request> take_tx_requests() override;
    void transmitted(std::uint32_t, sim_time) override { ++played_; }
    void receive(const can_frame&, sim_time) override {}

private:
    std::vector<can_tx_request> frames_; // in request order
    std::size_t next_ = 0, played_ = 0;
    std::vector<can_tx_request> released_;
};

} // namespace adas::vp
