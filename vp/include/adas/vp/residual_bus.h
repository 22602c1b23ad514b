#pragma once
/// The residual-bus node: the paper's FMU residual-bus coupling (Fig. 5, docs/vp-residual-bus.md). It stands on
/// a CAN bus for every node of a DBC except the ECUs: the messages its node (default "RBS") transmits are built
/// from values the co-simulation sets (FMI inputs → frames), every other message of the DBC is decoded into values
/// the co-simulation reads (frames → FMI outputs).
///
/// Time model. The owner calls on_boundary(t) at every quantum boundary, after the bus exchange of t:
/// - received frames whose delivery time is ≤ t become visible (get() returns their values);
/// - every input message whose cycle is due (cycle times aligned to multiples of the cycle from t = 0; a due time
///   between two boundaries is served at the next boundary) is packed from the current values and queued as a
///   transmit request stamped t. A message with cycle 0 (event only) is queued at the first boundary and then
///   whenever its packed bytes change.
/// Queuing after the exchange of t changes nothing on the bus: a frame requested at t cannot start before the
/// exchange of the next boundary anyway (can.h: frames start strictly before the boundary), so the tool coupling
/// may also set new inputs and call send_due(t) at the start of its next step — which it does, so that frames
/// stamped t carry the FMI inputs of time t.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "adas/core/time.h"
#include "adas/vp/can.h"
#include "adas/vp/dbc.h"

namespace adas::vp {

/// Counters of a residual-bus node.
struct residual_bus_stats {
    std::uint64_t frames_queued = 0;   ///< transmit requests made
    std::uint64_t frames_sent = 0;     ///< of them, on the bus (transmitted())
    std::uint64_t frames_received = 0; ///< frames of output messages decoded
    std::uint64_t frames_ignored = 0;  ///< frames not in the DBC, remote frames, frames shorter than their DLC
    std::uint64_t overruns = 0;        ///< due cycles skipped because the message's last frame had not gone out yet
};

/// A can_node built from a DBC.
class residual_bus final : public can_node {
public:
    /// One signal of the DBC as the co-simulation sees it.
    struct endpoint {
        const dbc::message* message;
        const dbc::signal* signal;
        bool input; ///< transmitted by this node: set() it; otherwise get() it
    };

    /// Uses the messages of `db` (copied); `node` must be in its BU_ list. Signal names must be unique in the DBC
    /// (they are FMI variable names); throws adas::error naming the two messages otherwise.
    explicit residual_bus(dbc::database db, std::string node = "RBS");

    /// The node it plays.
    const std::string& node() const { return node_; }
    /// The database.
    const dbc::database& database() const { return db_; }
    /// Every signal, inputs and outputs, in DBC order.
    const std::vector<endpoint>& endpoints() const { return endpoints_; }
    /// Index into endpoints() of signal `name`, or nothing.
    std::optional<std::size_t> index_of(std::string_view name) const;

    /// Sets input `name` (physical value; packed at the next due boundary). Throws for an unknown name or an output.
    void set(std::string_view name, double value);
    void set(std::size_t index, double value);
    /// The value of a signal: for an output the last received (initially signal::initial_value()), for an input
    /// the last set (initially the same).
    double get(std::string_view name) const;
    double get(std::size_t index) const { return values_.at(index); }

    /// deliver(t) then send_due(t): call at every quantum boundary after the bus exchange (see the file comment).
    void on_boundary(sim_time t)
    {
        deliver(t);
        send_due(t);
    }
    /// Makes received frames with delivery time ≤ t visible.
    void deliver(sim_time t);
    /// Queues the input messages due at t, stamped t (nothing while sending is off).
    void send_due(sim_time t);
    /// Off: the residual bus only listens; a CAN log replay sends its frames instead (can_log.h).
    void set_sending(bool on) { sending_ = on; }
    /// The (identifier, extended) of every message it sends.
    std::set<std::pair<std::uint32_t, bool>> sent_messages() const;

    /// Counters.
    const residual_bus_stats& stats() const { return stats_; }

    // can_node
    std::string can_node_name() const override;
    std::vector<can_tx_request> take_tx_requests() override;
    void transmitted(std::uint32_t tag, sim_time at) override;
    void receive(const can_frame& frame, sim_time at) override;

private:
    struct tx_message {
        std::size_t message;             // index into db_.messages
        std::vector<std::size_t> values; // endpoint indices
        sim_time next_due{};
        bool in_flight = false;
        std::optional<dbc::frame_data> last_sent; // event messages: what went out last
    };
    struct rx_frame {
        can_frame frame;
        sim_time at;
    };
    std::size_t checked_index(std::string_view name) const;

    dbc::database db_;
    std::string node_;
    std::vector<endpoint> endpoints_;
    std::vector<double> values_;
    std::vector<tx_message> tx_;
    std::vector<std::vector<std::size_t>> rx_values_; // per db_ message: its endpoint indices (outputs only)
    std::vector<can_tx_request> requests_;
    std::vector<rx_frame> received_;
    bool sending_ = true;
    residual_bus_stats stats_;
};

} // namespace adas::vp
