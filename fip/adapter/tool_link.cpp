#include "tool_link.h"

#include <dlfcn.h>

namespace adas::fip::adapter {

namespace {

void append_to(void* context, const char* data, std::size_t size)
{
    static_cast<std::string*>(context)->append(data, size);
}

} // namespace

in_process_link::in_process_link(const std::filesystem::path& library, const std::vector<std::string>& args)
    : library_(library)
{
    // RTLD_LOCAL: the tool's own copy of the FIP stub and its libraries stay out of the importer's symbol space;
    // RTLD_NODELETE: never unloaded (see the class comment).
    void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (!handle) {
        const char* why = ::dlerror();
        throw error("cannot load the in-process tool library " + library.string() + ": " + (why ? why : "?") +
                    " (rebuild the FMU, or run the tool as a process: FIP_TRANSPORT=unix)");
    }
    const auto entry = reinterpret_cast<adas_fip_module_entry>(::dlsym(handle, ADAS_FIP_MODULE_SYMBOL));
    if (!entry)
        throw error(library.string() + " does not export " ADAS_FIP_MODULE_SYMBOL
                    " (it is not an in-process FIP tool library: build it with ADAS_FIP_TOOL_MODULE)");
    module_ = entry();
    if (!module_ || module_->abi != ADAS_FIP_MODULE_ABI)
        throw error(library.string() + " speaks in-process ABI " + std::to_string(module_ ? module_->abi : 0) +
                    ", this adapter " + std::to_string(ADAS_FIP_MODULE_ABI) +
                    ": build the FMU and the tool from the same release");
    tool_name_ = module_->tool_name ? module_->tool_name : "?";
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::string why;
    int busy = 0;
    session_ = module_->open(static_cast<int>(argv.size()), argv.data(), append_to, &why, &busy);
    if (!session_) {
        if (busy) throw in_process_busy(why);
        throw error(why + " (in-process tool library " + library.string() + ")");
    }
}

in_process_link::~in_process_link() { close(); }

void in_process_link::close()
{
    if (!session_) return;
    module_->close(session_);
    session_ = nullptr;
}

void in_process_link::send_frame(std::string_view payload)
{
    scratch_.clear();
    append_frame(scratch_, payload);
    send_encoded(scratch_);
}

void in_process_link::send_encoded(std::string_view frames)
{
    if (!session_) throw connection_closed("the in-process tool '" + tool_name_ + "' has been closed");
    if (read_pos_ == inbound_.size()) {
        inbound_.clear();
        read_pos_ = 0;
    }
    const std::size_t before = inbound_.size();
    const int r = module_->exchange(session_, frames.data(), frames.size(), append_to, &inbound_);
    if (r < 0) {
        const std::string why = inbound_.substr(before);
        inbound_.resize(before);
        close();
        throw frame_error("the in-process tool '" + tool_name_ + "' could not read the adapter's frames: " + why);
    }
}

void in_process_link::receive_frame(std::string& payload, std::chrono::milliseconds)
{
    if (!poll_frame(payload))
        throw connection_closed("the in-process tool '" + tool_name_ + "' has no answer for the adapter" +
                                (session_ ? "" : " (it has been closed)"));
}

bool in_process_link::poll_frame(std::string& payload)
{
    if (read_pos_ == inbound_.size()) return false;
    const std::string_view rest(inbound_.data() + read_pos_, inbound_.size() - read_pos_);
    read_pos_ += decoder_.feed(rest);
    if (!decoder_.has_frame())
        throw frame_error("the in-process tool '" + tool_name_ + "' answered with an incomplete frame");
    decoder_.take(payload);
    return true;
}

} // namespace adas::fip::adapter
