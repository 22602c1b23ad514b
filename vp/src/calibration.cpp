#include "adas/vp/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>

#include "adas/core/error.h"

namespace adas::vp {

namespace {

/// The table entry as the firmware lays it out (32-bit ARM, little endian): name, value address, type, min, max
/// (float), unit, description — 7 words.
constexpr std::uint32_t entry_size = 28;
constexpr std::uint32_t type_f64 = 1, type_i32 = 2;

std::string hex(std::uint64_t v)
{
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
    return buf;
}

/// The initialised bytes of the image at [address, address + n), or nullptr when they are not in one segment.
const std::uint8_t* bytes_at(const elf_image& image, std::uint32_t address, std::uint32_t n)
{
    for (const auto& s : image.segments)
        if (address >= s.address && std::uint64_t{address} + n <= std::uint64_t{s.address} + s.data.size())
            return s.data.data() + (address - s.address);
    return nullptr;
}

std::uint8_t* bytes_at(elf_image& image, std::uint32_t address, std::uint32_t n)
{
    return const_cast<std::uint8_t*>(bytes_at(static_cast<const elf_image&>(image), address, n));
}

std::string string_at(const elf_image& image, std::uint32_t address, const std::string& what)
{
    if (address == 0) return "";
    for (const auto& s : image.segments) {
        if (address < s.address || address >= s.address + s.data.size()) continue;
        const auto* p = reinterpret_cast<const char*>(s.data.data() + (address - s.address));
        const std::size_t max = s.data.size() - (address - s.address);
        const std::size_t len = strnlen(p, max);
        if (len == max) break;
        return std::string(p, len);
    }
    throw error(image.path + ": calibration table: the " + what + " at " + hex(address) +
                " is not a string inside the image");
}

std::string number(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

/// A range bound: the table stores floats, so 7 significant digits (0.6, not 0.6000000238).
std::string range_number(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", v);
    return buf;
}

} // namespace

std::vector<calibration_entry> read_calibration(const elf_image& image)
{
    const auto start = image.find_symbol("__calibration_table_start");
    const auto end = image.find_symbol("__calibration_table_end");
    if (!start || !end) return {};
    if (end->address < start->address || (end->address - start->address) % entry_size)
        throw error(image.path + ": calibration table [" + hex(start->address) + ", " + hex(end->address) +
                    ") is not a whole number of " + std::to_string(entry_size) + "-byte entries");
    std::vector<calibration_entry> out;
    for (std::uint32_t a = start->address; a < end->address; a += entry_size) {
        const std::uint8_t* p = bytes_at(image, a, entry_size);
        if (!p) throw error(image.path + ": calibration table entry at " + hex(a) + " is not in the image's data");
        std::uint32_t w[7];
        std::memcpy(w, p, sizeof w);
        calibration_entry e;
        e.name = string_at(image, w[0], "name of the entry at " + hex(a));
        e.address = w[1];
        float lo, hi;
        std::memcpy(&lo, &w[3], 4);
        std::memcpy(&hi, &w[4], 4);
        e.min = lo;
        e.max = hi;
        e.unit = string_at(image, w[5], "unit of " + e.name);
        e.description = string_at(image, w[6], "description of " + e.name);
        if (w[2] != type_f64 && w[2] != type_i32)
            throw error(image.path + ": calibration parameter " + e.name + " has the unknown type " + std::to_string(w[2]));
        e.type = w[2] == type_f64 ? calibration_entry::kind::f64 : calibration_entry::kind::i32;
        const std::uint32_t n = e.type == calibration_entry::kind::f64 ? 8 : 4;
        const std::uint8_t* v = bytes_at(image, e.address, n);
        if (!v)
            throw error(image.path + ": calibration parameter " + e.name + " at " + hex(e.address) +
                        " is not in the image's initialised data");
        if (e.type == calibration_entry::kind::f64) {
            std::memcpy(&e.value, v, 8);
        } else {
            std::int32_t i;
            std::memcpy(&i, v, 4);
            e.value = i;
        }
        out.push_back(std::move(e));
    }
    // By name: the compiler emits a file's table entries in any order.
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return out;
}

void apply_calibration(elf_image& image, const std::map<std::string, double>& values, const std::string& who)
{
    if (values.empty()) return;
    const auto table = read_calibration(image);
    for (const auto& [name, value] : values) {
        const calibration_entry* e = nullptr;
        for (const auto& t : table)
            if (t.name == name) e = &t;
        if (!e) {
            std::string known;
            for (const auto& t : table) known += (known.empty() ? "" : ", ") + t.name;
            throw error(who + ": calibration: " + image.path + " has no parameter '" + name + "' (" +
                        (known.empty() ? "it has no calibration table" : "it has " + known) +
                        "; vp-run --calibration lists them)");
        }
        if (!(value >= e->min && value <= e->max))
            throw error(who + ": calibration: " + name + " = " + number(value) + " is outside its range [" +
                        range_number(e->min) + ", " + range_number(e->max) + "]" + (e->unit.empty() ? "" : " " + e->unit));
        std::uint8_t* p = bytes_at(image, e->address, e->type == calibration_entry::kind::f64 ? 8 : 4);
        if (e->type == calibration_entry::kind::f64) {
            std::memcpy(p, &value, 8);
        } else {
            if (value != std::floor(value))
                throw error(who + ": calibration: " + name + " is an integer, not " + number(value));
            const auto i = static_cast<std::int32_t>(value);
            std::memcpy(p, &i, 4);
        }
    }
}

std::map<std::string, std::map<std::string, double>> parse_calibration_list(const std::string& text)
{
    std::map<std::string, std::map<std::string, double>> out;
    std::string item;
    auto flush = [&] {
        if (item.empty()) return;
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throw error("calibration '" + item + "': expected NAME=VALUE or VECU.NAME=VALUE");
        std::string key = item.substr(0, eq), vecu;
        const auto dot = key.find('.');
        if (dot != std::string::npos) {
            vecu = key.substr(0, dot);
            key = key.substr(dot + 1);
        }
        const std::string v = item.substr(eq + 1);
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end || !std::isfinite(d))
            throw error("calibration '" + item + "': '" + v + "' is not a number");
        out[vecu][key] = d;
        item.clear();
    };
    for (char c : text) {
        if (c == ' ' || c == ',' || c == ';' || c == '\t' || c == '\n') flush();
        else item += c;
    }
    flush();
    return out;
}

std::string calibration_table_text(const std::vector<calibration_entry>& entries)
{
    std::ostringstream s;
    char line[512];
    std::snprintf(line, sizeof line, "%-26s %-5s %12s %25s %-8s %s\n", "parameter", "type", "value", "range", "unit",
                  "description");
    s << line;
    for (const auto& e : entries) {
        const std::string range = "[" + range_number(e.min) + ", " + range_number(e.max) + "]";
        std::snprintf(line, sizeof line, "%-26s %-5s %12s %25s %-8s %s\n", e.name.c_str(),
                      e.type == calibration_entry::kind::f64 ? "f64" : "i32", number(e.value).c_str(), range.c_str(),
                      e.unit.c_str(), e.description.c_str());
        s << line;
    }
    return s.str();
}

} // namespace adas::vp
