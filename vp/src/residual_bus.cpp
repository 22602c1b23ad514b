#include "adas/vp/residual_bus.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <utility>

#include "adas/core/error.h"

namespace adas::vp {

residual_bus::residual_bus(dbc::database db, std::string node) : db_(std::move(db)), node_(std::move(node))
{
    const std::string where = db_.source.empty() ? std::string("DBC") : db_.source.string();
    if (!db_.has_node(node_)) {
        std::string nodes;
        for (const auto& n : db_.nodes) nodes += (nodes.empty() ? "" : ", ") + n;
        throw error(where + ": the residual-bus node '" + node_ + "' is not in the BU_ list (it has: " +
                    (nodes.empty() ? "none" : nodes) + ")");
    }
    std::map<std::string, const dbc::message*, std::less<>> owner;
    rx_values_.resize(db_.messages.size());
    for (std::size_t mi = 0; mi < db_.messages.size(); ++mi) {
        const auto& m = db_.messages[mi];
        const bool input = m.transmitter == node_;
        tx_message tx{mi, {}, {}, false, {}};
        for (const auto& s : m.signals) {
            if (auto [it, fresh] = owner.emplace(s.name, &m); !fresh)
                throw error(at_location(where, s.line, "signal name '" + s.name + "' is used in message '" +
                                                           it->second->name + "' and in '" + m.name +
                                                           "' (the residual bus maps names to FMI variables: make them unique)"));
            endpoints_.push_back({&m, &s, input});
            values_.push_back(s.initial_value());
            (input ? tx.values : rx_values_[mi]).push_back(endpoints_.size() - 1);
        }
        if (input) tx_.push_back(std::move(tx));
    }
}

std::optional<std::size_t> residual_bus::index_of(std::string_view name) const
{
    for (std::size_t i = 0; i < endpoints_.size(); ++i)
        if (endpoints_[i].signal->name == name) return i;
    return std::nullopt;
}

std::size_t residual_bus::checked_index(std::string_view name) const
{
    if (auto i = index_of(name)) return *i;
    throw error("residual bus " + node_ + ": no signal '" + std::string(name) + "' in " + db_.source.string());
}

void residual_bus::set(std::string_view name, double value) { set(checked_index(name), value); }

void residual_bus::set(std::size_t index, double value)
{
    if (!endpoints_.at(index).input)
        throw error("residual bus " + node_ + ": signal '" + endpoints_[index].signal->name + "' is sent by " +
                    endpoints_[index].message->transmitter + ", not by " + node_ + ": it can only be read");
    values_[index] = value;
}

double residual_bus::get(std::string_view name) const { return values_[checked_index(name)]; }

void residual_bus::deliver(sim_time t)
{
    std::size_t used = 0;
    for (; used < received_.size() && received_[used].at <= t; ++used) {
        const auto& f = received_[used].frame;
        const auto* m = db_.find(f.id, f.extended);
        const auto mi = static_cast<std::size_t>(m - db_.messages.data());
        for (const auto e : rx_values_[mi]) values_[e] = dbc::unpack(*endpoints_[e].signal, f.data);
        ++stats_.frames_received;
    }
    received_.erase(received_.begin(), received_.begin() + static_cast<std::ptrdiff_t>(used));
}

std::set<std::pair<std::uint32_t, bool>> residual_bus::sent_messages() const
{
    std::set<std::pair<std::uint32_t, bool>> out;
    for (const auto& tx : tx_) out.insert({db_.messages[tx.message].id, db_.messages[tx.message].extended});
    return out;
}

void residual_bus::send_due(sim_time t)
{
    if (!sending_) return;
    for (auto& tx : tx_) {
        const auto& m = db_.messages[tx.message];
        const auto cycle = m.cycle_time.count();
        if (cycle > 0 && t < tx.next_due) continue;
        can_frame f;
        f.id = m.id;
        f.extended = m.extended;
        f.dlc = m.dlc;
        for (const auto e : tx.values) dbc::pack(*endpoints_[e].signal, values_[e], f.data);
        if (cycle > 0) {
            tx.next_due = sim_time{sim_duration{(t.time_since_epoch().count() / cycle + 1) * cycle}};
        } else {
            if (tx.last_sent && *tx.last_sent == f.data) continue;
        }
        if (tx.in_flight) { // its last frame is still waiting for the bus: do not pile up requests
            ++stats_.overruns;
            continue;
        }
        tx.last_sent = f.data;
        tx.in_flight = true;
        requests_.push_back({f, t, static_cast<std::uint32_t>(&tx - tx_.data())});
        ++stats_.frames_queued;
    }
}

std::string residual_bus::can_node_name() const
{
    std::string n = node_;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return n;
}

std::vector<can_tx_request> residual_bus::take_tx_requests() { return std::exchange(requests_, {}); }

void residual_bus::transmitted(std::uint32_t tag, sim_time)
{
    tx_.at(tag).in_flight = false;
    ++stats_.frames_sent;
}

void residual_bus::receive(const can_frame& frame, sim_time at)
{
    const auto* m = frame.remote ? nullptr : db_.find(frame.id, frame.extended);
    if (!m || m->transmitter == node_ || frame.dlc < m->dlc) {
        ++stats_.frames_ignored;
        return;
    }
    // The bus delivers in time order; keep it so even if a later exchange brings an earlier end (it cannot).
    auto pos = std::upper_bound(received_.begin(), received_.end(), at,
                                [](sim_time a, const rx_frame& r) { return a < r.at; });
    received_.insert(pos, {frame, at});
}

} // namespace adas::vp
