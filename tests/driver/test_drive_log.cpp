// The drive log: values round-trip bit for bit, and every kind of damage is an error naming file, line and row.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "adas/core/error.h"
#include "adas/driver/drive_log.h"
#include "support/temp_dir.h"

using namespace adas::driver;

namespace {

const std::string header = "# adas-drive-log 1\n# step_ns 10000000\n# scenario city\n# seed 7\n# fmu driver 0.1.0 {x}\n"
                           "# columns time_ns throttle brake steer_driver lka_mode lane_select gear_cmd\n";

std::string error_of(const std::string& text)
{
    try {
        parse_drive_log(text, "d.log");
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

} // namespace

TEST(DriveLog, WrittenValuesReadBackBitForBit)
{
    adas::test_support::temp_dir dir;
    drive_log_header h;
    h.step = std::chrono::milliseconds(10);
    h.scenario = "city driver";
    h.seed = 123456789012ULL;
    h.fmu_version = "driver 0.1.0 {guid}";
    const double awkward[] = {0.1, 1.0 / 3.0, -0.0, 5e-324, std::numeric_limits<double>::max(), -2.2250738585072014e-308,
                              0.30000000000000004, 1e-17};
    std::vector<drive_sample> rows;
    {
        drive_log_writer w(dir / "d.log", h);
        for (int k = 0; k < 8; ++k) {
            drive_sample s;
            s.time = adas::sim_time{h.step * k};
            s.throttle = awkward[k];
            s.brake = awkward[(k + 3) % 8];
            s.steer_driver = awkward[(k + 5) % 8];
            s.lka_mode = k % 3;
            s.lane_select = k % 2;
            s.gear_cmd = k - 1;
            rows.push_back(s);
            w.write(s);
        }
    }
    const drive_log log = load_drive_log(dir / "d.log");
    EXPECT_EQ(log.header.version, 1);
    EXPECT_EQ(log.header.step, h.step);
    EXPECT_EQ(log.header.scenario, "city driver");
    EXPECT_EQ(log.header.seed, h.seed);
    EXPECT_EQ(log.header.fmu_version, h.fmu_version);
    EXPECT_EQ(log.first_row_line, 7);
    ASSERT_EQ(log.rows.size(), rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
        EXPECT_EQ(log.rows[k].time, rows[k].time);
        EXPECT_TRUE(same_bits(log.rows[k].throttle, rows[k].throttle)) << k;
        EXPECT_TRUE(same_bits(log.rows[k].brake, rows[k].brake)) << k;
        EXPECT_TRUE(same_bits(log.rows[k].steer_driver, rows[k].steer_driver)) << k;
        EXPECT_EQ(log.rows[k].lka_mode, rows[k].lka_mode);
        EXPECT_EQ(log.rows[k].lane_select, rows[k].lane_select);
        EXPECT_EQ(log.rows[k].gear_cmd, rows[k].gear_cmd);
    }
}

TEST(DriveLog, TruncatedLastRowIsAnErrorNamingTheRow)
{
    const std::string e = error_of(header + "0 0 0 0 1 0 0\n10000000 0.5 0 0.01 1 0 1\n20000000 0.5 0 0.0");
    EXPECT_NE(e.find("d.log:9: row 2: the last row has no newline: the log is truncated"), std::string::npos) << e;
    // cut after a value but with its newline: the row is short
    const std::string f = error_of(header + "0 0 0 0 1 0 0\n10000000 0.5 0\n");
    EXPECT_NE(f.find("d.log:8: row 1: 3 values, expected 7"), std::string::npos) << f;
}

TEST(DriveLog, CorruptValuesAreErrorsNamingRowAndColumn)
{
    std::string e = error_of(header + "0 0 0 0 1 0 0\n10000000 0.5x 0 0 1 0 1\n");
    EXPECT_NE(e.find("d.log:8: row 1: throttle '0.5x' is not a finite number"), std::string::npos) << e;
    e = error_of(header + "0 0 0 nan 1 0 0\n");
    EXPECT_NE(e.find("row 0: steer_driver 'nan' is not a finite number"), std::string::npos) << e;
    e = error_of(header + "0 0 0 0 1 0 0\n10000000 0 0 0 one 0 1\n");
    EXPECT_NE(e.find("row 1: lka_mode 'one' is not a small integer"), std::string::npos) << e;
    e = error_of(header + "0 0 0 0 1 0 0\n1e7 0 0 0 1 0 1\n");
    EXPECT_NE(e.find("row 1: time_ns '1e7' is not an integer"), std::string::npos) << e;
    e = error_of(header + "0 0 0 0 1 0 0 9\n");
    EXPECT_NE(e.find("row 0: 8 values, expected 7"), std::string::npos) << e;
    e = error_of(header + "0 0 0 0 1 0 0\n\n10000000 0 0 0 1 0 1\n");
    EXPECT_NE(e.find("d.log:8: row 1: empty line"), std::string::npos) << e;
}

TEST(DriveLog, RowTimesMustAdvanceByTheStep)
{
    const std::string e = error_of(header + "0 0 0 0 1 0 0\n10000000 0 0 0 1 0 1\n30000000 0 0 0 1 0 1\n");
    EXPECT_NE(e.find("d.log:9: row 2: time 30000000 ns does not follow the previous row's 10000000 ns by step_ns 10000000"),
              std::string::npos)
        << e;
}

TEST(DriveLog, HeaderProblems)
{
    std::string e = error_of("# adas-drive-log 2\n" + header.substr(header.find('\n') + 1) + "0 0 0 0 1 0 0\n");
    EXPECT_NE(e.find("d.log:1: drive log format version 2 is not supported (this driver reads version 1"), std::string::npos) << e;
    e = error_of("time,throttle\n0,0\n");
    EXPECT_NE(e.find("d.log:1: not a drive log"), std::string::npos) << e;
    e = error_of("# adas-drive-log 1\n# columns time_ns throttle brake steer_driver lka_mode lane_select gear_cmd\n0 0 0 0 1 0 0\n");
    EXPECT_NE(e.find("d.log:3: the header has no step_ns line"), std::string::npos) << e;
    e = error_of("# adas-drive-log 1\n# step_ns -5\n");
    EXPECT_NE(e.find("d.log:2: step_ns must be a positive integer"), std::string::npos) << e;
    e = error_of("# adas-drive-log 1\n# step_ns 10\n# columns time_ns throttle\n");
    EXPECT_NE(e.find("d.log:3: columns 'time_ns throttle' are not those of version 1"), std::string::npos) << e;
    e = error_of(header);
    EXPECT_NE(e.find("d.log: the drive log has no rows"), std::string::npos) << e;
    e = error_of("");
    EXPECT_NE(e.find("not a drive log"), std::string::npos) << e;
    e = error_of(header + "0 0 0 0 1 0 0\n# step_ns 5\n");
    EXPECT_NE(e.find("d.log:8: header line after the first row"), std::string::npos) << e;
}

TEST(DriveLog, UnreadableFiles)
{
    adas::test_support::temp_dir dir;
    try {
        load_drive_log(dir / "none.log");
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot read drive log"), std::string::npos);
    }
    try {
        drive_log_writer w(dir / "no" / "such" / "dir.log", {});
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot create drive log"), std::string::npos);
    }
}
