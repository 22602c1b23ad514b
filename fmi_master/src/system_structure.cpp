#include "adas/ssp/system_structure.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/core/line_index.h"

namespace adas::ssp {

namespace fs = std::filesystem;

namespace {

constexpr const char* fmu_component_type = "application/x-fmu-sharedlibrary";
constexpr const char* parameter_set_type = "application/x-ssp-parameter-set";
constexpr const char* master_annotation = "org.adas-cosim.master";
constexpr const char* component_annotation = "org.adas-cosim.component";

/// The element name without its namespace prefix: SSP files may bind any prefix to the SSP namespaces.
std::string_view local_name(const pugi::xml_node& n)
{
    std::string_view name = n.name();
    auto colon = name.find(':');
    return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

/// First child element with the given local name (or an empty node).
pugi::xml_node child(const pugi::xml_node& parent, std::string_view local)
{
    for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling())
        if (c.type() == pugi::node_element && local_name(c) == local) return c;
    return {};
}

/// All child elements with the given local name, in document order.
std::vector<pugi::xml_node> children(const pugi::xml_node& parent, std::string_view local)
{
    std::vector<pugi::xml_node> out;
    for (pugi::xml_node c = parent.first_child(); c; c = c.next_sibling())
        if (c.type() == pugi::node_element && local_name(c) == local) out.push_back(c);
    return out;
}

std::string trim(std::string_view s)
{
    const char* ws = " \t\r\n";
    auto b = s.find_first_not_of(ws);
    if (b == std::string_view::npos) return {};
    auto e = s.find_last_not_of(ws);
    return std::string(s.substr(b, e - b + 1));
}

/// One XML file (.ssd or .ssv) with what error messages need: the name to show and the line of every node.
class xml_file {
public:
    /// Reads and parses `path`; `shown` is how messages name it. Throws adas::error on I/O or syntax errors.
    xml_file(const fs::path& path, std::string shown) : shown_(std::move(shown))
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw error(at_location(shown_, 0, "cannot open the file (check the path and permissions)"));
        std::ostringstream buffer;
        buffer << in.rdbuf();
        const std::string text = buffer.str();
        lines_ = line_index(text);
        pugi::xml_parse_result r = doc_.load_buffer(text.data(), text.size(), pugi::parse_default);
        if (!r)
            throw error(at_location(shown_, lines_.line_of(r.offset),
                                    std::string("malformed XML: ") + r.description() +
                                        " (fix the XML syntax at this line)"));
    }

    const std::string& name() const { return shown_; }
    pugi::xml_node root() const { return doc_.document_element(); }

    /// 1-based line of an element (0 when unknown).
    int line(const pugi::xml_node& n) const
    {
        return lines_.line_of(n.offset_debug());
    }

    /// Throws "<file>:<line>: <what> (<todo>)".
    [[noreturn]] void fail(const pugi::xml_node& n, const std::string& what, const std::string& todo) const
    {
        throw error(at_location(shown_, line(n), what + " (" + todo + ")"));
    }

    /// An attribute the element must have.
    std::string required(const pugi::xml_node& n, const char* attribute) const
    {
        pugi::xml_attribute a = n.attribute(attribute);
        if (!a)
            fail(n, "<" + std::string(n.name()) + "> has no attribute '" + attribute + "'",
                 "add " + std::string(attribute) + "=\"...\"");
        return a.value();
    }

    /// An optional attribute as a double.
    std::optional<double> number(const pugi::xml_node& n, const char* attribute) const
    {
        pugi::xml_attribute a = n.attribute(attribute);
        if (!a) return std::nullopt;
        auto v = parse_real(a.value());
        if (!v)
            fail(n, std::string(attribute) + "=\"" + a.value() + "\" is not a number",
                 "write a decimal number such as 0.5 or 1e-3");
        return v;
    }

    static std::optional<double> parse_real(std::string_view text)
    {
        std::string t = trim(text);
        double v = 0;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (t.empty() || ec != std::errc{} || end != t.data() + t.size()) return std::nullopt;
        return v;
    }

private:
    std::string shown_;
    line_index lines_{""}; ///< of the file's bytes, which offset_debug() counts into
    pugi::xml_document doc_;
};

std::optional<long long> parse_integer(std::string_view text)
{
    std::string t = trim(text);
    long long v = 0;
    auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc{} || end != t.data() + t.size()) return std::nullopt;
    return v;
}

/// SSP sources are URI references: accept plain paths and file: URIs, decode %XX escapes.
std::string uri_to_path(std::string s)
{
    if (s.rfind("file://", 0) == 0) {
        s.erase(0, 7);
        if (s.rfind("localhost/", 0) == 0) s.erase(0, 9);
    } else if (s.rfind("file:", 0) == 0) {
        s.erase(0, 5);
    }
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
            out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

/// Where a component's FMU is: relative to the .ssd, else by file name in $ADAS_FMU_PATH, else the .ssd-relative
/// path as it is (importing it then reports the missing file).
fs::path resolve_component_source(const fs::path& ssd_dir, const std::string& source)
{
    fs::path p = uri_to_path(source);
    if (p.is_relative()) p = ssd_dir / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (fs::exists(p, ec)) return p;
    if (const char* search = std::getenv("ADAS_FMU_PATH")) {
        std::string dirs = search;
        std::size_t begin = 0;
        while (begin <= dirs.size()) {
            std::size_t end = dirs.find(':', begin);
            if (end == std::string::npos) end = dirs.size();
            std::string dir = dirs.substr(begin, end - begin);
            if (!dir.empty()) {
                fs::path candidate = fs::absolute(fs::path(dir) / p.filename(), ec).lexically_normal();
                if (!ec && fs::exists(candidate, ec)) return candidate;
            }
            begin = end + 1;
        }
    }
    return p;
}

std::optional<connector_kind> parse_kind(std::string_view s)
{
    if (s == "input") return connector_kind::input;
    if (s == "output") return connector_kind::output;
    if (s == "parameter") return connector_kind::parameter;
    if (s == "calculatedParameter") return connector_kind::calculated_parameter;
    if (s == "inout") return connector_kind::inout;
    return std::nullopt;
}

std::optional<value_type> parse_type(std::string_view local)
{
    if (local == "Real") return value_type::real;
    if (local == "Integer") return value_type::integer;
    if (local == "Boolean") return value_type::boolean;
    if (local == "String") return value_type::string;
    if (local == "Enumeration") return value_type::enumeration;
    return std::nullopt;
}

/// The first SSC/SSV type element (Real, Integer, ...) among the children of `n`.
pugi::xml_node type_element(const pugi::xml_node& n)
{
    for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling())
        if (c.type() == pugi::node_element && parse_type(local_name(c))) return c;
    return {};
}

/// Checks a parameter's textual value against its type, so that typos are reported where they were written.
void check_value(const xml_file& f, const pugi::xml_node& n, value_type type, const std::string& value)
{
    switch (type) {
    case value_type::real:
        if (!xml_file::parse_real(value))
            f.fail(n, "Real value '" + value + "' is not a number", "write a decimal number such as 2.5 or 1e-3");
        break;
    case value_type::integer: {
        auto v = parse_integer(value);
        if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
            f.fail(n, "Integer value '" + value + "' is not a 32-bit integer", "write a whole number such as 3");
        break;
    }
    case value_type::boolean: {
        std::string v = trim(value);
        if (v != "true" && v != "false" && v != "1" && v != "0")
            f.fail(n, "Boolean value '" + value + "' is not a Boolean", "write true, false, 1 or 0");
        break;
    }
    case value_type::string:
    case value_type::enumeration: break; // any text; enumeration items are checked against the FMU
    }
}

/// Reads an ssv:ParameterSet (from a .ssv or inline). With a non-empty prefix only parameters whose name starts with
/// it are taken, and the prefix is stripped (one .ssv can serve several components).
void read_parameter_set(const xml_file& f, const pugi::xml_node& set, const std::string& prefix,
                        std::vector<parameter_value>& out)
{
    for (const pugi::xml_node& parameters : children(set, "Parameters")) {
        for (const pugi::xml_node& p : children(parameters, "Parameter")) {
            std::string name = f.required(p, "name");
            pugi::xml_node t = type_element(p);
            if (!t)
                f.fail(p, "parameter '" + name + "' has no value",
                       "add a child such as <ssv:Real value=\"1.0\"/>, <ssv:Integer>, <ssv:Boolean>, <ssv:String> or "
                       "<ssv:Enumeration>");
            if (!prefix.empty()) {
                if (name.rfind(prefix, 0) != 0) continue; // for another component
                name.erase(0, prefix.size());
            }
            parameter_value v;
            v.name = name;
            v.type = *parse_type(local_name(t));
            v.value = f.required(t, "value");
            check_value(f, t, v.type, v.value);
            v.file = f.name();
            v.line = f.line(t);
            out.push_back(std::move(v));
        }
    }
}

/// Loads a .ssv file; its own errors name the .ssv and its lines.
void read_ssv(const fs::path& path, const std::string& shown, const std::string& prefix,
              std::vector<parameter_value>& out)
{
    xml_file f(path, shown);
    pugi::xml_node root = f.root();
    if (local_name(root) != "ParameterSet")
        f.fail(root, "root element is <" + std::string(root.name()) + ">, not <ssv:ParameterSet>",
               "is this an SSP 1.0 parameter values file?");
    read_parameter_set(f, root, prefix, out);
}

/// The single element inside an ssc:Annotation of our `type`, or an empty node when no such annotation exists.
pugi::xml_node our_annotation(const xml_file& f, const pugi::xml_node& owner, const char* type,
                              std::string_view element)
{
    for (const pugi::xml_node& annotations : children(owner, "Annotations")) {
        for (const pugi::xml_node& a : children(annotations, "Annotation")) {
            if (f.required(a, "type") != type) continue;
            pugi::xml_node e = child(a, element);
            if (!e)
                f.fail(a, "annotation " + std::string(type) + " has no <adas:" + std::string(element) + "> element",
                       "write <adas:" + std::string(element) + " .../> inside the annotation");
            return e;
        }
    }
    return {};
}

/// Parses one ssd:Component.
component read_component(const xml_file& f, const pugi::xml_node& e, const fs::path& ssd_dir)
{
    component c;
    c.name = f.required(e, "name");
    c.line = f.line(e);
    if (pugi::xml_attribute type = e.attribute("type"); type && std::string_view(type.value()) != fmu_component_type)
        f.fail(e, "component '" + c.name + "' has type '" + type.value() + "'",
               "only FMUs are supported: type=\"" + std::string(fmu_component_type) + "\" or no type");
    c.source = resolve_component_source(ssd_dir, f.required(e, "source"));

    std::map<std::string, int> connector_lines;
    for (const pugi::xml_node& list : children(e, "Connectors")) {
        for (const pugi::xml_node& n : children(list, "Connector")) {
            connector k;
            k.name = f.required(n, "name");
            k.line = f.line(n);
            std::string kind = f.required(n, "kind");
            auto parsed = parse_kind(kind);
            if (!parsed)
                f.fail(n, "connector '" + k.name + "' has unknown kind '" + kind + "'",
                       "use input, output, parameter, calculatedParameter or inout");
            k.kind = *parsed;
            if (pugi::xml_node t = type_element(n)) k.type = parse_type(local_name(t));
            auto [it, fresh] = connector_lines.emplace(k.name, k.line);
            if (!fresh)
                f.fail(n,
                       "duplicate connector '" + k.name + "' in component '" + c.name + "' (first on line " +
                           std::to_string(it->second) + ")",
                       "give every connector of a component a unique name");
            c.connectors.push_back(std::move(k));
        }
    }

    for (const pugi::xml_node& list : children(e, "ParameterBindings")) {
        for (const pugi::xml_node& b : children(list, "ParameterBinding")) {
            if (pugi::xml_attribute t = b.attribute("type"); t && std::string_view(t.value()) != parameter_set_type)
                f.fail(b, "parameter binding of type '" + std::string(t.value()) + "'",
                       "only SSV parameter sets are supported: type=\"" + std::string(parameter_set_type) +
                           "\" or no type");
            if (pugi::xml_attribute base = b.attribute("sourceBase"); base && std::string_view(base.value()) != "SSD")
                f.fail(b, "sourceBase=\"" + std::string(base.value()) + "\" is not supported",
                       "place the .ssv next to the .ssd and omit sourceBase");
            std::string prefix = b.attribute("prefix").value();
            pugi::xml_node inline_values = child(b, "ParameterValues");
            pugi::xml_attribute source = b.attribute("source");
            if (source && inline_values)
                f.fail(b, "parameter binding has both a source and inline <ssd:ParameterValues>", "use one of them");
            if (source) {
                fs::path given = uri_to_path(source.value());
                fs::path path = given.is_relative() ? ssd_dir / given : given;
                std::string shown = given.is_relative()
                                        ? (fs::path(f.name()).parent_path() / given).lexically_normal().string()
                                        : given.string();
                std::error_code ec;
                if (!fs::is_regular_file(path, ec))
                    f.fail(b, "parameter file '" + std::string(source.value()) + "' not found (looked for " +
                                  path.lexically_normal().string() + ")",
                           "check the source attribute; it is relative to the .ssd");
                read_ssv(path, shown, prefix, c.parameters);
            } else if (inline_values) {
                pugi::xml_node set = child(inline_values, "ParameterSet");
                if (!set)
                    f.fail(inline_values, "<" + std::string(inline_values.name()) + "> has no <ssv:ParameterSet>",
                           "put the parameters in <ssv:ParameterSet><ssv:Parameters>...");
                read_parameter_set(f, set, prefix, c.parameters);
            } else {
                f.fail(b, "parameter binding has neither a source nor inline <ssd:ParameterValues>",
                       "add source=\"file.ssv\" or an inline <ssd:ParameterValues>");
            }
        }
    }

    if (pugi::xml_node a = our_annotation(f, e, component_annotation, "Component")) {
        std::string text = f.required(a, "stepMultiple");
        auto m = parse_integer(text);
        if (!m || *m < 1 || *m > std::numeric_limits<int>::max())
            f.fail(a, "stepMultiple=\"" + text + "\" of component '" + c.name + "' is not an integer >= 1",
                   "write the number of base steps per step of this component, e.g. stepMultiple=\"10\"");
        c.step_multiple = static_cast<int>(*m);
    }
    return c;
}

/// Reads the master annotation and the start/stop time of ssd:DefaultExperiment.
void read_default_experiment(const xml_file& f, const pugi::xml_node& e, system_structure& s)
{
    s.start_time = f.number(e, "startTime");
    s.stop_time = f.number(e, "stopTime");
    if (s.start_time && s.stop_time && *s.stop_time < *s.start_time)
        f.fail(e, "stopTime " + std::to_string(*s.stop_time) + " is before startTime " + std::to_string(*s.start_time),
               "make stopTime >= startTime");
    if (pugi::xml_node m = our_annotation(f, e, master_annotation, "Master")) {
        std::string text = f.required(m, "baseStep");
        sim_duration step{};
        try {
            step = parse_duration(text);
        } catch (const error& x) {
            f.fail(m, std::string("baseStep: ") + x.what(), "write seconds such as 0.002 or a unit such as 2ms");
        }
        if (step.count() <= 0)
            f.fail(m, "baseStep=\"" + text + "\" is not positive", "write seconds such as 0.002 or a unit such as 2ms");
        s.base_step = step;
        std::istringstream record(m.attribute("record").value());
        for (std::string pattern; record >> pattern;) s.record.push_back(pattern);
    }
}

/// Checks one end of a connection; returns the declared connector or nullptr when the component declares none.
const connector* check_endpoint(const xml_file& f, const pugi::xml_node& n, const system_structure& s,
                                const std::string& element, const std::string& name, const char* attribute)
{
    const component* c = s.find(element);
    if (!c)
        f.fail(n, "connection refers to unknown component '" + element + "' in " + attribute,
               "declare it in <ssd:Elements> or fix the name");
    if (c->connectors.empty()) return nullptr; // undeclared: checked against the FMU's variables later
    for (const connector& k : c->connectors)
        if (k.name == name) return &k;
    std::string declared;
    for (const connector& k : c->connectors) declared += (declared.empty() ? "" : ", ") + k.name;
    f.fail(n, "component '" + element + "' has no connector '" + name + "'",
           "declare it in the component's <ssd:Connectors> or use one of: " + declared);
}

std::vector<connection> read_connections(const xml_file& f, const pugi::xml_node& system, const system_structure& s)
{
    std::vector<connection> out;
    std::map<std::pair<std::string, std::string>, int> driven; // end connector -> line of its connection
    for (const pugi::xml_node& list : children(system, "Connections")) {
        for (const pugi::xml_node& n : children(list, "Connection")) {
            connection c;
            c.line = f.line(n);
            for (const char* a : {"startElement", "endElement"})
                if (!n.attribute(a))
                    f.fail(n, "<" + std::string(n.name()) + "> has no attribute '" + a + "'",
                           "name a component: connections to the system's own connectors are not supported");
            c.start_element = f.required(n, "startElement");
            c.start_connector = f.required(n, "startConnector");
            c.end_element = f.required(n, "endElement");
            c.end_connector = f.required(n, "endConnector");

            const connector* from = check_endpoint(f, n, s, c.start_element, c.start_connector, "startElement");
            const connector* to = check_endpoint(f, n, s, c.end_element, c.end_connector, "endElement");
            const std::string from_name = c.start_element + "." + c.start_connector;
            const std::string to_name = c.end_element + "." + c.end_connector;
            if (from && from->kind == connector_kind::input)
                f.fail(n, "connection starts at " + from_name + ", which is an input",
                       "a connection goes from an output (or inout, parameter, calculatedParameter) to an input; "
                       "swap start and end?");
            if (to && (to->kind == connector_kind::output || to->kind == connector_kind::calculated_parameter))
                f.fail(n, "connection ends at " + to_name + ", which is an " + std::string(to_string(to->kind)),
                       "a connection ends at an input, inout or parameter; swap start and end?");
            auto [it, fresh] = driven.emplace(std::make_pair(c.end_element, c.end_connector), c.line);
            if (!fresh)
                f.fail(n, to_name + " is already the end of the connection on line " + std::to_string(it->second),
                       "an input is driven by one connection only; remove one of them");

            for (pugi::xml_node t = n.first_child(); t; t = t.next_sibling()) {
                if (t.type() != pugi::node_element) continue;
                std::string_view kind = local_name(t);
                if (kind == "LinearTransformation") {
                    linear_transformation lt;
                    lt.factor = f.number(t, "factor").value_or(1.0);
                    lt.offset = f.number(t, "offset").value_or(0.0);
                    c.transformation = lt;
                } else if (kind.ends_with("MappingTransformation")) {
                    f.fail(t, "<" + std::string(t.name()) + "> is not supported",
                           "only ssc:LinearTransformation is; map the values inside an FMU instead");
                }
            }
            out.push_back(std::move(c));
        }
    }
    return out;
}

} // namespace

const component* system_structure::find(const std::string& name) const
{
    for (const component& c : components)
        if (c.name == name) return &c;
    return nullptr;
}

system_structure load_system_structure(const fs::path& ssd)
{
    xml_file f(ssd, ssd.string());
    system_structure s;
    s.file = fs::absolute(ssd).lexically_normal();
    const fs::path dir = s.file.parent_path();

    pugi::xml_node root = f.root();
    if (local_name(root) != "SystemStructureDescription")
        f.fail(root, "root element is <" + std::string(root.name()) + ">, not <ssd:SystemStructureDescription>",
               "is this an SSP 1.0 .ssd file?");
    std::string version = f.required(root, "version");
    if (version != "1.0")
        f.fail(root, "SSP version '" + version + "' is not supported", "write an SSP 1.0 file with version=\"1.0\"");

    pugi::xml_node system = child(root, "System");
    if (!system) f.fail(root, "no <ssd:System> element", "describe the system inside <ssd:System name=\"...\">");
    s.name = f.required(system, "name");

    std::map<std::string, int> component_lines;
    if (pugi::xml_node elements = child(system, "Elements")) {
        for (pugi::xml_node e = elements.first_child(); e; e = e.next_sibling()) {
            if (e.type() != pugi::node_element) continue;
            if (local_name(e) == "System")
                f.fail(e, "nested <" + std::string(e.name()) + "> is not supported",
                       "flatten the system: list every FMU as an <ssd:Component> of the top-level system");
            if (local_name(e) != "Component") continue; // SignalDictionaryReference etc.: not needed
            component c = read_component(f, e, dir);
            auto [it, fresh] = component_lines.emplace(c.name, c.line);
            if (!fresh)
                f.fail(e, "duplicate component name '" + c.name + "' (first on line " + std::to_string(it->second) + ")",
                       "give every component a unique name");
            s.components.push_back(std::move(c));
        }
    }
    s.connections = read_connections(f, system, s);

    if (pugi::xml_node e = child(root, "DefaultExperiment")) read_default_experiment(f, e, s);
    return s;
}

std::string_view to_string(connector_kind k)
{
    switch (k) {
    case connector_kind::input: return "input";
    case connector_kind::output: return "output";
    case connector_kind::parameter: return "parameter";
    case connector_kind::calculated_parameter: return "calculatedParameter";
    case connector_kind::inout: return "inout";
    }
    return "?";
}

std::string_view to_string(value_type t)
{
    switch (t) {
    case value_type::real: return "Real";
    case value_type::integer: return "Integer";
    case value_type::boolean: return "Boolean";
    case value_type::string: return "String";
    case value_type::enumeration: return "Enumeration";
    }
    return "?";
}

} // namespace adas::ssp
