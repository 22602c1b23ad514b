#pragma once
/// Base of the memory-mapped peripherals: a SystemC module with a TLM-2.0 target socket `in` that decodes
/// accesses into its register_bank. Thread-confined: b_transport is called from the owning vECU's CPU thread
/// and only uses the annotated delay for time (never sc_time_stamp(), wait() or notify()).
#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "adas/core/time.h"
#include "adas/vp/register_bank.h"
#include "adas/vp/vecu_context.h"

namespace adas::vp {

/// A register-based TLM target.
class peripheral : public sc_core::sc_module {
public:
    tlm_utils::simple_target_socket<peripheral> in; ///< bus side: 8/16/32-bit reads and writes

    peripheral(sc_core::sc_module_name name, vecu_context& ctx);

    /// All registers and model state back to reset (models extend it).
    virtual void reset();

    register_bank& registers() { return regs_; }

protected:
    /// Time of the transaction being served (set before every register callback).
    sim_time now() const { return now_; }
    vecu_context& context() { return ctx_; }
    /// Logs a warning once per `key`.
    void warn_once(const std::string& key, const std::string& message) { regs_.warn_once(key, message, now_); }

    vecu_context& ctx_;
    register_bank regs_;

private:
    void b_transport(tlm::tlm_generic_payload& tx, sc_core::sc_time& delay);
    unsigned int transport_dbg(tlm::tlm_generic_payload& tx);
    sim_time now_{};
};

} // namespace adas::vp
