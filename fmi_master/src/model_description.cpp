#include "adas/fmi/model_description.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/core/line_index.h"

namespace adas::fmi {

std::string_view to_string(var_type t)
{
    switch (t) {
    case var_type::real: return "Real";
    case var_type::integer: return "Integer";
    case var_type::boolean: return "Boolean";
    case var_type::string: return "String";
    case var_type::enumeration: return "Enumeration";
    }
    return "?";
}

std::string_view to_string(causality c)
{
    switch (c) {
    case causality::parameter: return "parameter";
    case causality::calculated_parameter: return "calculatedParameter";
    case causality::input: return "input";
    case causality::output: return "output";
    case causality::local: return "local";
    case causality::independent: return "independent";
    }
    return "?";
}

std::string_view to_string(variability v)
{
    switch (v) {
    case variability::constant: return "constant";
    case variability::fixed: return "fixed";
    case variability::tunable: return "tunable";
    case variability::discrete: return "discrete";
    case variability::continuous: return "continuous";
    }
    return "?";
}

std::string_view to_string(initial_kind i)
{
    switch (i) {
    case initial_kind::unset: return "unset";
    case initial_kind::exact: return "exact";
    case initial_kind::approx: return "approx";
    case initial_kind::calculated: return "calculated";
    }
    return "?";
}

const scalar_variable* model_description::find(std::string_view name) const
{
    for (const auto& v : variables)
        if (v.name == name) return &v;
    return nullptr;
}

namespace {

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

/// Strict number parsing: the whole text (surrounding blanks allowed, as xs:double/xs:int collapse them).
std::string_view trim(std::string_view s)
{
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

std::optional<double> to_double(std::string_view text)
{
    std::string s(trim(text));
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(s.c_str(), &end);
    if (*end != '\0' || errno == ERANGE) return std::nullopt;
    return v;
}

std::optional<long long> to_integer(std::string_view text, long long min, long long max)
{
    std::string s(trim(text));
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(s.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE || v < min || v > max) return std::nullopt;
    return v;
}

bool is_c_identifier(std::string_view s)
{
    if (s.empty() || std::isdigit(static_cast<unsigned char>(s.front()))) return false;
    return std::all_of(s.begin(), s.end(),
                       [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

/// The rows of the FMI 2.0 causality × variability table that are legal, named by the standard's letters:
/// A constant output/local, B fixed/tunable parameter, C fixed/tunable calculatedParameter/local,
/// D discrete/continuous input, E discrete/continuous output/local, F continuous independent.
/// Returns 0 for an illegal combination.
char combination_case(causality c, variability v)
{
    switch (v) {
    case variability::constant:
        return (c == causality::output || c == causality::local) ? 'A' : 0;
    case variability::fixed:
    case variability::tunable:
        if (c == causality::parameter) return 'B';
        if (c == causality::calculated_parameter || c == causality::local) return 'C';
        return 0;
    case variability::discrete:
    case variability::continuous:
        if (c == causality::input) return 'D';
        if (c == causality::output || c == causality::local) return 'E';
        if (c == causality::independent && v == variability::continuous) return 'F';
        return 0;
    }
    return 0;
}

/// What variability a causality may have, for the message of an illegal combination.
const char* legal_variabilities(causality c)
{
    switch (c) {
    case causality::parameter: return "a parameter is fixed or tunable";
    case causality::calculated_parameter: return "a calculatedParameter is fixed or tunable";
    case causality::input: return "an input is discrete or continuous";
    case causality::output: return "an output is constant, discrete or continuous";
    case causality::local: return "a local may have any variability";
    case causality::independent: return "the independent variable is continuous";
    }
    return "?";
}

/// Parser state: the source name and line index for messages.
class parser {
public:
    parser(std::string_view xml, std::string source) : xml_(xml), lines_(xml), source_(std::move(source)) {}

    model_description run();

private:
    int line(pugi::xml_node n) const { return n ? lines_.line_of(n.offset_debug()) : 0; }
    [[noreturn]] void fail(pugi::xml_node n, const std::string& message) const
    {
        throw error(at_location(source_, line(n), message));
    }
    [[noreturn]] void fail_at(int line_no, const std::string& message) const
    {
        throw error(at_location(source_, line_no, message));
    }

    bool flag(pugi::xml_node n, const char* attr);
    std::optional<double> real_attr(pugi::xml_node n, const char* attr);
    void parse_variables(pugi::xml_node root, model_description& md);
    scalar_variable parse_variable(pugi::xml_node sv, std::size_t index);
    void check_aliases(const model_description& md);
    void parse_model_structure(pugi::xml_node root, model_description& md);

    std::string_view xml_;
    line_index lines_;
    std::string source_;
    std::map<std::string, pugi::xml_node, std::less<>> simple_types_; ///< TypeDefinitions: name → its type element
};

bool parser::flag(pugi::xml_node n, const char* attr)
{
    pugi::xml_attribute a = n.attribute(attr);
    if (!a) return false;
    std::string_view v = trim(a.value());
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    fail(n, std::string(attr) + "=" + in_quotes(a.value()) + " is not a boolean (write true or false)");
}

std::optional<double> parser::real_attr(pugi::xml_node n, const char* attr)
{
    pugi::xml_attribute a = n.attribute(attr);
    if (!a) return std::nullopt;
    auto v = to_double(a.value());
    if (!v) fail(n, std::string(n.name()) + " " + attr + "=" + in_quotes(a.value()) + " is not a number (write e.g. 0.01)");
    return v;
}

model_description parser::run()
{
    pugi::xml_document doc;
    pugi::xml_parse_result result = doc.load_buffer(xml_.data(), xml_.size());
    if (!result)
        fail_at(lines_.line_of(result.offset),
                std::string("invalid XML: ") + result.description() + " (fix the XML syntax)");

    pugi::xml_node root = doc.document_element();
    if (std::strcmp(root.name(), "fmiModelDescription") != 0)
        fail(root, "root element is <" + std::string(root.name()) +
                       ">, expected <fmiModelDescription> (is this an FMI modelDescription.xml?)");

    model_description md;
    md.source = source_;
    pugi::xml_attribute version = root.attribute("fmiVersion");
    if (!version)
        fail(root, "fmiModelDescription has no fmiVersion attribute (an FMI 2.0 FMU has fmiVersion=\"2.0\")");
    md.fmi_version = version.value();
    if (!(md.fmi_version == "2.0" || md.fmi_version.starts_with("2.0.")))
        fail(root, "fmiVersion=" + in_quotes(md.fmi_version) +
                       " is not supported (adas-cosim imports FMI 2.0 FMUs; export the model as FMI 2.0)");

    pugi::xml_attribute guid = root.attribute("guid");
    md.guid = trim(guid.value());
    if (md.guid.empty())
        fail(root, "fmiModelDescription has no guid (the exporting tool must set guid to the binary's GUID)");
    pugi::xml_attribute model_name = root.attribute("modelName");
    if (!model_name)
        fail(root, "fmiModelDescription has no modelName attribute (add modelName=\"...\")");
    md.model_name = model_name.value();
    md.description = root.attribute("description").value();
    md.generation_tool = root.attribute("generationTool").value();

    pugi::xml_node cs = root.child("CoSimulation");
    if (!cs) {
        if (root.child("ModelExchange"))
            fail(root, "not a co-simulation FMU: it has only a ModelExchange element (adas-cosim runs FMI 2.0 "
                       "co-simulation FMUs; export the model for co-simulation)");
        fail(root, "no CoSimulation element (adas-cosim runs FMI 2.0 co-simulation FMUs; export the model for "
                   "co-simulation)");
    }
    md.model_identifier = cs.attribute("modelIdentifier").value();
    if (md.model_identifier.empty())
        fail(cs, "CoSimulation has no modelIdentifier (it names binaries/linux64/<modelIdentifier>.so)");
    if (!is_c_identifier(md.model_identifier))
        fail(cs, "modelIdentifier " + in_quotes(md.model_identifier) +
                     " is not a valid C identifier (FMI 2.0 requires one; it names the binary)");
    md.can_handle_variable_step = flag(cs, "canHandleVariableCommunicationStepSize");
    md.can_be_instantiated_only_once = flag(cs, "canBeInstantiatedOnlyOncePerProcess");
    md.can_get_and_set_state = flag(cs, "canGetAndSetFMUstate");
    md.can_serialize_state = flag(cs, "canSerializeFMUstate");
    md.can_run_asynchronously = flag(cs, "canRunAsynchronuously"); // sic: the standard's spelling
    md.can_interpolate_inputs = flag(cs, "canInterpolateInputs");
    md.needs_execution_tool = flag(cs, "needsExecutionTool");

    if (pugi::xml_node de = root.child("DefaultExperiment")) {
        md.default_start = real_attr(de, "startTime");
        md.default_stop = real_attr(de, "stopTime");
        md.default_tolerance = real_attr(de, "tolerance");
        md.default_step = real_attr(de, "stepSize");
    }

    parse_variables(root, md);
    check_aliases(md);
    parse_model_structure(root, md);
    return md;
}

void parser::parse_variables(pugi::xml_node root, model_description& md)
{
    for (pugi::xml_node st : root.child("TypeDefinitions").children("SimpleType"))
        simple_types_[st.attribute("name").value()] = st.first_child();
    pugi::xml_node mv = root.child("ModelVariables");
    if (!mv) return; // an FMU without variables is odd but legal
    std::map<std::string, int, std::less<>> names; // name → line of its first declaration
    for (pugi::xml_node sv : mv.children("ScalarVariable")) {
        scalar_variable v = parse_variable(sv, md.variables.size() + 1);
        auto [it, inserted] = names.emplace(v.name, v.line);
        if (!inserted)
            fail(sv, "variable " + in_quotes(v.name) + " is declared twice (first at line " +
                         std::to_string(it->second) + "; variable names must be unique)");
        md.variables.push_back(std::move(v));
    }
}

scalar_variable parser::parse_variable(pugi::xml_node sv, std::size_t index)
{
    scalar_variable v;
    v.line = line(sv);
    v.name = sv.attribute("name").value();
    if (v.name.empty())
        fail(sv, "ScalarVariable #" + std::to_string(index) + " has no name (add name=\"...\")");
    const std::string var = "variable " + in_quotes(v.name);

    pugi::xml_attribute vr = sv.attribute("valueReference");
    if (!vr) fail(sv, var + " has no valueReference (add valueReference=\"<unsigned integer>\")");
    auto vr_value = to_integer(vr.value(), 0, 0xFFFFFFFFLL);
    if (!vr_value)
        fail(sv, var + ": valueReference=" + in_quotes(vr.value()) + " is not an unsigned 32-bit integer");
    v.vr = static_cast<fmi2ValueReference>(*vr_value);
    v.description = sv.attribute("description").value();

    if (pugi::xml_attribute a = sv.attribute("causality")) {
        static const std::pair<const char*, causality> table[] = {
            {"parameter", causality::parameter}, {"calculatedParameter", causality::calculated_parameter},
            {"input", causality::input},         {"output", causality::output},
            {"local", causality::local},         {"independent", causality::independent}};
        auto it = std::find_if(std::begin(table), std::end(table),
                               [&](const auto& e) { return std::strcmp(e.first, a.value()) == 0; });
        if (it == std::end(table))
            fail(sv, var + ": causality=" + in_quotes(a.value()) +
                         " is unknown (use parameter, calculatedParameter, input, output, local or independent)");
        v.causality_ = it->second;
    }
    bool variability_given = false;
    if (pugi::xml_attribute a = sv.attribute("variability")) {
        static const std::pair<const char*, variability> table[] = {{"constant", variability::constant},
                                                                     {"fixed", variability::fixed},
                                                                     {"tunable", variability::tunable},
                                                                     {"discrete", variability::discrete},
                                                                     {"continuous", variability::continuous}};
        auto it = std::find_if(std::begin(table), std::end(table),
                               [&](const auto& e) { return std::strcmp(e.first, a.value()) == 0; });
        if (it == std::end(table))
            fail(sv, var + ": variability=" + in_quotes(a.value()) +
                         " is unknown (use constant, fixed, tunable, discrete or continuous)");
        v.variability_ = it->second;
        variability_given = true;
    }
    if (pugi::xml_attribute a = sv.attribute("initial")) {
        std::string_view s = a.value();
        if (s == "exact") v.initial = initial_kind::exact;
        else if (s == "approx") v.initial = initial_kind::approx;
        else if (s == "calculated") v.initial = initial_kind::calculated;
        else fail(sv, var + ": initial=" + in_quotes(s) + " is unknown (use exact, approx or calculated)");
    }

    // Exactly one type element; Annotations may follow it.
    pugi::xml_node type_node;
    for (pugi::xml_node child : sv.children()) {
        if (child.type() != pugi::node_element) continue;
        std::string_view n = child.name();
        var_type t;
        if (n == "Real") t = var_type::real;
        else if (n == "Integer") t = var_type::integer;
        else if (n == "Boolean") t = var_type::boolean;
        else if (n == "String") t = var_type::string;
        else if (n == "Enumeration") t = var_type::enumeration;
        else if (n == "Annotations") continue;
        else fail(child, var + ": unexpected element <" + std::string(n) +
                             "> (a ScalarVariable holds one of Real, Integer, Boolean, String, Enumeration)");
        if (type_node)
            fail(child, var + " has more than one type element (<" + type_node.name() + "> and <" +
                            std::string(n) + ">; keep exactly one)");
        type_node = child;
        v.type = t;
    }
    if (!type_node)
        fail(sv, var + " has no type element (add one of <Real/>, <Integer/>, <Boolean/>, <String/>, "
                       "<Enumeration/>)");
    if (pugi::xml_attribute a = type_node.attribute("start")) v.start = a.value();
    v.unit = type_node.attribute("unit").value();
    v.declared_type = type_node.attribute("declaredType").value();
    if (v.type == var_type::real || v.type == var_type::integer || v.type == var_type::enumeration)
        for (auto [name, bound] : {std::pair{"min", &v.min}, std::pair{"max", &v.max}}) {
            // The variable's own bound, else its declaredType's (FMI 2.0: attributes default to the type's).
            pugi::xml_node from = type_node;
            pugi::xml_attribute a = type_node.attribute(name);
            if (!a)
                if (const auto t = simple_types_.find(type_node.attribute("declaredType").value()); t != simple_types_.end())
                    a = (from = t->second).attribute(name);
            if (!a) continue;
            *bound = to_double(a.value());
            if (!*bound) fail(from, var + ": " + name + "=" + in_quotes(a.value()) + " is not a number");
        }

    const std::string combo_plain = "causality=\"" + std::string(to_string(v.causality_)) +
                                    "\" with variability=\"" + std::string(to_string(v.variability_)) + "\"";
    const std::string combo = combo_plain + (variability_given ? "" : " (the default)");

    // Only Real variables change continuously; everything else changes at events/communication points.
    if (v.variability_ == variability::continuous && v.type != var_type::real)
        fail(sv, var + " is " + std::string(to_string(v.type)) + " with variability=\"continuous\"" +
                     (variability_given ? "" : " (the default)") +
                     ", but only Real variables can be continuous (set variability=\"discrete\")");

    char row = combination_case(v.causality_, v.variability_);
    if (row == 0)
        fail(sv, var + ": " + combo + " is not allowed by FMI 2.0 (" + legal_variabilities(v.causality_) + ")");

    // The `initial` attribute: allowed values and default per row of the table.
    const initial_kind given = v.initial;
    auto refuse_initial = [&](const char* allowed) {
        fail(sv, var + ": initial=\"" + std::string(to_string(given)) + "\" is not allowed for " + combo + " (" +
                     allowed + ")");
    };
    switch (row) {
    case 'A':
    case 'B':
        if (given != initial_kind::unset && given != initial_kind::exact) refuse_initial("only initial=\"exact\"");
        v.initial = initial_kind::exact;
        break;
    case 'C':
        if (given == initial_kind::exact) refuse_initial("use approx or calculated");
        if (given == initial_kind::unset) v.initial = initial_kind::calculated;
        break;
    case 'D':
        if (given != initial_kind::unset) refuse_initial("an input has no initial attribute; remove it");
        v.initial = initial_kind::exact; // an input's start is the value it has until it is set
        break;
    case 'E':
        if (given == initial_kind::unset) v.initial = initial_kind::calculated;
        break;
    case 'F':
        if (given != initial_kind::unset) refuse_initial("the independent variable has no initial attribute");
        v.initial = initial_kind::calculated; // computed by the environment: never has a start
        break;
    }

    // Start values: required or forbidden by causality and the effective initial.
    if (v.causality_ == causality::independent && v.start)
        fail(type_node, var + ": the independent variable must not have a start value (remove start)");
    if (v.causality_ == causality::input && !v.start)
        fail(sv, var + ": an input needs a start value (add start=\"...\" to <" + type_node.name() + ">)");
    if (v.causality_ == causality::parameter && !v.start)
        fail(sv, var + ": a parameter needs a start value (add start=\"...\" to <" + type_node.name() + ">)");
    if ((v.initial == initial_kind::exact || v.initial == initial_kind::approx) && !v.start)
        fail(sv, var + ": initial=\"" + std::string(to_string(v.initial)) + "\" needs a start value (add start=\"...\" to <" +
                     type_node.name() + ">)");
    if (v.initial == initial_kind::calculated && v.start)
        fail(type_node, var + " has a start value but initial is \"calculated\"" +
                            (given == initial_kind::unset ? ", the default for " + combo_plain : "") +
                            " (remove start, or set initial=\"exact\" or \"approx\")");

    if (v.start) {
        const std::string& s = *v.start;
        switch (v.type) {
        case var_type::real:
            if (!to_double(s)) fail(type_node, var + ": start=" + in_quotes(s) + " is not a number");
            break;
        case var_type::integer:
        case var_type::enumeration:
            if (!to_integer(s, INT32_MIN, INT32_MAX))
                fail(type_node, var + ": start=" + in_quotes(s) + " is not a 32-bit integer");
            break;
        case var_type::boolean:
            if (s != "true" && s != "false" && s != "1" && s != "0")
                fail(type_node, var + ": start=" + in_quotes(s) + " is not a Boolean (write true or false)");
            break;
        case var_type::string: break;
        }
    }
    return v;
}

void parser::check_aliases(const model_description& md)
{
    // Value references are per base type; Enumeration travels as fmi2Integer, so it shares Integer's space.
    std::map<std::pair<var_type, fmi2ValueReference>, std::vector<std::size_t>> by_vr;
    for (std::size_t i = 0; i < md.variables.size(); ++i) {
        const auto& v = md.variables[i];
        by_vr[{transport_type(v.type), v.vr}].push_back(i);
    }
    for (const auto& [key, members] : by_vr) {
        if (members.size() < 2) continue;
        // An alias set is legal when it holds at most one parameter or input (the variable that can be set),
        // no independent variable, and at most one (non-constant) start value: otherwise the FMU's value behind
        // the reference would be ambiguous.
        const scalar_variable* settable = nullptr;
        const scalar_variable* with_start = nullptr;
        for (std::size_t i : members) {
            const auto& v = md.variables[i];
            const auto& other = md.variables[i == members.front() ? members[1] : members.front()];
            const std::string clash = "variable " + in_quotes(v.name) + " has valueReference " + std::to_string(v.vr) +
                                      ", shared with " + std::string(to_string(key.first)) + " variable " +
                                      in_quotes(other.name) + " (line " + std::to_string(other.line) + ")";
            const char* fix = "; give it its own valueReference";
            if (v.causality_ == causality::independent)
                fail_at(v.line, clash + ": the independent variable cannot be an alias" + fix);
            if (v.causality_ == causality::parameter || v.causality_ == causality::input) {
                if (settable)
                    fail_at(v.line, clash + ": an alias set may hold at most one parameter or input (" +
                                        in_quotes(settable->name) + " is one)" + fix);
                settable = &v;
            }
            if (v.start && v.variability_ != variability::constant) {
                if (with_start)
                    fail_at(v.line, clash + ": at most one alias may have a start value (" +
                                        in_quotes(with_start->name) + " has one)" + fix);
                with_start = &v;
            }
        }
    }
}

void parser::parse_model_structure(pugi::xml_node root, model_description& md)
{
    pugi::xml_node ms = root.child("ModelStructure");
    std::set<unsigned> listed;
    if (pugi::xml_node outputs = ms.child("Outputs")) {
        for (pugi::xml_node u : outputs.children("Unknown")) {
            pugi::xml_attribute a = u.attribute("index");
            auto index = to_integer(a.value(), 1, static_cast<long long>(md.variables.size()));
            if (!a || !index)
                fail(u, "ModelStructure/Outputs/Unknown index=" + in_quotes(a.value()) +
                            " is not a variable index (1-based, 1.." + std::to_string(md.variables.size()) +
                            " in ModelVariables order)");
            const auto& v = md.variables[*index - 1];
            if (v.causality_ != causality::output)
                fail(u, "ModelStructure/Outputs/Unknown index=\"" + std::to_string(*index) + "\" refers to " +
                            in_quotes(v.name) + ", whose causality is " + std::string(to_string(v.causality_)) +
                            " (only outputs are listed here; check the index)");
            if (!listed.insert(static_cast<unsigned>(*index)).second)
                fail(u, "ModelStructure/Outputs lists " + in_quotes(v.name) + " (index " + std::to_string(*index) +
                            ") twice");
            md.outputs.push_back(static_cast<unsigned>(*index));
        }
    }
    for (std::size_t i = 0; i < md.variables.size(); ++i) {
        const auto& v = md.variables[i];
        if (v.causality_ == causality::output && !listed.count(static_cast<unsigned>(i + 1)))
            fail_at(v.line, "output variable " + in_quotes(v.name) +
                                " is not listed in ModelStructure/Outputs (add <Unknown index=\"" +
                                std::to_string(i + 1) + "\"/>)");
    }
}

} // namespace

model_description parse_model_description_text(std::string_view xml, const std::string& source)
{
    return parser(xml, source).run();
}

model_description parse_model_description(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw error(file.string() + ": cannot read (" + std::strerror(errno) + ")");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw error(file.string() + ": read error");
    return parse_model_description_text(text.str(), file.string());
}

} // namespace adas::fmi
