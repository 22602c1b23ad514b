#pragma once
/// What an adapter instance talks FIP to: a socket connection to a tool process (or a tool on another host), or a
/// tool library loaded into this process (in_process.h). The instance sends batches of frames and reads answer
/// frames the same way over both; only a socket can be watched by the step collector (fd() ≥ 0), so steps of an
/// in-process tool are always synchronous. docs/fip.md, "In-process tools".
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "adas/core/error.h"
#include "adas/fip/frame.h"
#include "adas/fip/in_process.h"
#include "adas/fip/transport.h"

namespace adas::fip::adapter {

class tool_link {
public:
    virtual ~tool_link() = default;
    /// Sends one payload as a frame.
    virtual void send_frame(std::string_view payload) = 0;
    /// Sends frames already encoded with append_frame.
    virtual void send_encoded(std::string_view frames) = 0;
    /// The next answer frame within `timeout`; throws timeout_error, connection_closed, frame_error.
    virtual void receive_frame(std::string& payload, std::chrono::milliseconds timeout) = 0;
    /// The next answer frame if one is there now.
    virtual bool poll_frame(std::string& payload) = 0;
    virtual bool is_open() const = 0;
    /// The peer reads EOF (a tool process then exits).
    virtual void shutdown_send() = 0;
    virtual void close() = 0;
    /// The socket, for the step collector's epoll; -1 when there is none (in-process).
    virtual int fd() const = 0;
};

/// A socket connection (Unix or TCP).
class socket_link final : public tool_link {
public:
    explicit socket_link(connection c) : conn_(std::move(c)) {}
    void send_frame(std::string_view payload) override { conn_.send_frame(payload); }
    void send_encoded(std::string_view frames) override { conn_.send_encoded(frames); }
    void receive_frame(std::string& payload, std::chrono::milliseconds timeout) override
    {
        conn_.receive_frame(payload, timeout);
    }
    bool poll_frame(std::string& payload) override { return conn_.poll_frame(payload); }
    bool is_open() const override { return conn_.is_open(); }
    void shutdown_send() override { conn_.shutdown_send(); }
    void close() override { conn_.close(); }
    int fd() const override { return conn_.fd(); }

private:
    connection conn_;
};

/// The tool library allows no more instances in this process (libsumo and SystemC hold one simulation per
/// process): the adapter starts the tool as a process instead.
class in_process_busy : public adas::error {
public:
    using adas::error::error;
};

/// A tool library loaded into this process. Every frame sent is answered before send_encoded() returns; the
/// answers wait in a buffer for receive_frame(). The library stays loaded until the process exits (libraries such
/// as libsumo and SystemC do not survive being unloaded).
class in_process_link final : public tool_link {
public:
    /// Loads `library` and opens a tool with `args`. Throws in_process_busy, or adas::error naming the library.
    in_process_link(const std::filesystem::path& library, const std::vector<std::string>& args);
    ~in_process_link() override;

    void send_frame(std::string_view payload) override;
    void send_encoded(std::string_view frames) override;
    void receive_frame(std::string& payload, std::chrono::milliseconds timeout) override;
    bool poll_frame(std::string& payload) override;
    bool is_open() const override { return session_ != nullptr; }
    void shutdown_send() override { close(); }
    void close() override;
    int fd() const override { return -1; }

    const std::string& tool_name() const noexcept { return tool_name_; }

private:
    const adas_fip_module* module_ = nullptr;
    void* session_ = nullptr;
    std::string tool_name_;
    std::filesystem::path library_;
    std::string inbound_;        ///< answers not read yet
    std::size_t read_pos_ = 0;   ///< where the next one starts in inbound_
    std::string scratch_;
    frame_decoder decoder_;
};

} // namespace adas::fip::adapter
