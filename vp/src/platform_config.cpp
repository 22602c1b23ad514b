#include "adas/vp/platform_config.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/core/line_index.h"
#include "adas/vp/calibration.h"
#include "adas/vp/elf_loader.h"
#include "adas/vp/memory_map.h"
#include "adas/vp/sync_strategy.h"

namespace adas::vp {

namespace {

using json = nlohmann::json;

/// The byte offset where each value of a (valid) JSON text starts, by JSON pointer ("/vecus/0/name").
/// nlohmann::json keeps no positions, and a message should name the line.
class json_positions {
public:
    explicit json_positions(const std::string& text) : t_(text) { value(""); }
    std::ptrdiff_t offset_of(const std::string& pointer) const
    {
        auto it = pos_.find(pointer);
        return it == pos_.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
    }

private:
    void ws()
    {
        while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
    }
    std::string string()
    {
        std::string s;
        ++i_; // "
        while (i_ < t_.size() && t_[i_] != '"') {
            if (t_[i_] == '\\' && i_ + 1 < t_.size()) ++i_;
            s.push_back(t_[i_++]);
        }
        ++i_;
        return s;
    }
    void value(const std::string& ptr)
    {
        ws();
        pos_[ptr] = i_;
        if (i_ >= t_.size()) return;
        const char c = t_[i_];
        if (c == '{') {
            ++i_;
            for (;;) {
                ws();
                if (i_ >= t_.size() || t_[i_] == '}') break;
                if (t_[i_] == ',') {
                    ++i_;
                    continue;
                }
                const std::string key = string();
                ws();
                ++i_; // :
                value(ptr + "/" + key);
            }
            ++i_;
        } else if (c == '[') {
            ++i_;
            for (int n = 0;; ++n) {
                ws();
                if (i_ >= t_.size() || t_[i_] == ']') break;
                if (t_[i_] == ',') {
                    ++i_;
                    --n;
                    continue;
                }
                value(ptr + "/" + std::to_string(n));
            }
            ++i_;
        } else if (c == '"') {
            string();
        } else {
            while (i_ < t_.size() && !std::strchr(",}] \t\r\n", t_[i_])) ++i_;
        }
    }
    const std::string& t_;
    std::size_t i_ = 0;
    std::map<std::string, std::size_t> pos_;
};

/// Reads typed values and reports "file:line: path: problem".
class reader {
public:
    reader(const std::string& text, std::filesystem::path source) : source_(std::move(source)), pos_(text), lines_(text) {}

    [[noreturn]] void fail(const std::string& ptr, const std::string& what) const
    {
        const std::string shown = ptr.empty() ? "(top level)" : path_of(ptr);
        throw error(at_location(source_.string(), lines_.line_of(pos_.offset_of(ptr)), shown + ": " + what));
    }
    static std::string path_of(const std::string& ptr)
    {
        // "/vecus/0/clock_hz" → "vecus[0].clock_hz"
        std::string out;
        std::stringstream ss(ptr.substr(1));
        std::string part;
        while (std::getline(ss, part, '/')) {
            if (!part.empty() && std::all_of(part.begin(), part.end(), ::isdigit)) out += "[" + part + "]";
            else out += (out.empty() ? "" : ".") + part;
        }
        return out;
    }
    void only_keys(const json& obj, const std::string& ptr, const std::set<std::string>& allowed) const
    {
        for (auto it = obj.begin(); it != obj.end(); ++it)
            if (!allowed.count(it.key())) {
                std::string list;
                for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
                fail(ptr + "/" + it.key(), "unknown key (allowed here: " + list + ")");
            }
    }
    std::uint64_t unsigned_value(const json& v, const std::string& ptr, std::uint64_t lo, std::uint64_t hi) const
    {
        if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
            fail(ptr, "expected a non-negative integer, got " + v.dump());
        const auto x = v.get<std::uint64_t>();
        if (x < lo || x > hi) fail(ptr, std::to_string(x) + " is out of range (" + std::to_string(lo) + " … " + std::to_string(hi) + ")");
        return x;
    }
    sim_duration duration(const json& v, const std::string& ptr) const
    {
        try {
            if (v.is_number()) return from_seconds(v.get<double>());
            if (v.is_string()) return parse_duration(v.get<std::string>());
        } catch (const error& e) {
            fail(ptr, e.what());
        }
        fail(ptr, "expected a duration such as \"1ms\" or a number of seconds, got " + v.dump());
    }
    std::uint64_t size(const json& v, const std::string& ptr) const
    {
        try {
            if (v.is_number_unsigned()) return v.get<std::uint64_t>();
            if (v.is_string()) return parse_size(v.get<std::string>());
        } catch (const error& e) {
            fail(ptr, e.what());
        }
        fail(ptr, "expected a size such as \"16MiB\", \"0x10000\" or a number of bytes, got " + v.dump());
    }
    std::string string(const json& v, const std::string& ptr) const
    {
        if (!v.is_string()) fail(ptr, "expected a string, got " + v.dump());
        return v.get<std::string>();
    }
    bool boolean(const json& v, const std::string& ptr) const
    {
        if (!v.is_boolean()) fail(ptr, "expected true or false, got " + v.dump());
        return v.get<bool>();
    }
    std::filesystem::path path(const json& v, const std::string& ptr) const
    {
        std::filesystem::path p = string(v, ptr);
        if (p.empty()) fail(ptr, "empty path");
        return p.is_absolute() ? p : (source_.parent_path() / p).lexically_normal();
    }

private:
    std::filesystem::path source_;
    json_positions pos_;
    line_index lines_;
};

vecu_config parse_vecu(const reader& r, const json& j, const std::string& ptr, unsigned index)
{
    if (!j.is_object()) r.fail(ptr, "expected an object describing a vECU");
    r.only_keys(j, ptr,
                {"name", "firmware", "clock_hz", "ram_size", "rom", "timclk_hz", "uart", "trace_file", "trace_names",
                 "gdb_port", "gdb_wait", "on_fault", "vfp_at_reset", "can_bus", "translation_buffer", "calibration"});
    vecu_config v;
    v.name = j.contains("name") ? r.string(j["name"], ptr + "/name") : "ecu" + std::to_string(index);
    if (v.name.empty() || !std::all_of(v.name.begin(), v.name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }))
        r.fail(ptr + "/name", "'" + v.name + "' is not a valid vECU name (letters, digits, underscore)");
    if (!j.contains("firmware")) r.fail(ptr, "missing \"firmware\" (the ELF file to run)");
    v.firmware = r.path(j["firmware"], ptr + "/firmware");
    if (j.contains("clock_hz")) v.cpu.clock_hz = r.unsigned_value(j["clock_hz"], ptr + "/clock_hz", 1, 1'000'000'000);
    if (j.contains("timclk_hz")) v.timclk_hz = r.unsigned_value(j["timclk_hz"], ptr + "/timclk_hz", 1, 1'000'000'000);
    if (j.contains("ram_size")) {
        v.ram_size = r.size(j["ram_size"], ptr + "/ram_size");
        if (v.ram_size == 0 || v.ram_size % 4096 || v.ram_size > (256u << 20))
            r.fail(ptr + "/ram_size", "must be a multiple of 4 KiB between 4 KiB and 256 MiB");
    }
    if (j.contains("calibration")) {
        const auto& cal = j["calibration"];
        if (!cal.is_object()) r.fail(ptr + "/calibration", "expected an object of parameter names and numbers, e.g. {\"lka_distance_gain\": 1.5}");
        for (const auto& [name, value] : cal.items()) {
            if (!value.is_number()) r.fail(ptr + "/calibration/" + name, "expected a number, got " + value.dump());
            v.calibration[name] = value.get<double>();
        }
    }
    if (j.contains("translation_buffer")) {
        v.cpu.translation_buffer = r.size(j["translation_buffer"], ptr + "/translation_buffer");
        if (v.cpu.translation_buffer < (1u << 20) || v.cpu.translation_buffer > (std::uint64_t{2} << 30))
            r.fail(ptr + "/translation_buffer", "must be between 1 MiB and 2 GiB (libunicorn's translation buffer)");
    }
    if (j.contains("rom")) {
        const auto& rom = j["rom"];
        const std::string rp = ptr + "/rom";
        if (!rom.is_object() || !rom.contains("base") || !rom.contains("size")) r.fail(rp, "expected {\"base\": …, \"size\": …}");
        r.only_keys(rom, rp, {"base", "size"});
        rom_config rc{r.size(rom["base"], rp + "/base"), r.size(rom["size"], rp + "/size")};
        if (rc.base % 4096 || rc.size % 4096 || rc.size == 0) r.fail(rp, "base and size must be multiples of 4 KiB");
        // Checked here, where the file and line are known (the bus would only name the vECU and the ranges).
        const auto range = [](std::uint64_t b, std::uint64_t n) { return "[" + hex(b) + ", " + hex(b + n) + ")"; };
        const std::string rom_range = "the ROM " + range(rc.base, rc.size);
        if (rc.base + rc.size > (std::uint64_t{1} << 32)) r.fail(rp, rom_range + " ends beyond the 32-bit address space");
        if (rc.base < memory_map::ram_base + v.ram_size)
            r.fail(rp, rom_range + " overlaps the RAM " + range(memory_map::ram_base, v.ram_size) +
                           " (ram_size): put it above the RAM or make the RAM smaller");
        for (const auto& w : memory_map::peripherals)
            if (rc.base < w.base + memory_map::peripheral_size && w.base < rc.base + rc.size)
                r.fail(rp, rom_range + " overlaps the " + w.name + " registers " + range(w.base, memory_map::peripheral_size) +
                               " (docs/vp-memory-map.md): choose a base outside 0x10000000-0x101FFFFF");
        v.rom = rc;
    }
    if (j.contains("uart")) {
        const auto& u = j["uart"];
        const std::string up = ptr + "/uart";
        if (u.is_string()) {
            // Shorthand: "console", "none", or a file name.
            const std::string s = u.get<std::string>();
            if (s == "console") v.uart.console = true;
            else if (s == "none") v.uart.console = false;
            else {
                v.uart.file = r.path(u, up);
                v.uart.console = false;
            }
        } else if (u.is_object()) {
            r.only_keys(u, up, {"file", "console", "prefix"});
            if (u.contains("file")) v.uart.file = r.path(u["file"], up + "/file");
            if (u.contains("console")) v.uart.console = r.boolean(u["console"], up + "/console");
            if (u.contains("prefix")) v.uart.console_prefix = r.string(u["prefix"], up + "/prefix");
        } else {
            r.fail(up, "expected \"console\", \"none\", a file name or {\"file\": …, \"console\": …}");
        }
    }
    if (j.contains("trace_file")) v.trace_file = r.path(j["trace_file"], ptr + "/trace_file");
    if (j.contains("trace_names")) {
        if (!j.contains("trace_file"))
            r.fail(ptr + "/trace_names", "names a trace's tasks and ISRs, but the vECU has no \"trace_file\": add one");
        v.trace_names = r.path(j["trace_names"], ptr + "/trace_names");
    }
    if (j.contains("gdb_port")) v.gdb_port = static_cast<int>(r.unsigned_value(j["gdb_port"], ptr + "/gdb_port", 0, 65535));
    if (j.contains("gdb_wait")) v.gdb_wait = r.boolean(j["gdb_wait"], ptr + "/gdb_wait");
    if (j.contains("on_fault")) {
        const std::string f = r.string(j["on_fault"], ptr + "/on_fault");
        if (f == "stop") v.cpu.on_fault = fault_policy::stop;
        else if (f == "guest") v.cpu.on_fault = fault_policy::guest;
        else r.fail(ptr + "/on_fault", "'" + f + "' is not a fault policy (use \"stop\" or \"guest\")");
    }
    if (j.contains("vfp_at_reset")) v.cpu.vfp_at_reset = r.boolean(j["vfp_at_reset"], ptr + "/vfp_at_reset");
    if (j.contains("can_bus")) v.can_bus_name = r.string(j["can_bus"], ptr + "/can_bus");
    return v;
}

bool valid_name(const std::string& s)
{
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

can_bus_config parse_can_bus(const reader& r, const json& j, const std::string& ptr, unsigned index)
{
    if (!j.is_object()) r.fail(ptr, "expected an object describing a CAN bus ({\"name\": \"can0\", \"bitrate\": 500000})");
    r.only_keys(j, ptr, {"name", "bitrate", "trace"});
    can_bus_config b;
    b.name = j.contains("name") ? r.string(j["name"], ptr + "/name") : "can" + std::to_string(index);
    if (!valid_name(b.name)) r.fail(ptr + "/name", "'" + b.name + "' is not a valid CAN bus name (letters, digits, underscore)");
    if (j.contains("bitrate"))
        b.bitrate = static_cast<std::uint32_t>(r.unsigned_value(j["bitrate"], ptr + "/bitrate", 1, 1'000'000));
    if (j.contains("trace")) b.trace = r.path(j["trace"], ptr + "/trace");
    return b;
}

} // namespace

std::uint64_t parse_size(const std::string& text)
{
    std::string s = text;
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    std::uint64_t mult = 1;
    auto ends = [&](const char* suffix) {
        const std::string x(suffix);
        if (s.size() > x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0) {
            s.erase(s.size() - x.size());
            while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
            return true;
        }
        return false;
    };
    if (ends("GiB")) mult = 1ull << 30;
    else if (ends("MiB")) mult = 1ull << 20;
    else if (ends("KiB")) mult = 1ull << 10;
    try {
        std::size_t used = 0;
        const std::uint64_t v = std::stoull(s, &used, 0);
        if (used != s.size() || s.empty() || s[0] == '-') throw std::invalid_argument("x");
        return v * mult;
    } catch (const std::exception&) {
        throw error("invalid size '" + text + "': expected bytes (decimal or 0x hex) with an optional KiB, MiB or GiB");
    }
}

platform_config parse_platform_config(const std::string& text, const std::filesystem::path& source)
{
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        const line_index lines(text);
        throw error(at_location(source.string(), lines.line_of(static_cast<std::ptrdiff_t>(e.byte) - 1),
                                std::string("not valid JSON: ") + e.what()));
    } catch (const json::out_of_range& e) {
        // A number beyond double's range ("number overflow parsing '1e400'"); nlohmann gives no position, so the
        // line is that of the first occurrence of the number's text.
        const std::string what = e.what();
        const auto open = what.find('\''), close = what.rfind('\'');
        const auto at = open < close ? text.find(what.substr(open + 1, close - open - 1)) : std::string::npos;
        const line_index lines(text);
        throw error(at_location(source.string(), at == std::string::npos ? 0 : lines.line_of(static_cast<std::ptrdiff_t>(at)),
                                "not valid JSON: " + what + " (numbers must fit a double)"));
    }
    const reader r(text, source);
    if (!j.is_object()) r.fail("", "expected a JSON object with \"vecus\"");
    r.only_keys(j, "", {"quantum", "strategy", "threads", "spin_us", "stop_time", "vecus", "description", "can"});
    platform_config c;
    c.source = source;
    if (j.contains("quantum")) {
        c.quantum = r.duration(j["quantum"], "/quantum");
        if (c.quantum.count() <= 0) r.fail("/quantum", "must be positive");
    }
    if (j.contains("strategy")) {
        c.strategy = r.string(j["strategy"], "/strategy");
        const auto names = sync_strategy_names();
        if (std::find(names.begin(), names.end(), c.strategy) == names.end())
            r.fail("/strategy", "unknown strategy '" + c.strategy + "' (use per-vecu-threads, single-thread or adaptive)");
    }
    if (j.contains("threads")) c.threads = static_cast<unsigned>(r.unsigned_value(j["threads"], "/threads", 0, 256));
    if (j.contains("spin_us")) c.spin = std::chrono::microseconds(r.unsigned_value(j["spin_us"], "/spin_us", 0, 1'000'000));
    if (j.contains("stop_time")) c.stop_time = r.duration(j["stop_time"], "/stop_time");
    if (!j.contains("vecus") || !j["vecus"].is_array() || j["vecus"].empty())
        r.fail(j.contains("vecus") ? "/vecus" : "", "expected \"vecus\": a non-empty array of vECU descriptions");
    if (j.contains("can")) {
        if (!j["can"].is_array()) r.fail("/can", "expected an array of CAN buses ([{\"name\": \"can0\", \"bitrate\": 500000}])");
        c.can.clear();
        std::set<std::string> buses;
        for (std::size_t i = 0; i < j["can"].size(); ++i) {
            const std::string ptr = "/can/" + std::to_string(i);
            auto b = parse_can_bus(r, j["can"][i], ptr, static_cast<unsigned>(i));
            if (!buses.insert(b.name).second) r.fail(ptr + "/name", "CAN bus name '" + b.name + "' is used twice");
            c.can.push_back(std::move(b));
        }
    }
    std::set<std::string> names;
    std::set<int> ports;
    for (std::size_t i = 0; i < j["vecus"].size(); ++i) {
        const std::string ptr = "/vecus/" + std::to_string(i);
        auto v = parse_vecu(r, j["vecus"][i], ptr, static_cast<unsigned>(i));
        if (!names.insert(v.name).second) r.fail(ptr + "/name", "vECU name '" + v.name + "' is used twice");
        if (v.gdb_port && !ports.insert(v.gdb_port).second) r.fail(ptr + "/gdb_port", "port " + std::to_string(v.gdb_port) + " is used twice");
        if (!v.can_bus_name.empty() &&
            std::none_of(c.can.begin(), c.can.end(), [&](const can_bus_config& b) { return b.name == v.can_bus_name; })) {
            std::string list;
            for (const auto& b : c.can) list += (list.empty() ? "" : ", ") + b.name;
            r.fail(ptr + "/can_bus", "no CAN bus named '" + v.can_bus_name + "' (declared under \"can\": " +
                                         (list.empty() ? "none" : list) + ")");
        }
        c.vecus.push_back(std::move(v));
    }
    return c;
}

platform_config load_platform_config(const std::filesystem::path& file)
{
    std::ifstream f(file, std::ios::binary);
    if (!f) throw error(file.string() + ": cannot open the platform file");
    std::stringstream ss;
    ss << f.rdbuf();
    return parse_platform_config(ss.str(), file);
}

platform_config single_vecu_platform(const std::filesystem::path& elf)
{
    platform_config c;
    vecu_config v;
    v.name = "ecu0";
    v.firmware = elf;
    c.vecus.push_back(v);
    return c;
}

void add_calibration(platform_config& cfg, const std::string& list)
{
    for (const auto& [vecu_name, values] : parse_calibration_list(list)) {
        const std::string vecu = vecu_name; // (a structured binding cannot be captured by the lambdas below)
        if (!vecu.empty()) {
            auto it = std::find_if(cfg.vecus.begin(), cfg.vecus.end(), [&](const vecu_config& v) { return v.name == vecu; });
            if (it == cfg.vecus.end()) {
                std::string names;
                for (const auto& v : cfg.vecus) names += (names.empty() ? "" : ", ") + v.name;
                throw error("calibration " + vecu + ".…: the platform has no vECU '" + vecu + "' (it has " + names + ")");
            }
            for (const auto& [name, value] : values) it->calibration[name] = value;
            continue;
        }
        // Unqualified: every vECU whose firmware declares the parameter.
        for (const auto& [param, value] : values) {
            const std::string name = param;
            bool any = false;
            for (auto& v : cfg.vecus) {
                const auto table = read_calibration(load_elf(v.firmware));
                if (std::any_of(table.begin(), table.end(), [&](const calibration_entry& e) { return e.name == name; })) {
                    v.calibration[name] = value;
                    any = true;
                }
            }
            if (!any) throw error("calibration " + name + ": no vECU's firmware has this parameter (vp-run --calibration lists them)");
        }
    }
}

} // namespace adas::vp
