#pragma once
/// CSV recorder: time first, then one column per probe ("component.variable"), one row per base step
/// (or every `decimation` base steps). Flushed at least every `flush_interval` of wall time, and at the end,
/// so a crash loses at most that much.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "adas/master/observer.h"

namespace adas::master {

class csv_recorder : public observer {
public:
    explicit csv_recorder(const std::filesystem::path& file, unsigned decimation = 1,
                          std::chrono::milliseconds flush_interval = std::chrono::milliseconds{1000});
    ~csv_recorder() override;
    void started(const execution& ex) override;
    void stepped(const execution& ex) override;
    void finished(const execution& ex, const std::string& error) override;
    std::uint64_t rows() const { return rows_; }

private:
    void write_row(const execution& ex);
    std::filesystem::path file_;
    std::FILE* out_ = nullptr;
    unsigned decimation_;
    std::chrono::milliseconds flush_interval_;
    std::chrono::steady_clock::time_point last_flush_;
    std::string line_;
    std::uint64_t rows_ = 0;
};

} // namespace adas::master
