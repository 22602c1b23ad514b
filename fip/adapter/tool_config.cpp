#include "tool_config.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <algorithm>
#include <fstream>

#include "adas/core/error.h"

namespace adas::fip::adapter {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int hex_digit(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

std::optional<value_type> parse_type(const std::string& t)
{
    if (t == "Real") return value_type::real;
    if (t == "Integer" || t == "Enumeration") return value_type::integer;
    if (t == "Boolean") return value_type::boolean;
    if (t == "String") return value_type::string;
    return std::nullopt;
}

std::optional<fip::causality> parse_causality(const std::string& c)
{
    if (c == "parameter") return fip::causality::parameter;
    if (c == "calculatedParameter") return fip::causality::calculated_parameter;
    if (c == "input") return fip::causality::input;
    if (c == "output") return fip::causality::output;
    if (c == "local") return fip::causality::local;
    if (c == "independent") return fip::causality::independent;
    return std::nullopt;
}

/// Seconds from the environment variable `name` (a positive number), if set.
/// A start value must be of its variable's type, an Integer's within 32 bits (the adapter hands it to fmi2SetInteger;
/// a float or a larger number would not convert), a Boolean's true, false, 0 or 1.
void check_start(const json& start, value_type type, const std::string& where)
{
    bool ok = false;
    const char* want = "";
    switch (type) {
    case value_type::real:
        ok = start.is_number();
        want = "a number";
        break;
    case value_type::integer:
        ok = start.is_number_integer() &&
             (start.is_number_unsigned() ? start.get<std::uint64_t>() <= INT32_MAX
                                         : start.get<std::int64_t>() >= INT32_MIN && start.get<std::int64_t>() <= INT32_MAX);
        want = "an integer from -2147483648 to 2147483647";
        break;
    case value_type::boolean:
        ok = start.is_boolean() || (start.is_number_integer() && (start == 0 || start == 1));
        want = "true, false, 0 or 1";
        break;
    case value_type::string:
        ok = start.is_string();
        want = "a string";
        break;
    }
    if (!ok) throw error(where + ": \"start\" must be " + want + " (regenerate the FMU with fip-package)");
}

std::optional<std::chrono::milliseconds> env_seconds(const char* name)
{
    const char* text = std::getenv(name);
    if (!text || !*text) return std::nullopt;
    char* end = nullptr;
    const double s = std::strtod(text, &end);
    // At most a year, as timeouts.*_s in fip.json: larger values would overflow the milliseconds below.
    if (end == text || *end != '\0' || !(s > 0) || !(s <= 365.0 * 86400.0))
        throw error(std::string(name) + "='" + text + "' is not a positive number of seconds, at most a year (e.g. " +
                    name + "=2.5)");
    return std::chrono::milliseconds(static_cast<std::int64_t>(std::ceil(s * 1000.0)));
}

std::optional<long> env_integer(const char* name, long min, long max)
{
    const char* text = std::getenv(name);
    if (!text || !*text) return std::nullopt;
    char* end = nullptr;
    const long n = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || n < min || n > max)
        throw error(std::string(name) + "='" + text + "' is not an integer from " + std::to_string(min) + " to " +
                    std::to_string(max));
    return n;
}

async_mode parse_async(const std::string& text, const std::string& where)
{
    if (text == "collector") return async_mode::collector;
    if (text == "reader") return async_mode::reader;
    if (text == "poll") return async_mode::poll;
    if (text == "off") return async_mode::off;
    throw error(where + ": async mode '" + text + "' is unknown (use collector, reader, poll or off)");
}

const std::string& string_field(const json& obj, const char* key, const std::string& where)
{
    if (!obj.contains(key) || !obj[key].is_string())
        throw error(where + ": \"" + key + "\" is missing or not a string (regenerate the FMU with fip-package)");
    return obj[key].get_ref<const std::string&>();
}

std::chrono::milliseconds seconds_field(const json& obj, const char* key, const std::string& where,
                                        std::chrono::milliseconds fallback)
{
    if (!obj.contains(key)) return fallback;
    // At most a year, so that the milliseconds fit their integer.
    if (!obj[key].is_number() || !(obj[key].get<double>() > 0) || !(obj[key].get<double>() <= 365.0 * 86400.0))
        throw error(where + ": timeouts." + key + " must be a positive number of seconds, at most a year (31536000)");
    return std::chrono::milliseconds(static_cast<std::int64_t>(std::ceil(obj[key].get<double>() * 1000.0)));
}

/// "a,b,,c" → {"a", "b", "", "c"} (empty items kept: the caller decides what they mean).
std::vector<std::string> comma_list(const std::string& text)
{
    std::vector<std::string> out;
    std::size_t begin = 0;
    while (begin <= text.size()) {
        const std::size_t end = std::min(text.find(',', begin), text.size());
        out.push_back(text.substr(begin, end - begin));
        begin = end + 1;
    }
    return out;
}

} // namespace

fs::path resource_dir_from_uri(const std::string& uri)
{
    std::string rest;
    if (uri.rfind("file://", 0) == 0) {
        rest = uri.substr(7);
        // file://localhost/x and file:///x; another host cannot be reached through a local path.
        if (rest.rfind("localhost/", 0) == 0) rest = rest.substr(9);
        else if (rest.empty() || rest[0] != '/')
            throw error("fmuResourceLocation '" + uri + "' names a remote host (the FIP adapter needs a local "
                        "file:/// URI of the FMU's resources directory)");
    } else if (uri.rfind("file:", 0) == 0) {
        rest = uri.substr(5);
    } else {
        throw error("fmuResourceLocation '" + uri + "' is not a file: URI (the FIP adapter reads resources/fip.json "
                    "from the unpacked FMU; the importer must pass file:///path/to/resources)");
    }
    std::string path;
    for (std::size_t i = 0; i < rest.size(); ++i) {
        if (rest[i] != '%') {
            path += rest[i];
            continue;
        }
        const int hi = i + 2 < rest.size() ? hex_digit(rest[i + 1]) : -1;
        const int lo = i + 2 < rest.size() ? hex_digit(rest[i + 2]) : -1;
        if (hi < 0 || lo < 0)
            throw error("fmuResourceLocation '" + uri + "': bad percent escape at byte " + std::to_string(5 + i));
        path += static_cast<char>(hi * 16 + lo);
        i += 2;
    }
    if (path.empty() || path[0] != '/') throw error("fmuResourceLocation '" + uri + "' is not an absolute path");
    return fs::path(path).lexically_normal();
}

std::string expand(const std::string& text, const std::map<std::string, std::string>& values)
{
    std::string out;
    std::size_t i = 0;
    while (i < text.size()) {
        const std::size_t open = text.find("${", i);
        if (open == std::string::npos) break;
        const std::size_t close = text.find('}', open + 2);
        if (close == std::string::npos) break;
        out.append(text, i, open - i);
        auto it = values.find(text.substr(open + 2, close - open - 2));
        out += it != values.end() ? it->second : text.substr(open, close - open + 1);
        i = close + 1;
    }
    out.append(text, i, std::string::npos);
    return out;
}

tool_config load_tool_config(const fs::path& resources)
{
    tool_config cfg;
    cfg.resources = resources;
    cfg.file = resources / "fip.json";
    const std::string src = cfg.file.string();
    std::ifstream in(cfg.file);
    if (!in)
        throw error(src + ": cannot open (a FIP tool FMU carries resources/fip.json, written by fip-package; was the "
                          "adapter binary copied into an FMU that is not a FIP tool FMU?)");
    json doc;
    try {
        doc = json::parse(in);
    } catch (const json::exception& e) {
        throw error(src + ": not valid JSON: " + e.what());
    }
    tuning& t = cfg.tune;
    // A field of another JSON type than expected (a name that is a number, a list that is a string...) makes
    // nlohmann::json throw type_error from get()/value(): it is reported like the checks below.
    try {
        if (!doc.is_object()) throw error(src + ": expected a JSON object");
        // A number is compared as a number: a float (1e25) is never converted to an int, which would be undefined
        // behaviour (found by fuzz_fip_json, docs/fuzzing.md). Another type stays a wrong-type error.
        const bool float_version = doc.contains("fip_json_version") && doc["fip_json_version"].is_number_float();
        if (float_version || doc.value("fip_json_version", std::int64_t{0}) != 1)
            throw error(src + ": fip_json_version is not 1 (this adapter reads version 1; regenerate the FMU)");
        cfg.model_name = string_field(doc, "model_name", src);
        cfg.guid = string_field(doc, "guid", src);

        if (!doc.contains("variables") || !doc["variables"].is_array())
            throw error(src + ": \"variables\" is missing or not an array");
        for (const json& v : doc["variables"]) {
            const bool named = v.is_object() && v.contains("name") && v["name"].is_string();
            const std::string where = src + ": variable '" + (named ? v["name"].get<std::string>() : "?") + "'";
            variable_config var;
            var.name = string_field(v, "name", where);
            auto type = parse_type(string_field(v, "type", where));
            if (!type) throw error(where + ": unknown type '" + v["type"].get<std::string>() + "'");
            var.type = *type;
            if (!v.contains("vr") || !v["vr"].is_number_unsigned() || v["vr"].get<std::uint64_t>() > UINT32_MAX)
                throw error(where + ": \"vr\" is missing or not an unsigned 32-bit integer");
            var.vr = v["vr"].get<value_reference>();
            auto c = parse_causality(string_field(v, "causality", where));
            if (!c) throw error(where + ": unknown causality '" + v["causality"].get<std::string>() + "'");
            var.causality = *c;
            const std::string variability = v.value("variability", "");
            var.tunable = variability == "tunable";
            var.constant = variability == "constant";
            if (v.contains("start")) {
                check_start(v["start"], var.type, where);
                var.start = v["start"];
            }
            cfg.variables.push_back(std::move(var));
        }

        const bool has_launch = doc.contains("launch"), has_connect = doc.contains("connect");
        if (has_launch == has_connect)
            throw error(src + ": give exactly one of \"launch\" (start the tool) and \"connect\" (a running tool's "
                              "endpoint)");
        if (has_connect) {
            cfg.connect = string_field(doc, "connect", src);
        } else {
            const json& l = doc["launch"];
            const std::string where = src + ": launch";
            if (!l.is_object()) throw error(where + " must be an object");
            launch_config launch;
            if (!l.contains("command") || !l["command"].is_array() || l["command"].empty())
                throw error(where + ".command must be a non-empty array (the tool's argv)");
            for (const json& a : l["command"]) {
                if (!a.is_string()) throw error(where + ".command must hold strings only");
                launch.command.push_back(a.get<std::string>());
            }
            if (l.contains("env")) {
                if (!l["env"].is_object()) throw error(where + ".env must be an object of strings");
                for (const auto& [k, v] : l["env"].items()) {
                    if (!v.is_string()) throw error(where + ".env." + k + " must be a string");
                    launch.env[k] = v.get<std::string>();
                }
            }
            launch.working_dir = l.value("working_dir", "");
            launch.transport = l.value("transport", "unix");
            cfg.launch = std::move(launch);
        }
        if (doc.contains("in_process")) {
            const json& ip = doc["in_process"];
            const std::string where = src + ": in_process";
            if (!ip.is_object() || !ip.contains("library") || !ip["library"].is_string())
                throw error(where + " must be an object with \"library\": the tool library's path");
            in_process_config c;
            c.library = ip["library"].get<std::string>();
            if (c.library.is_relative()) c.library = cfg.resources / c.library;
            if (ip.contains("args")) {
                if (!ip["args"].is_array()) throw error(where + ".args must be an array of strings");
                for (const json& a : ip["args"]) {
                    if (!a.is_string()) throw error(where + ".args must hold strings only");
                    c.args.push_back(a.get<std::string>());
                }
            }
            cfg.in_process = std::move(c);
        }

        if (doc.contains("timeouts")) {
            const json& to = doc["timeouts"];
            if (!to.is_object()) throw error(src + ": \"timeouts\" must be an object {connect_s, call_s, free_s}");
            t.startup = seconds_field(to, "connect_s", src, t.startup);
            t.call = seconds_field(to, "call_s", src, t.call);
            t.shutdown = seconds_field(to, "free_s", src, t.shutdown);
        }
        if (doc.contains("async")) t.async = parse_async(doc.value("async", ""), src);
    } catch (const json::exception& e) {
        throw error(src + ": a field has the wrong JSON type: " + e.what() + " (regenerate the FMU with fip-package)");
    }

    // The environment wins over the file: a user can tighten a time-out or pin a tool without repackaging.
    if (auto v = env_seconds("FIP_CONNECT_TIMEOUT")) t.startup = *v;
    if (auto v = env_seconds("FIP_TIMEOUT")) t.call = *v;
    if (auto v = env_seconds("FIP_FREE_TIMEOUT")) t.shutdown = *v;
    if (auto v = env_integer("FIP_SPIN_US", 0, 1'000'000)) t.spin = std::chrono::microseconds(*v);
    if (const char* cpus = std::getenv("FIP_TOOL_CPU"); cpus && *cpus) {
        // "1" pins every tool to CPU 1; "0,1" spreads the tools of this process over CPUs 0 and 1 in turn.
        const std::string list = cpus;
        for (const std::string& item : comma_list(list)) {
            char* stop = nullptr;
            const long cpu = std::strtol(item.c_str(), &stop, 10);
            if (item.empty() || *stop || cpu < 0 || cpu > 4095)
                throw error("FIP_TOOL_CPU='" + list + "' is not a CPU number or a comma-separated list of them "
                            "(e.g. FIP_TOOL_CPU=1 or FIP_TOOL_CPU=0,1)");
            t.tool_cpus.push_back(static_cast<int>(cpu));
        }
    }
    if (const char* a = std::getenv("FIP_ASYNC"); a && *a) t.async = parse_async(a, "FIP_ASYNC");
    if (const char* s = std::getenv("FIP_TOOL_STDERR"); s && *s) {
        const std::string mode = s;
        if (mode == "inherit") t.inherit_stderr = true;
        else if (mode != "file")
            throw error("FIP_TOOL_STDERR='" + mode + "' is unknown (use inherit, or file, the default)");
    }
    if (const char* tr = std::getenv("FIP_TRANSPORT"); tr && *tr) {
        const std::string mode = tr;
        if (mode != "in-process" && mode != "unix" && mode != "tcp")
            throw error("FIP_TRANSPORT='" + mode + "' is unknown (use in-process, unix or tcp)");
        if (mode != "in-process") {
            cfg.process_forced = true;
            if (cfg.launch) cfg.launch->transport = mode;
        }
    }
    if (const char* iso = std::getenv("FIP_ISOLATE"); iso && *iso)
        for (std::string& name : comma_list(iso))
            if (!name.empty()) cfg.isolate.push_back(std::move(name));
    if (const char* f = std::getenv("FIP_SECRET_FILE"); f && *f) t.secret_file = f;
    if (cfg.launch && cfg.launch->transport != "unix" && cfg.launch->transport != "tcp")
        throw error(src + ": launch.transport '" + cfg.launch->transport + "' is unknown (use unix or tcp)");
    return cfg;
}

} // namespace adas::fip::adapter
