#pragma once
/// The drive log: every output of the driver at every step, so that a drive replays bit for bit
/// (docs/driver.md "Drive log"). Text: a `#` header block, then one row per step:
///     # adas-drive-log 1
///     # step_ns 10000000
///     # scenario city_driver
///     # seed 42
///     # fmu driver 0.1.0 {guid}
///     # columns time_ns throttle brake steer_driver lka_mode lane_select gear_cmd
///     0 0 0 0 1 0 0
///     10000000 0.33333333333333331 0 -0.0012345678901234567 1 0 1
/// Reals are written with 17 significant digits, which read back to the same double; time is integer ns.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::driver {

/// The format version this code writes and reads.
inline constexpr int drive_log_version = 1;

/// The driver outputs at one step.
struct drive_sample {
    sim_time time{};
    double throttle = 0.0;
    double brake = 0.0;
    double steer_driver = 0.0;
    int lka_mode = 0;
    int lane_select = 0;
    int gear_cmd = 0;
    bool operator==(const drive_sample&) const = default;
};

/// The header block of a drive log.
struct drive_log_header {
    int version = drive_log_version;
    sim_duration step{};       ///< the driver's communication step
    std::string scenario;      ///< the scenario (system) that was recorded
    std::uint64_t seed = 0;    ///< the driver's seed
    std::string fmu_version;   ///< "driver <version> <guid>" of the recording FMU
};

/// A whole drive log, read and checked.
struct drive_log {
    drive_log_header header;
    std::vector<drive_sample> rows;
    std::string file;               ///< for messages
    int first_row_line = 0;         ///< line of rows[0] in the file (row k is on line first_row_line + k)
};

/// Parses drive log text; `file` names it in messages. Every problem is an adas::error naming the file, line and
/// row: another format version, a missing header field, a row with too few or too many values, a value that is
/// not a number, a last row without its newline (a truncated file), times that do not advance by the step.
drive_log parse_drive_log(const std::string& text, const std::string& file);

/// Reads and parses a drive log file. Throws adas::error.
drive_log load_drive_log(const std::filesystem::path& file);

/// Writes a drive log as the drive goes: the header at open, then one row per call, flushed at every row so that
/// a crash loses nothing already stepped.
class drive_log_writer {
public:
    /// Creates (truncates) `file` and writes the header. Throws adas::error if it cannot.
    drive_log_writer(const std::filesystem::path& file, const drive_log_header& header);
    ~drive_log_writer();
    drive_log_writer(const drive_log_writer&) = delete;
    drive_log_writer& operator=(const drive_log_writer&) = delete;
    /// Appends one row. Throws adas::error on a write error (disk full).
    void write(const drive_sample& s);

private:
    std::FILE* f_ = nullptr;
    std::string path_;
};

/// One row as the log writes it (without the newline).
std::string format_drive_row(const drive_sample& s);

} // namespace adas::driver
