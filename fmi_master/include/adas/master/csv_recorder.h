#pragma once
/// CSV recorder: time first, then one column per probe ("component.variable"), one row per base step
/// (or every `decimation` base steps). Flushed at least every `flush_interval` of wall time, and at the end,
/// so a crash loses at most that much. When a write fails (disk full, file size limit) the file is cut back to its
/// last complete row and the run stops with the error: the CSV never ends in half a row.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "adas/master/observer.h"

namespace adas::master {

/// Writes results.csv; see the file comment.
class csv_recorder : public observer {
public:
    /// Creates (truncates) `file`; throws adas::error when it cannot be written.
    explicit csv_recorder(const std::filesystem::path& file, unsigned decimation = 1,
                          std::chrono::milliseconds flush_interval = std::chrono::milliseconds{1000});
    ~csv_recorder() override;
    /// Writes the header and the initial row.
    void started(const execution& ex) override;
    /// Writes a row every `decimation` base steps.
    void stepped(const execution& ex) override;
    /// Flushes; a failure here fails the run (a full disk at the very end is an error, not "ok").
    void ending(const execution& ex) override;
    /// Flushes and closes (after a failed run too; a write error then only cuts the file back).
    void finished(const execution& ex, const std::string& error) override;
    /// Rows written so far (the header not counted).
    std::uint64_t rows() const { return rows_; }

private:
    void write_row(const execution& ex);
    void append(const std::string& text);
    void flush();
    /// Closes the file and truncates it to its last complete row on disk.
    void cut_to_complete_rows();
    [[noreturn]] void fail(int err);
    std::filesystem::path file_;
    std::FILE* out_ = nullptr;
    unsigned decimation_;
    std::chrono::milliseconds flush_interval_;
    std::chrono::steady_clock::time_point last_flush_;
    std::string line_;
    std::uint64_t rows_ = 0;
    std::uint64_t written_ = 0;           ///< bytes handed to stdio
    std::uint64_t durable_ = 0;           ///< bytes on disk at the last successful flush
    std::vector<std::uint64_t> row_ends_; ///< ends of the rows written since then (offsets into the file)
};

} // namespace adas::master
