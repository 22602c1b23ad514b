// fip-package: turns a tool FMU's variable list (JSON, docs/fip.md "Variable lists") into the two files that make
// a FIP tool-coupling FMU besides the generic adapter binary:
//   <out>/modelDescription.xml   FMI 2.0 co-simulation, canRunAsynchronuously, every output in ModelStructure
//   <out>/resources/fip.json     what the adapter starts or connects to, and the variable table it validates against
// With --bundle-tool the tool executable is copied into <out>/resources/ and started from there, so the .fmu can
// move to another machine of the same kind; otherwise the absolute path of the tool is stored.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A failure the user can act on; main() prints it and exits with 1.
struct package_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------------------------
// Name-based UUID (RFC 4122 version 5, SHA-1), so the GUID changes exactly when the name or the list changes.

class sha1 {
public:
    void add(std::string_view data)
    {
        for (unsigned char c : data) {
            block_[fill_++] = c;
            if (fill_ == 64) compress();
        }
        length_ += data.size();
    }
    std::array<std::uint8_t, 20> finish()
    {
        const std::uint64_t bits = length_ * 8;
        block_[fill_++] = 0x80;
        if (fill_ > 56) {
            while (fill_ < 64) block_[fill_++] = 0;
            compress();
        }
        while (fill_ < 56) block_[fill_++] = 0;
        for (int i = 7; i >= 0; --i) block_[fill_++] = static_cast<std::uint8_t>(bits >> (8 * i));
        compress();
        std::array<std::uint8_t, 20> out{};
        for (int i = 0; i < 20; ++i) out[i] = static_cast<std::uint8_t>(h_[i / 4] >> (24 - 8 * (i % 4)));
        return out;
    }

private:
    static std::uint32_t rotl(std::uint32_t x, int n) { return (x << n) | (x >> (32 - n)); }
    void compress()
    {
        std::uint32_t w[80];
        for (int i = 0; i < 16; ++i)
            w[i] = std::uint32_t(block_[4 * i]) << 24 | std::uint32_t(block_[4 * i + 1]) << 16 |
                   std::uint32_t(block_[4 * i + 2]) << 8 | std::uint32_t(block_[4 * i + 3]);
        for (int i = 16; i < 80; ++i) w[i] = rotl(w[i - 3] ^ w[i - 8] ^ w[i - 14] ^ w[i - 16], 1);
        std::uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4];
        for (int i = 0; i < 80; ++i) {
            std::uint32_t f, k;
            if (i < 20) f = (b & c) | (~b & d), k = 0x5A827999;
            else if (i < 40) f = b ^ c ^ d, k = 0x6ED9EBA1;
            else if (i < 60) f = (b & c) | (b & d) | (c & d), k = 0x8F1BBCDC;
            else f = b ^ c ^ d, k = 0xCA62C1D6;
            const std::uint32_t t = rotl(a, 5) + f + e + k + w[i];
            e = d, d = c, c = rotl(b, 30), b = a, a = t;
        }
        h_[0] += a, h_[1] += b, h_[2] += c, h_[3] += d, h_[4] += e;
        fill_ = 0;
    }
    std::uint32_t h_[5] = {0x67452301, 0xEFCDAB89, 0x98BADCFE, 0x10325476, 0xC3D2E1F0};
    std::uint8_t block_[64] = {};
    std::size_t fill_ = 0;
    std::uint64_t length_ = 0;
};

/// "{xxxxxxxx-xxxx-5xxx-yxxx-xxxxxxxxxxxx}" for `name` in the URL namespace (the one cmake/adas_fmu.cmake uses).
std::string uuid_v5(const std::string& name)
{
    static const std::uint8_t url_namespace[16] = {0x6b, 0xa7, 0xb8, 0x11, 0x9d, 0xad, 0x11, 0xd1,
                                                   0x80, 0xb4, 0x00, 0xc0, 0x4f, 0xd4, 0x30, 0xc8};
    sha1 h;
    h.add(std::string_view(reinterpret_cast<const char*>(url_namespace), 16));
    h.add(name);
    auto d = h.finish();
    d[6] = static_cast<std::uint8_t>((d[6] & 0x0F) | 0x50);
    d[8] = static_cast<std::uint8_t>((d[8] & 0x3F) | 0x80);
    static const char* hex = "0123456789abcdef";
    std::string s = "{";
    for (int i = 0; i < 16; ++i) {
        if (i == 4 || i == 6 || i == 8 || i == 10) s += '-';
        s += hex[d[i] >> 4];
        s += hex[d[i] & 15];
    }
    return s + "}";
}

// ---------------------------------------------------------------------------------------------------------------
// The variable list.

enum class base_type { real, integer, boolean, string };

struct variable_spec {
    std::string name;
    base_type type = base_type::real;
    std::string causality;   ///< FMI spelling: parameter, calculatedParameter, input, output, local, independent
    std::string variability; ///< constant, fixed, tunable, discrete, continuous
    std::string initial;     ///< empty: no attribute (the FMI default applies)
    std::optional<json> start;
    std::string unit, description;
    std::string declared_type; ///< String only: adas.Path, adas.PathOrName (docs/paths.md), adas.Calibration; empty none
    unsigned vr = 0;
};

struct package_spec {
    std::string name, model_identifier, description;
    json default_experiment; ///< object or null
    std::vector<variable_spec> variables;
    json tool;               ///< the list's "tool" object (may be null)
    json timeouts;           ///< the list's "timeouts" object (may be null)
    std::string canonical;   ///< name + list content, hashed into the GUID
};

const char* type_name(base_type t)
{
    switch (t) {
    case base_type::real: return "Real";
    case base_type::integer: return "Integer";
    case base_type::boolean: return "Boolean";
    case base_type::string: return "String";
    }
    return "?";
}

bool is_c_identifier(const std::string& s)
{
    if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
    return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

/// FIP carries names in `<type><vr>:<name>` lists separated by `,` and `;`: keep names to a safe set.
bool is_fip_name(const std::string& s)
{
    if (s.empty()) return false;
    return std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']';
    });
}

std::string shortest_real(double x)
{
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

/// The start value as modelDescription text, checked against the type.
std::string start_text(const variable_spec& v, const std::string& where)
{
    const json& s = *v.start;
    switch (v.type) {
    case base_type::real:
        if (!s.is_number()) throw package_error(where + ": start must be a number for a Real");
        return shortest_real(s.get<double>());
    case base_type::integer: {
        if (!s.is_number_integer()) throw package_error(where + ": start must be an integer for an Integer");
        // An unsigned above INT64_MAX would wrap in get<std::int64_t>(): compare it as unsigned.
        if (s.is_number_unsigned() && s.get<std::uint64_t>() > INT32_MAX)
            throw package_error(where + ": start does not fit a 32-bit Integer");
        const auto n = s.get<std::int64_t>();
        if (n < INT32_MIN || n > INT32_MAX) throw package_error(where + ": start does not fit a 32-bit Integer");
        return std::to_string(n);
    }
    case base_type::boolean:
        if (s.is_boolean()) return s.get<bool>() ? "true" : "false";
        if (s.is_number_integer() && (s == 0 || s == 1)) return s == 1 ? "true" : "false";
        throw package_error(where + ": start must be true or false for a Boolean");
    case base_type::string:
        if (!s.is_string()) throw package_error(where + ": start must be a JSON string for a String");
        return s.get<std::string>();
    }
    return {};
}

std::string get_string(const json& obj, const char* key, const std::string& where, const std::string& fallback = {})
{
    if (!obj.contains(key)) return fallback;
    if (!obj[key].is_string()) throw package_error(where + ": \"" + key + "\" must be a string");
    return obj[key].get<std::string>();
}

/// Applies FMI 2.0's causality × variability × initial table (the one fmi_master's validator enforces) and fills
/// the defaults, so a list can say only what matters ("causality": "output") and still yields a valid description.
void complete_variable(variable_spec& v, const std::string& where)
{
    const bool real = v.type == base_type::real;
    const std::string& c = v.causality;
    if (v.variability.empty()) {
        if (c == "parameter" || c == "calculatedParameter") v.variability = "fixed";
        else v.variability = real ? "continuous" : "discrete";
    }
    const std::string& var = v.variability;
    static const std::set<std::string> variabilities = {"constant", "fixed", "tunable", "discrete", "continuous"};
    if (!variabilities.count(var))
        throw package_error(where + ": unknown variability \"" + var +
                            "\" (use constant, fixed, tunable, discrete or continuous)");
    if (var == "continuous" && !real)
        throw package_error(where + ": only a Real can be continuous (use \"variability\": \"discrete\")");

    auto refuse = [&](const std::string& why) {
        throw package_error(where + ": causality \"" + c + "\" with variability \"" + var +
                            "\" is not allowed by FMI 2.0 (" + why + ")");
    };
    if (c == "parameter") {
        if (var != "fixed" && var != "tunable") refuse("a parameter is fixed or tunable");
        if (!v.initial.empty() && v.initial != "exact")
            throw package_error(where + ": a parameter's initial can only be \"exact\"");
        if (!v.start) throw package_error(where + ": a parameter needs a start value (add \"start\": ...)");
    } else if (c == "calculatedParameter") {
        if (var != "fixed" && var != "tunable") refuse("a calculated parameter is fixed or tunable");
        if (v.initial.empty()) v.initial = v.start ? "approx" : "";
        if (!v.initial.empty() && v.initial != "approx" && v.initial != "calculated")
            throw package_error(where + ": a calculated parameter's initial is \"approx\" or \"calculated\"");
    } else if (c == "input") {
        if (var != "discrete" && var != "continuous") refuse("an input is discrete or continuous");
        if (!v.initial.empty())
            throw package_error(where + ": an input takes no \"initial\" (FMI 2.0 gives it none; remove it)");
        // FMI requires a start for inputs; the neutral value is what a tool assumes before the first set.
        if (!v.start) {
            switch (v.type) {
            case base_type::real: v.start = 0.0; break;
            case base_type::integer: v.start = 0; break;
            case base_type::boolean: v.start = false; break;
            case base_type::string: v.start = ""; break;
            }
        }
    } else if (c == "output" || c == "local") {
        if (var == "fixed" || var == "tunable") {
            if (c == "output") refuse("an output is constant, discrete or continuous");
        }
        if (var == "constant") {
            if (!v.initial.empty() && v.initial != "exact")
                throw package_error(where + ": a constant's initial can only be \"exact\"");
            if (!v.start) throw package_error(where + ": a constant needs a start value");
        } else if (v.initial.empty() && v.start) {
            v.initial = "exact"; // a start given means "this is the value before the first step"
        }
        if (!v.initial.empty() && v.initial != "exact" && v.initial != "approx" && v.initial != "calculated")
            throw package_error(where + ": unknown initial \"" + v.initial + "\" (use exact, approx or calculated)");
        if ((v.initial == "exact" || v.initial == "approx") && !v.start)
            throw package_error(where + ": initial \"" + v.initial + "\" needs a start value");
        if (v.initial == "calculated" && v.start)
            throw package_error(where + ": a start value with initial \"calculated\" is not allowed (remove start)");
    } else if (c == "independent") {
        if (!real || var != "continuous") refuse("the independent variable is a continuous Real");
        if (v.start || !v.initial.empty())
            throw package_error(where + ": the independent variable takes neither start nor initial");
    } else {
        throw package_error(where + ": unknown causality \"" + c +
                            "\" (use parameter, calculatedParameter, input, output, local or independent)");
    }
    if (v.start) start_text(v, where); // type check
}

/// `name` and `model_identifier` from the command line override the list's (one list can serve several FMUs).
package_spec load_list(const fs::path& file, const std::optional<std::string>& name,
                       const std::optional<std::string>& model_identifier)
{
    std::ifstream in(file);
    if (!in) throw package_error(file.string() + ": cannot open the variable list");
    json doc;
    try {
        doc = json::parse(in);
    } catch (const json::exception& e) { // parse_error, or out_of_range for a number beyond double's range
        throw package_error(file.string() + ": not valid JSON: " + e.what());
    }
    const std::string src = file.string();
    if (!doc.is_object()) throw package_error(src + ": the variable list must be a JSON object");

    package_spec p;
    p.name = name ? *name : get_string(doc, "name", src);
    if (p.name.empty()) throw package_error(src + ": \"name\" (the model name) is missing (or give --name)");
    p.model_identifier = model_identifier ? *model_identifier : get_string(doc, "model_identifier", src, p.name);
    p.description = get_string(doc, "description", src);
    if (doc.contains("default_experiment")) {
        p.default_experiment = doc["default_experiment"];
        if (!p.default_experiment.is_object())
            throw package_error(src + ": \"default_experiment\" must be an object {start, stop, step, tolerance}");
    }
    if (doc.contains("tool")) p.tool = doc["tool"];
    if (doc.contains("timeouts")) p.timeouts = doc["timeouts"];
    if (!doc.contains("variables") || !doc["variables"].is_array() || doc["variables"].empty())
        throw package_error(src + ": \"variables\" must be a non-empty array");

    std::map<std::string, std::size_t> names;
    std::map<base_type, unsigned> next_vr;
    std::map<std::pair<base_type, unsigned>, std::string> used_vr;
    std::size_t index = 0;
    for (const json& jv : doc["variables"]) {
        ++index;
        std::string where = src + ": variable #" + std::to_string(index);
        if (!jv.is_object()) throw package_error(where + " must be an object");
        variable_spec v;
        v.name = get_string(jv, "name", where);
        if (!is_fip_name(v.name))
            throw package_error(where + ": name \"" + v.name +
                                "\" is empty or has characters other than letters, digits, _ . [ ]");
        where = src + ": variable '" + v.name + "'";
        if (auto [it, fresh] = names.emplace(v.name, index); !fresh)
            throw package_error(where + " is declared twice (#" + std::to_string(it->second) + " and #" +
                                std::to_string(index) + ")");
        const std::string type = get_string(jv, "type", where, "Real");
        if (type == "Real") v.type = base_type::real;
        else if (type == "Integer") v.type = base_type::integer;
        else if (type == "Boolean") v.type = base_type::boolean;
        else if (type == "String") v.type = base_type::string;
        else throw package_error(where + ": unknown type \"" + type + "\" (use Real, Integer, Boolean or String)");
        v.causality = get_string(jv, "causality", where, "local");
        v.variability = get_string(jv, "variability", where);
        v.initial = get_string(jv, "initial", where);
        if (jv.contains("start")) v.start = jv["start"];
        v.unit = get_string(jv, "unit", where);
        v.description = get_string(jv, "description", where);
        v.declared_type = get_string(jv, "declared_type", where);
        if (!v.declared_type.empty() && (v.type != base_type::string ||
                                         (v.declared_type != "adas.Path" && v.declared_type != "adas.PathOrName" &&
                                          v.declared_type != "adas.Calibration")))
            throw package_error(where + ": \"declared_type\" \"" + v.declared_type + "\" is not one of the "
                                "project's String types adas.Path, adas.PathOrName (docs/paths.md), adas.Calibration, or the variable "
                                "is not a String");
        if (!v.unit.empty() && v.type != base_type::real)
            throw package_error(where + ": only a Real can have a unit");
        if (jv.contains("vr")) {
            if (!jv["vr"].is_number_unsigned() || jv["vr"].get<std::uint64_t>() > UINT32_MAX)
                throw package_error(where + ": \"vr\" must be an unsigned 32-bit integer");
            v.vr = jv["vr"].get<unsigned>();
        } else {
            v.vr = next_vr[v.type]; // in order per type, after the largest given so far
        }
        next_vr[v.type] = std::max(next_vr[v.type], v.vr + 1);
        if (auto [it, fresh] = used_vr.emplace(std::pair{v.type, v.vr}, v.name); !fresh)
            throw package_error(where + ": valueReference " + std::to_string(v.vr) + " is already used by " +
                                type_name(v.type) + " variable '" + it->second +
                                "' (value references are unique per type; drop \"vr\" to number them in order)");
        static const std::set<std::string> known = {"name", "type", "causality", "variability", "initial",
                                                    "start", "unit", "description", "vr", "declared_type"};
        for (const auto& [key, _] : jv.items())
            if (!known.count(key))
                throw package_error(where + ": unknown key \"" + key + "\" (known: name, type, causality, "
                                    "variability, initial, start, unit, description, vr, declared_type)");
        complete_variable(v, where);
        p.variables.push_back(std::move(v));
    }
    if (!is_c_identifier(p.model_identifier))
        throw package_error(src + ": model identifier \"" + p.model_identifier +
                            "\" is not a C identifier (it names the binary; set \"model_identifier\")");
    p.canonical = "adas-cosim/fip/" + p.name + "/" + doc.dump();
    return p;
}

// ---------------------------------------------------------------------------------------------------------------
// Output.

std::string xml_escape(const std::string& s)
{
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\n': out += "&#10;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string model_description_xml(const package_spec& p, const std::string& guid)
{
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- Generated by fip-package from the variable list of '" << xml_escape(p.name)
      << "'. A FIP tool-coupling FMU: the binary is the generic adapter, resources/fip.json says which tool it runs. -->\n"
      << "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"" << xml_escape(p.name) << "\" guid=\"" << guid << "\"\n"
      << "    description=\"" << xml_escape(p.description) << "\"\n"
      << "    generationTool=\"adas-cosim fip-package\" variableNamingConvention=\"flat\""
      << " numberOfEventIndicators=\"0\">\n"
      << "  <CoSimulation modelIdentifier=\"" << p.model_identifier << "\" needsExecutionTool=\"true\"\n"
      << "      canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\"\n"
      << "      canRunAsynchronuously=\"true\" canBeInstantiatedOnlyOncePerProcess=\"false\"\n"
      << "      canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\""
      << " canSerializeFMUstate=\"false\"/>\n";
    std::set<std::string> units;
    for (const auto& v : p.variables)
        if (!v.unit.empty()) units.insert(v.unit);
    if (!units.empty()) {
        x << "  <UnitDefinitions>\n";
        for (const auto& u : units) x << "    <Unit name=\"" << xml_escape(u) << "\"/>\n";
        x << "  </UnitDefinitions>\n";
    }
    std::set<std::string> types;
    for (const auto& v : p.variables)
        if (!v.declared_type.empty()) types.insert(v.declared_type);
    if (!types.empty()) {
        x << "  <TypeDefinitions>\n";
        for (const auto& t : types)
            x << "    <SimpleType name=\"" << t << "\" description=\""
              << (t == "adas.Calibration"
                      ? "firmware calibration NAME=VALUE or VECU.NAME=VALUE pairs; adas-cosim run --param COMPONENT.VECU.NAME=VALUE "
                        "adds one (docs/calibration.md)"
                      : std::string("a file path: relative to the file that names it ") +
                            (t == "adas.PathOrName" ? "(a bare name without such a file is a built-in name) " : "") +
                            "(docs/paths.md)")
              << "\"><String/></SimpleType>\n";
        x << "  </TypeDefinitions>\n";
    }
    x << "  <LogCategories>\n"
      << "    <Category name=\"logStatusWarning\" description=\"warnings of the adapter and the tool\"/>\n"
      << "    <Category name=\"logStatusError\" description=\"errors, with the tail of the tool's stderr\"/>\n"
      << "    <Category name=\"logFip\" description=\"tool start, connection and shutdown (with loggingOn)\"/>\n"
      << "    <Category name=\"logTool\" description=\"messages the tool logs through FIP\"/>\n"
      << "  </LogCategories>\n";
    if (p.default_experiment.is_object()) {
        x << "  <DefaultExperiment";
        for (auto [key, attr] : {std::pair{"start", "startTime"}, std::pair{"stop", "stopTime"},
                                 std::pair{"tolerance", "tolerance"}, std::pair{"step", "stepSize"}}) {
            if (!p.default_experiment.contains(key)) continue;
            const json& n = p.default_experiment[key];
            if (!n.is_number())
                throw package_error("default_experiment." + std::string(key) + " must be a number (seconds)");
            x << " " << attr << "=\"" << shortest_real(n.get<double>()) << "\"";
        }
        x << "/>\n";
    }
    x << "  <ModelVariables>\n";
    for (std::size_t i = 0; i < p.variables.size(); ++i) {
        const auto& v = p.variables[i];
        x << "    <!-- " << i + 1 << " --> <ScalarVariable name=\"" << xml_escape(v.name) << "\" valueReference=\""
          << v.vr << "\"";
        if (!v.description.empty()) x << " description=\"" << xml_escape(v.description) << "\"";
        x << " causality=\"" << v.causality << "\" variability=\"" << v.variability << "\"";
        if (!v.initial.empty()) x << " initial=\"" << v.initial << "\"";
        x << "><" << type_name(v.type);
        if (!v.declared_type.empty()) x << " declaredType=\"" << v.declared_type << "\"";
        if (v.start) x << " start=\"" << xml_escape(start_text(v, v.name)) << "\"";
        if (!v.unit.empty()) x << " unit=\"" << xml_escape(v.unit) << "\"";
        x << "/></ScalarVariable>\n";
    }
    x << "  </ModelVariables>\n  <ModelStructure>\n";
    std::vector<std::size_t> outputs, initial_unknowns;
    for (std::size_t i = 0; i < p.variables.size(); ++i) {
        const auto& v = p.variables[i];
        if (v.causality == "output") outputs.push_back(i + 1);
        // FMI 2.0 §2.2.8: outputs with initial approx/calculated and every calculated parameter.
        const bool computed_output = v.causality == "output" && (v.initial.empty() || v.initial != "exact") &&
                                     v.variability != "constant";
        if (computed_output || v.causality == "calculatedParameter") initial_unknowns.push_back(i + 1);
    }
    if (!outputs.empty()) {
        x << "    <Outputs>\n";
        for (auto i : outputs) x << "      <Unknown index=\"" << i << "\"/>\n";
        x << "    </Outputs>\n";
    }
    if (!initial_unknowns.empty()) {
        x << "    <InitialUnknowns>\n";
        for (auto i : initial_unknowns) x << "      <Unknown index=\"" << i << "\"/>\n";
        x << "    </InitialUnknowns>\n";
    }
    x << "  </ModelStructure>\n</fmiModelDescription>\n";
    return x.str();
}

/// What the command line adds to or overrides in the list's "tool" section.
struct launch_options {
    std::optional<std::string> tool;      ///< executable (absolute path is stored, or its copy in resources/)
    bool bundle_tool = false;
    std::vector<std::string> args;        ///< appended to the list's args
    std::vector<std::string> env;         ///< K=V, added to the list's env
    std::optional<std::string> transport; ///< unix | tcp
    std::optional<std::string> connect;   ///< endpoint of a running tool instead of launching one
    std::optional<std::string> working_dir;
    std::optional<std::string> in_process_library; ///< the tool built as an in-process library (in_process.h)
};

/// The argv a tool built on the FIP stub library expects when none is given: where to connect.
const std::vector<std::string> default_tool_args = {"--fip", "${FIP_ENDPOINT}"};

json fip_json(const package_spec& p, const std::string& guid, const launch_options& o, const fs::path& out_dir)
{
    json j;
    j["fip_json_version"] = 1;
    j["model_name"] = p.name;
    j["model_identifier"] = p.model_identifier;
    j["guid"] = guid;
    json vars = json::array();
    for (const auto& v : p.variables) {
        json jv;
        jv["name"] = v.name;
        jv["vr"] = v.vr;
        jv["type"] = type_name(v.type);
        jv["causality"] = v.causality;
        jv["variability"] = v.variability;
        if (v.start) {
            if (v.type == base_type::boolean) jv["start"] = start_text(v, v.name) == "true";
            else jv["start"] = *v.start;
        }
        vars.push_back(jv);
    }
    j["variables"] = vars;

    const json& tool = p.tool.is_object() ? p.tool : json::object();
    const std::string where = "\"tool\" section";
    std::optional<std::string> connect = o.connect;
    if (!connect && tool.contains("connect")) connect = get_string(tool, "connect", where);
    if (connect) {
        j["connect"] = *connect;
    } else {
        json launch;
        std::string command = o.tool ? *o.tool : get_string(tool, "command", where);
        if (command.empty())
            throw package_error("no tool to launch: give --tool PATH, or \"tool\": {\"command\": ...} or "
                                "{\"connect\": \"tcp:host:port\"} in the variable list");
        std::vector<std::string> argv;
        if (o.bundle_tool) {
            const fs::path src = fs::absolute(command);
            if (!fs::is_regular_file(src))
                throw package_error("--bundle-tool: " + src.string() + " is not a file (build the tool first)");
            const fs::path dst = out_dir / "resources" / src.filename();
            fs::create_directories(dst.parent_path());
            fs::copy_file(src, dst, fs::copy_options::overwrite_existing);
            fs::permissions(dst, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                     fs::perms::others_read | fs::perms::others_exec);
            argv.push_back("${FMU_RESOURCES}/" + src.filename().string());
        } else if (command.find('/') != std::string::npos) {
            argv.push_back(fs::absolute(command).lexically_normal().string()); // works from any directory
        } else {
            argv.push_back(command); // a bare name is searched in PATH at launch
        }
        std::vector<std::string> args;
        if (tool.contains("args")) {
            if (!tool["args"].is_array()) throw package_error(where + ": \"args\" must be an array of strings");
            for (const auto& a : tool["args"]) {
                if (!a.is_string()) throw package_error(where + ": \"args\" must be an array of strings");
                args.push_back(a.get<std::string>());
            }
        } else {
            args = default_tool_args;
        }
        args.insert(args.end(), o.args.begin(), o.args.end());
        argv.insert(argv.end(), args.begin(), args.end());
        launch["command"] = argv;
        json env = json::object();
        if (tool.contains("env")) {
            if (!tool["env"].is_object()) throw package_error(where + ": \"env\" must be an object of strings");
            for (const auto& [k, v] : tool["env"].items()) {
                if (!v.is_string()) throw package_error(where + ": env " + k + " must be a string");
                env[k] = v;
            }
        }
        for (const auto& kv : o.env) {
            const auto eq = kv.find('=');
            if (eq == std::string::npos || eq == 0) throw package_error("--env '" + kv + "': expected NAME=VALUE");
            env[kv.substr(0, eq)] = kv.substr(eq + 1);
        }
        if (!env.empty()) launch["env"] = env;
        std::string wd = o.working_dir ? *o.working_dir : get_string(tool, "working_dir", where);
        if (!wd.empty()) launch["working_dir"] = wd;
        std::string transport = o.transport ? *o.transport : get_string(tool, "transport", where, "unix");
        if (transport != "unix" && transport != "tcp")
            throw package_error("transport '" + transport + "' is unknown (use unix or tcp)");
        launch["transport"] = transport;
        j["launch"] = launch;
        if (o.in_process_library) {
            // The same arguments, without the endpoint an in-process tool has no use for.
            json ip_args = json::array();
            for (std::size_t k = 0; k < args.size(); ++k) {
                if (args[k] == "--fip" && k + 1 < args.size() && args[k + 1] == "${FIP_ENDPOINT}") {
                    ++k;
                    continue;
                }
                ip_args.push_back(args[k]);
            }
            json ip;
            const fs::path lib = fs::absolute(*o.in_process_library).lexically_normal();
            if (o.bundle_tool) {
                if (!fs::is_regular_file(lib))
                    throw package_error("--bundle-tool: " + lib.string() + " is not a file (build the library first)");
                fs::copy_file(lib, out_dir / "resources" / lib.filename(), fs::copy_options::overwrite_existing);
                ip["library"] = lib.filename().string(); // relative: inside the resources
            } else {
                ip["library"] = lib.string();
            }
            ip["args"] = ip_args;
            j["in_process"] = ip;
        }
    }
    if (p.timeouts.is_object()) j["timeouts"] = p.timeouts;
    return j;
}

/// Writes only when the content changes, so an unchanged list does not re-zip the FMU.
void write_if_changed(const fs::path& file, const std::string& content)
{
    {
        std::ifstream in(file, std::ios::binary);
        if (in) {
            std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            if (old == content) return;
        }
    }
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << content;
    if (!out) throw package_error(file.string() + ": cannot write");
}

const char* usage =
    "usage: fip-package --variables LIST.json --out DIR [--name NAME] [--model-identifier ID]\n"
    "                   [--tool PATH [--bundle-tool]] [--arg A]... [--env K=V]... [--transport unix|tcp]\n"
    "                   [--working-dir DIR] [--connect ENDPOINT] [--in-process LIBRARY] [--print-guid]\n"
    "Writes DIR/modelDescription.xml and DIR/resources/fip.json of a FIP tool-coupling FMU (docs/fip.md).\n"
    "  --name NAME      the model name (default: the list's \"name\"); also the default model identifier\n"
    "  --tool PATH      the tool executable (overrides the list's tool.command; stored as an absolute path)\n"
    "  --bundle-tool    copy the tool into DIR/resources/ and start it from there (a movable .fmu)\n"
    "  --arg A          append A to the tool's arguments (${FIP_ENDPOINT}, ${FMU_RESOURCES} are substituted)\n"
    "  --env K=V        set K in the tool's environment\n"
    "  --connect EP     couple to a running tool at EP (tcp:host:port or unix:/path) instead of launching one\n"
    "  --in-process LIBRARY  the tool also built as an in-process library (ADAS_FIP_TOOL_MODULE): the adapter\n"
    "                   loads it into the importer's process unless FIP_TRANSPORT=unix|tcp or FIP_ISOLATE ask\n"
    "                   for a process\n";

} // namespace

int main(int argc, char** argv)
{
    try {
        std::optional<fs::path> list, out;
        std::optional<std::string> name, model_identifier;
        launch_options o;
        bool print_guid = false;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            auto value = [&]() -> std::string {
                if (i + 1 >= argc) throw package_error(a + " needs a value\n" + usage);
                return argv[++i];
            };
            if (a == "--variables") list = value();
            else if (a == "--out") out = value();
            else if (a == "--name") name = value();
            else if (a == "--model-identifier") model_identifier = value();
            else if (a == "--tool") o.tool = value();
            else if (a == "--bundle-tool") o.bundle_tool = true;
            else if (a == "--arg") o.args.push_back(value());
            else if (a == "--env") o.env.push_back(value());
            else if (a == "--transport") o.transport = value();
            else if (a == "--working-dir") o.working_dir = value();
            else if (a == "--connect") o.connect = value();
            else if (a == "--in-process") o.in_process_library = value();
            else if (a == "--print-guid") print_guid = true;
            else if (a == "--help" || a == "-h") {
                std::cout << usage;
                return 0;
            } else throw package_error("unknown argument '" + a + "'\n" + usage);
        }
        if (!list || !out) throw package_error(std::string("--variables and --out are required\n") + usage);
        const package_spec p = load_list(*list, name, model_identifier);
        const std::string guid = uuid_v5(p.canonical);
        write_if_changed(*out / "modelDescription.xml", model_description_xml(p, guid));
        write_if_changed(*out / "resources" / "fip.json", fip_json(p, guid, o, *out).dump(2) + "\n");
        if (print_guid) std::cout << guid << "\n";
        return 0;
    } catch (const package_error& e) {
        std::cerr << "fip-package: " << e.what() << "\n";
    } catch (const std::exception& e) {
        std::cerr << "fip-package: " << e.what() << "\n";
    }
    return 1;
}
