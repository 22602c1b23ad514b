// The platform file: defaults, paths relative to the file, sizes, and errors with file:line and JSON path.
#include <gtest/gtest.h>

#include <fstream>

#include "adas/core/error.h"
#include "adas/vp/platform_config.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {
std::string error_of(const std::string& json)
{
    try {
        parse_platform_config(json, "/cfg/platform.json");
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST(PlatformConfig, ParsesAFullFile)
{
    const auto c = parse_platform_config(R"({
  "description": "two ECUs",
  "quantum": "500us",
  "strategy": "single-thread",
  "threads": 2,
  "spin_us": 10,
  "stop_time": 2,
  "vecus": [
    {"name": "lka", "firmware": "fw/lka.elf", "clock_hz": 200000000, "ram_size": "32MiB",
     "uart": {"file": "lka.log", "console": true, "prefix": "[lka] "}, "trace_file": "lka.trace.csv",
     "trace_names": "../build/lka-names.json",
     "gdb_port": 1234, "gdb_wait": false, "on_fault": "guest", "vfp_at_reset": false, "timclk_hz": 2000000,
     "rom": {"base": "0x08000000", "size": "64KiB"}, "translation_buffer": "48MiB"},
    {"firmware": "/abs/atc.elf", "uart": "atc.log"}
  ]
})",
                                         "/cfg/platform.json");
    EXPECT_EQ(c.quantum, sim_duration(500us));
    EXPECT_EQ(c.strategy, "single-thread");
    EXPECT_EQ(c.threads, 2u);
    EXPECT_EQ(c.spin, std::chrono::microseconds(10));
    EXPECT_EQ(c.stop_time, sim_duration(2s));
    ASSERT_EQ(c.vecus.size(), 2u);
    const auto& a = c.vecus[0];
    EXPECT_EQ(a.name, "lka");
    EXPECT_EQ(a.firmware, "/cfg/fw/lka.elf");
    EXPECT_EQ(a.cpu.clock_hz, 200'000'000u);
    EXPECT_EQ(a.ram_size, 32u << 20);
    EXPECT_EQ(a.uart.file, "/cfg/lka.log");
    EXPECT_TRUE(a.uart.console);
    EXPECT_EQ(a.uart.console_prefix, "[lka] ");
    EXPECT_EQ(a.trace_file, "/cfg/lka.trace.csv");
    EXPECT_EQ(a.trace_names, "/build/lka-names.json");
    EXPECT_EQ(a.gdb_port, 1234);
    EXPECT_FALSE(a.gdb_wait);
    EXPECT_EQ(a.cpu.on_fault, fault_policy::guest);
    EXPECT_FALSE(a.cpu.vfp_at_reset);
    EXPECT_EQ(a.timclk_hz, 2'000'000u);
    ASSERT_TRUE(a.rom);
    EXPECT_EQ(a.rom->base, 0x0800'0000u);
    EXPECT_EQ(a.rom->size, 64u << 10);
    EXPECT_EQ(a.cpu.translation_buffer, 48u << 20);
    const auto& b = c.vecus[1];
    EXPECT_EQ(b.name, "ecu1") << "default name: ecu<index>";
    EXPECT_EQ(b.firmware, "/abs/atc.elf");
    EXPECT_EQ(b.uart.file, "/cfg/atc.log");
    EXPECT_FALSE(b.uart.console);
    EXPECT_EQ(b.cpu.clock_hz, 100'000'000u);
    EXPECT_EQ(b.ram_size, 16u << 20);
    EXPECT_EQ(b.cpu.translation_buffer, 0u) << "0: sized to the firmware when it is loaded";
}

TEST(PlatformConfig, DefaultsOfAMinimalFile)
{
    const auto c = parse_platform_config(R"({"vecus": [{"firmware": "a.elf"}]})", "/x/p.json");
    EXPECT_EQ(c.quantum, sim_duration(1ms));
    EXPECT_EQ(c.strategy, "per-vecu-threads");
    EXPECT_EQ(c.threads, 0u);
    EXPECT_FALSE(c.stop_time);
    EXPECT_EQ(c.vecus[0].name, "ecu0");
    EXPECT_EQ(c.vecus[0].gdb_port, 0);
    EXPECT_EQ(c.vecus[0].cpu.on_fault, fault_policy::stop);
    EXPECT_EQ(parse_platform_config(R"({"strategy": "adaptive", "vecus": [{"firmware": "a.elf"}]})", "/x/p.json").strategy,
              "adaptive");
}

TEST(PlatformConfig, ErrorsNameFileLineAndPath)
{
    EXPECT_EQ(error_of("{\n  \"vecus\": [\n    {\"firmware\": \"a.elf\",\n     \"clock_hz\": 0}\n  ]\n}"),
              "/cfg/platform.json:4: vecus[0].clock_hz: 0 is out of range (1 … 1000000000)");
    EXPECT_EQ(error_of("{\n  \"vecus\": [{\"firmware\": \"a.elf\", \"clok_hz\": 5}]\n}").rfind(
                  "/cfg/platform.json:2: vecus[0].clok_hz: unknown key (allowed here: calibration, can_bus, clock_hz, firmware", 0),
              0u);
    EXPECT_EQ(error_of("{\"quantum\": \"1 fortnight\", \"vecus\": [{\"firmware\": \"a.elf\"}]}").substr(0, 55),
              "/cfg/platform.json:1: quantum: invalid duration '1 fort");
    EXPECT_NE(error_of("{\n\"vecus\": [\n{\"firmware\": \"a.elf\",}\n]}").find("/cfg/platform.json:3: not valid JSON"), std::string::npos)
        << error_of("{\n\"vecus\": [\n{\"firmware\": \"a.elf\",}\n]}");
    EXPECT_NE(error_of(R"({"vecus": []})").find("expected \"vecus\": a non-empty array"), std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"name": "x"}]})").find("vecus[0]: missing \"firmware\""), std::string::npos);
    EXPECT_NE(error_of(R"({"strategy": "magic", "vecus": [{"firmware": "a"}]})").find("unknown strategy 'magic'"), std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "on_fault": "ignore"}]})").find("'ignore' is not a fault policy"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "ram_size": "5000"}]})").find("multiple of 4 KiB"), std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "ram_size": "lots"}]})").find("invalid size 'lots'"), std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "translation_buffer": "64KiB"}]})")
                  .find("vecus[0].translation_buffer: must be between 1 MiB and 2 GiB"),
              std::string::npos)
        << error_of(R"({"vecus": [{"firmware": "a", "translation_buffer": "64KiB"}]})");
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a"}, {"firmware": "b", "name": "ecu0"}]})").find("vECU name 'ecu0' is used twice"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "gdb_port": 5}, {"firmware": "b", "gdb_port": 5}]})").find("port 5 is used twice"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "name": "ecu 0"}]})").find("not a valid vECU name"), std::string::npos);
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "trace_names": "n.json"}]})")
                  .find("vecus[0].trace_names: names a trace's tasks and ISRs, but the vECU has no \"trace_file\""),
              std::string::npos);
}

TEST(PlatformConfig, TraceNamesGoBesideTheTrace)
{
    EXPECT_EQ(trace_names_beside("/out/scd_ecu1.trace.csv"), "/out/scd_ecu1.names.json");
    EXPECT_EQ(trace_names_beside("/out/lka.csv"), "/out/lka.names.json");
    EXPECT_EQ(trace_names_beside("trace"), "trace.names.json");
}

TEST(PlatformConfig, AnOverlappingRomNamesTheFileLineAndWhatItCovers)
{
    // Found by the bus only once the vECU was built, without the file; now at load, with the line of "rom".
    EXPECT_EQ(error_of("{\n  \"vecus\": [\n    {\"firmware\": \"a.elf\",\n     \"rom\": {\"base\": \"0x00800000\", \"size\": \"64KiB\"}}\n  ]\n}"),
              "/cfg/platform.json:4: vecus[0].rom: the ROM [0x00800000, 0x00810000) overlaps the RAM [0x00000000, 0x01000000) "
              "(ram_size): put it above the RAM or make the RAM smaller");
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "rom": {"base": "0x101E0000", "size": "0x4000"}}]})")
                  .find("vecus[0].rom: the ROM [0x101e0000, 0x101e4000) overlaps the timer01 registers [0x101e2000, 0x101e3000)"),
              std::string::npos)
        << error_of(R"({"vecus": [{"firmware": "a", "rom": {"base": "0x101E0000", "size": "0x4000"}}]})");
    EXPECT_NE(error_of(R"({"vecus": [{"firmware": "a", "rom": {"base": "0xFFFF0000", "size": "128KiB"}}]})")
                  .find("beyond the 32-bit address space"),
              std::string::npos);
    // A smaller RAM frees the room.
    EXPECT_EQ(error_of(R"({"vecus": [{"firmware": "a", "ram_size": "8MiB", "rom": {"base": "0x00800000", "size": "64KiB"}}]})"), "");
}

TEST(PlatformConfig, SizesAndFiles)
{
    EXPECT_EQ(parse_size("4096"), 4096u);
    EXPECT_EQ(parse_size("0x1000"), 4096u);
    EXPECT_EQ(parse_size("64KiB"), 65536u);
    EXPECT_EQ(parse_size("16 MiB"), 16u << 20);
    EXPECT_EQ(parse_size("1GiB"), 1u << 30);
    EXPECT_THROW(parse_size("-1"), adas::error);
    EXPECT_THROW(parse_size("12 apples"), adas::error);
    EXPECT_THROW(load_platform_config("/nonexistent/p.json"), adas::error);
    test::temp_dir dir;
    std::ofstream(dir / "p.json") << R"({"vecus": [{"firmware": "fw.elf"}]})";
    EXPECT_EQ(load_platform_config(dir / "p.json").vecus[0].firmware, dir / "fw.elf");
    const auto single = single_vecu_platform("x.elf");
    ASSERT_EQ(single.vecus.size(), 1u);
    EXPECT_EQ(single.vecus[0].firmware, "x.elf");
}

// Found by fuzz_platform_json (docs/fuzzing.md): a number beyond double's range made nlohmann::json throw its
// out_of_range, which escaped the parser instead of an adas::error.
TEST(PlatformConfig, ANumberTooLargeForADoubleIsAnErrorWithItsLine)
{
    EXPECT_EQ(error_of("{\n  \"vecus\": [\n    1e400\n  ]\n}"),
              "/cfg/platform.json:3: not valid JSON: [json.exception.out_of_range.406] number overflow parsing '1e400' "
              "(numbers must fit a double)");
}

TEST(PlatformConfig, CanBuses)
{
    // Default: one bus can0 at 500 kbit/s without a trace; vECUs on the first bus.
    const auto d = parse_platform_config(R"({"vecus": [{"firmware": "a.elf"}]})", "/x/p.json");
    ASSERT_EQ(d.can.size(), 1u);
    EXPECT_EQ(d.can[0].name, "can0");
    EXPECT_EQ(d.can[0].bitrate, 500'000u);
    EXPECT_TRUE(d.can[0].trace.empty());
    EXPECT_TRUE(d.vecus[0].can_bus_name.empty());

    const auto c = parse_platform_config(R"({
  "can": [{"name": "body", "bitrate": 125000, "trace": "logs/body.log"}, {"name": "chassis"}],
  "vecus": [{"firmware": "a.elf"}, {"firmware": "b.elf", "can_bus": "chassis"}]
})", "/x/p.json");
    ASSERT_EQ(c.can.size(), 2u);
    EXPECT_EQ(c.can[0].name, "body");
    EXPECT_EQ(c.can[0].bitrate, 125'000u);
    EXPECT_EQ(c.can[0].trace, "/x/logs/body.log");
    EXPECT_EQ(c.can[1].bitrate, 500'000u);
    EXPECT_EQ(c.vecus[1].can_bus_name, "chassis");
    EXPECT_TRUE(parse_platform_config(R"({"can": [], "vecus": [{"firmware": "a"}]})", "/x/p.json").can.empty());

    EXPECT_EQ(error_of("{\n  \"can\": [{\"name\": \"can0\"}],\n  \"vecus\": [{\"firmware\": \"a\",\n    \"can_bus\": \"can1\"}]\n}"),
              "/cfg/platform.json:4: vecus[0].can_bus: no CAN bus named 'can1' (declared under \"can\": can0)");
    EXPECT_EQ(error_of("{\"can\": [{\"bitrate\": 2000000}], \"vecus\": [{\"firmware\": \"a\"}]}"),
              "/cfg/platform.json:1: can[0].bitrate: 2000000 is out of range (1 … 1000000)");
    EXPECT_NE(error_of(R"({"can": [{"name": "a"}, {"name": "a"}], "vecus": [{"firmware": "a"}]})").find("can[1].name: CAN bus name 'a' is used twice"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"can": {"name": "a"}, "vecus": [{"firmware": "a"}]})").find("can: expected an array of CAN buses"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"can": [{"nme": "a"}], "vecus": [{"firmware": "a"}]})").find("can[0].nme: unknown key (allowed here: bitrate, name, trace)"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"can": [{"name": "a b"}], "vecus": [{"firmware": "a"}]})").find("not a valid CAN bus name"), std::string::npos);
}
