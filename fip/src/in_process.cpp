// The C table of an in-process tool library (in_process.h): every exception stops at this boundary and becomes a
// message for the adapter.
#include "adas/fip/in_process.h"

#include <atomic>
#include <exception>

#include "adas/fip/frame.h"

namespace adas::fip {

namespace {

/// What module_table() was given; one per library (ADAS_FIP_MODULE_ENTRY calls it once).
struct module_info {
    std::string tool_name;
    tool_factory make;
    int max_instances = 0;
    std::atomic<int> open{0};
    adas_fip_module table{};
};

module_info* info_ = nullptr;

void send(adas_fip_sink sink, void* context, std::string_view text) { sink(context, text.data(), text.size()); }

void* open_session(int argc, const char* const argv[], adas_fip_sink error, void* context, int* busy)
{
    module_info& m = *info_;
    if (busy) *busy = 0;
    if (m.max_instances > 0 && m.open.fetch_add(1) >= m.max_instances) {
        m.open.fetch_sub(1);
        if (busy) *busy = 1;
        send(error, context,
             "tool '" + m.tool_name + "' allows " + std::to_string(m.max_instances) +
                 " instance(s) per process and this process already has them");
        return nullptr;
    }
    if (m.max_instances <= 0) m.open.fetch_add(1);
    try {
        std::vector<std::string> args(argv, argv + argc);
        return new in_process_session(m.make(args));
    } catch (const std::exception& e) {
        m.open.fetch_sub(1);
        send(error, context, "tool '" + m.tool_name + "': " + e.what());
    } catch (...) {
        m.open.fetch_sub(1);
        send(error, context, "tool '" + m.tool_name + "': unknown exception while creating it");
    }
    return nullptr;
}

int exchange_frames(void* session, const char* frames, std::size_t size, adas_fip_sink sink, void* context)
{
    auto& s = *static_cast<in_process_session*>(session);
    thread_local std::string answers;
    answers.clear();
    try {
        const bool done = s.exchange(std::string_view(frames, size), answers);
        send(sink, context, answers);
        return done ? 1 : 0;
    } catch (const std::exception& e) {
        send(sink, context, e.what());
    } catch (...) {
        send(sink, context, "unknown exception in the in-process tool");
    }
    return -1;
}

void close_session(void* session)
{
    delete static_cast<in_process_session*>(session);
    info_->open.fetch_sub(1);
}

} // namespace

const adas_fip_module* module_table(const char* tool_name, tool_factory make, int max_instances)
{
    static module_info m;
    m.tool_name = tool_name;
    m.make = std::move(make);
    m.max_instances = max_instances;
    m.table = adas_fip_module{ADAS_FIP_MODULE_ABI, m.tool_name.c_str(), open_session, exchange_frames, close_session};
    info_ = &m;
    return &m.table;
}

} // namespace adas::fip
