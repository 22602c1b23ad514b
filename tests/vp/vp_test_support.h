#pragma once
// Helpers of the VP tests: firmware paths, one-call platform runs, a TLM initiator for peripheral tests.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "adas/vp/can.h"
#include "adas/vp/platform.h"
#include "../support/temp_dir.h"

namespace adas::vp::test {

using adas::test_support::temp_dir;

/// A data frame with identifier `id` and the bytes of `data` (DLC = their count).
inline can_frame frame(std::uint32_t id, std::vector<std::uint8_t> data = {}, bool extended = false)
{
    can_frame f;
    f.id = id;
    f.extended = extended;
    f.dlc = static_cast<std::uint8_t>(data.size());
    for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
    return f;
}

/// build/firmware/<name>.elf
inline std::filesystem::path firmware(const std::string& name) { return std::filesystem::path(ADAS_FIRMWARE_DIR) / (name + ".elf"); }

/// A platform of the given firmware (one vECU each), console output off.
inline platform_config config_of(const std::vector<std::string>& firmwares, sim_duration quantum = std::chrono::milliseconds(1),
                                 const std::string& strategy = "per-vecu-threads", unsigned threads = 0)
{
    platform_config c;
    c.quantum = quantum;
    c.strategy = strategy;
    c.threads = threads;
    for (std::size_t i = 0; i < firmwares.size(); ++i) {
        vecu_config v;
        v.name = "ecu" + std::to_string(i);
        v.firmware = firmware(firmwares[i]);
        v.uart.console = false;
        c.vecus.push_back(v);
    }
    return c;
}

/// What one vECU did in a run.
struct vecu_result {
    vecu_state state;
    std::uint32_t exit_code;
    std::string uart;
    std::uint64_t instructions, cycles, idle_cycles;
    sim_time local_time;
    std::vector<trace_record> trace;
    std::string fault;
};

/// Runs a platform until every vECU stopped or `limit`, and collects the results.
inline std::vector<vecu_result> run_platform(const platform_config& c, sim_time limit = sim_time{std::chrono::seconds(20)})
{
    platform p(c);
    p.run(limit);
    p.finish();
    std::vector<vecu_result> out;
    for (auto* v : p.vecus()) {
        const auto s = v->stats();
        out.push_back({v->state(), v->exit_code(), v->uart_history(), s.instructions, s.cycles, s.idle_cycles, s.local_time,
                       v->trace_history(), v->fault_message()});
    }
    return out;
}

/// The firmware ran to its end: exited with 0, printed `summary` and no "WRONG" line.
inline void expect_passed(const vecu_result& r, const std::string& summary)
{
    EXPECT_EQ(r.state, vecu_state::exited) << r.fault;
    EXPECT_EQ(r.exit_code, 0u) << r.uart;
    EXPECT_NE(r.uart.find(summary), std::string::npos) << r.uart;
    EXPECT_EQ(r.uart.find("WRONG"), std::string::npos) << r.uart;
}

/// A TLM initiator that drives a target through b_transport at explicit simulated times.
class tlm_driver : public sc_core::sc_module {
public:
    tlm_utils::simple_initiator_socket<tlm_driver> out;
    vecu_context& ctx;

    tlm_driver(sc_core::sc_module_name n, vecu_context& c) : sc_core::sc_module(n), out("out"), ctx(c) {}

    std::uint32_t read(std::uint64_t addr, sim_time at = sim_time{}, unsigned size = 4)
    {
        std::uint32_t v = 0;
        transport(tlm::TLM_READ_COMMAND, addr, &v, size, at);
        return v;
    }
    void write(std::uint64_t addr, std::uint32_t v, sim_time at = sim_time{}, unsigned size = 4)
    {
        transport(tlm::TLM_WRITE_COMMAND, addr, &v, size, at);
    }
    tlm::tlm_response_status last_status = tlm::TLM_INCOMPLETE_RESPONSE;

private:
    void transport(tlm::tlm_command cmd, std::uint64_t addr, std::uint32_t* v, unsigned size, sim_time at)
    {
        tlm::tlm_generic_payload tx;
        tx.set_command(cmd);
        tx.set_address(addr);
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(v));
        tx.set_data_length(size);
        tx.set_streaming_width(size);
        tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        // The delay annotates the access time relative to the vECU's quantum start, as the CPU does.
        sc_core::sc_time delay = ctx.delay_of(at);
        out->b_transport(tx, delay);
        last_status = tx.get_response_status();
    }
};

} // namespace adas::vp::test
