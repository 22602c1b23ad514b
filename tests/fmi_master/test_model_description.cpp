// modelDescription.xml parsing and the FMI 2.0 validation rules, each error with its line.
#include <gtest/gtest.h>

#include <string>

#include "adas/core/error.h"
#include "adas/fmi/model_description.h"

using namespace adas::fmi;

namespace {

// Layout of the generated documents, so that tests can name lines:
//   1 <?xml?>   2 <fmiModelDescription>   3 <CoSimulation>   4 <DefaultExperiment>   5 <ModelVariables>
//   6.. one ScalarVariable per line, then </ModelVariables>, <ModelStructure>, <Outputs>, one Unknown per line.
constexpr int first_variable_line = 6;

const char* default_root = R"(fmiVersion="2.0" modelName="m" guid="{1234}")";
const char* default_cs = R"(<CoSimulation modelIdentifier="m"/>)";

std::string join_lines(const std::vector<std::string>& lines)
{
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}

std::string doc(const std::vector<std::string>& variables, const std::vector<std::string>& unknowns,
                const std::string& root = default_root, const std::string& cs = default_cs,
                const std::string& experiment = "<DefaultExperiment/>")
{
    std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    xml += "<fmiModelDescription " + root + ">\n";
    xml += "  " + cs + "\n";
    xml += "  " + experiment + "\n";
    xml += "  <ModelVariables>\n";
    xml += join_lines(variables);
    xml += "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
    xml += join_lines(unknowns);
    xml += "    </Outputs>\n  </ModelStructure>\n</fmiModelDescription>\n";
    return xml;
}

// A line of ScalarVariable.
std::string var(const std::string& attrs, const std::string& type = "<Real/>")
{
    return "    <ScalarVariable " + attrs + ">" + type + "</ScalarVariable>";
}

std::string unknown(int index) { return "      <Unknown index=\"" + std::to_string(index) + "\"/>"; }

/// Expects parsing to fail with "t.xml:<line>: " and every fragment in the message.
void expect_error(const std::string& xml, int line, std::initializer_list<std::string> fragments)
{
    try {
        parse_model_description_text(xml, "t.xml");
        ADD_FAILURE() << "no error; expected one at line " << line;
    } catch (const adas::error& e) {
        const std::string msg = e.what();
        const std::string where = "t.xml:" + std::to_string(line) + ": ";
        EXPECT_EQ(msg.rfind(where, 0), 0u) << "message: " << msg << "\nexpected it to start with: " << where;
        for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "message: " << msg << "\nmissing: " << f;
    }
}

model_description parse_ok(const std::string& xml) { return parse_model_description_text(xml, "t.xml"); }

} // namespace

TEST(ModelDescription, ParsesAValidDescription)
{
    const std::string xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Gain" guid="{abc-123}" description="y = k u" generationTool="hand">
  <CoSimulation modelIdentifier="gain" canHandleVariableCommunicationStepSize="true"
      canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUstate="1" canSerializeFMUstate="true"
      canRunAsynchronuously="true" canInterpolateInputs="true" needsExecutionTool="true"/>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="1e-6" stepSize="0.002"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous" description="input">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="output" variability="discrete" initial="exact">
      <Integer start="3"/>
      <Annotations><Tool name="x"/></Annotations>
    </ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="0" causality="parameter" variability="tunable"><String start="hi"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="1" causality="local" variability="discrete">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <ScalarVariable name="time" valueReference="3" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="c" valueReference="4" variability="constant"><Real start="3.5"/></ScalarVariable>
    <ScalarVariable name="cp" valueReference="5" causality="calculatedParameter" variability="fixed"><Real/></ScalarVariable>
    <ScalarVariable name="guess" valueReference="6" initial="approx"><Real start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2"/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
)";
    const model_description md = parse_ok(xml);
    EXPECT_EQ(md.fmi_version, "2.0");
    EXPECT_EQ(md.model_name, "Gain");
    EXPECT_EQ(md.guid, "{abc-123}");
    EXPECT_EQ(md.description, "y = k u");
    EXPECT_EQ(md.generation_tool, "hand");
    EXPECT_EQ(md.model_identifier, "gain");
    EXPECT_EQ(md.source, "t.xml");
    EXPECT_TRUE(md.can_handle_variable_step);
    EXPECT_FALSE(md.can_be_instantiated_only_once);
    EXPECT_TRUE(md.can_get_and_set_state);
    EXPECT_TRUE(md.can_serialize_state);
    EXPECT_TRUE(md.can_run_asynchronously);
    EXPECT_TRUE(md.can_interpolate_inputs);
    EXPECT_TRUE(md.needs_execution_tool);
    EXPECT_EQ(md.default_start, 0.0);
    EXPECT_EQ(md.default_stop, 10.0);
    EXPECT_EQ(md.default_tolerance, 1e-6);
    EXPECT_EQ(md.default_step, 0.002);
    ASSERT_EQ(md.variables.size(), 11u);
    EXPECT_EQ(md.outputs, (std::vector<unsigned>{2, 4}));

    const scalar_variable* u = md.find("u");
    ASSERT_NE(u, nullptr);
    EXPECT_EQ(u->vr, 0u);
    EXPECT_EQ(u->type, var_type::real);
    EXPECT_EQ(u->causality_, causality::input);
    EXPECT_EQ(u->variability_, variability::continuous);
    EXPECT_EQ(u->initial, initial_kind::exact);
    EXPECT_EQ(u->start, "0");
    EXPECT_EQ(u->unit, "m");
    EXPECT_EQ(u->description, "input");
    EXPECT_EQ(u->line, 8);

    // Effective `initial` values: the defaults of the FMI 2.0 table.
    EXPECT_EQ(md.find("y")->initial, initial_kind::calculated);
    EXPECT_EQ(md.find("y")->variability_, variability::continuous);
    EXPECT_FALSE(md.find("y")->start.has_value());
    EXPECT_EQ(md.find("k")->initial, initial_kind::exact);
    EXPECT_EQ(md.find("n")->initial, initial_kind::exact);
    EXPECT_EQ(md.find("n")->type, var_type::integer);
    EXPECT_EQ(md.find("on")->type, var_type::boolean);
    EXPECT_EQ(md.find("on")->start, "true");
    EXPECT_EQ(md.find("s")->type, var_type::string);
    EXPECT_EQ(md.find("mode")->type, var_type::enumeration);
    EXPECT_EQ(md.find("mode")->initial, initial_kind::calculated);
    EXPECT_EQ(md.find("time")->causality_, causality::independent);
    EXPECT_EQ(md.find("time")->initial, initial_kind::calculated);
    EXPECT_EQ(md.find("c")->causality_, causality::local);
    EXPECT_EQ(md.find("c")->initial, initial_kind::exact);
    EXPECT_EQ(md.find("cp")->initial, initial_kind::calculated);
    EXPECT_EQ(md.find("guess")->initial, initial_kind::approx);
    EXPECT_EQ(md.find("nope"), nullptr);
}

TEST(ModelDescription, ToStringUsesTheFmiSpelling)
{
    EXPECT_EQ(to_string(causality::calculated_parameter), "calculatedParameter");
    EXPECT_EQ(to_string(causality::independent), "independent");
    EXPECT_EQ(to_string(variability::tunable), "tunable");
    EXPECT_EQ(to_string(initial_kind::approx), "approx");
    EXPECT_EQ(to_string(var_type::enumeration), "Enumeration");
    EXPECT_EQ(transport_type(var_type::enumeration), var_type::integer);
}

TEST(ModelDescription, MinimalDocumentsAndVersions)
{
    EXPECT_NO_THROW(parse_ok(doc({}, {})));
    EXPECT_NO_THROW(parse_ok(doc({}, {}, R"(fmiVersion="2.0.4" modelName="" guid="g")")));
    // ModelStructure may be absent when there are no outputs.
    EXPECT_NO_THROW(parse_ok(R"(<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
<CoSimulation modelIdentifier="m"/></fmiModelDescription>)"));
}

TEST(ModelDescription, LineNumbersSurviveCrLf)
{
    std::string xml = doc({var(R"(name="a" valueReference="0" causality="input")")}, {});
    std::string crlf;
    for (char c : xml) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    expect_error(crlf, first_variable_line, {"'a'", "input needs a start value"});
}

TEST(ModelDescription, RejectsMalformedXml)
{
    expect_error("<fmiModelDescription fmiVersion=\"2.0\">\n<CoSimulation>\n</fmiModelDescription>\n", 3,
                 {"invalid XML", "fix the XML syntax"});
}

TEST(ModelDescription, RejectsWrongRootAndVersion)
{
    expect_error("<?xml version=\"1.0\"?>\n<fmiModel fmiVersion=\"2.0\"/>\n", 2, {"<fmiModel>", "<fmiModelDescription>"});
    expect_error(doc({}, {}, R"(modelName="m" guid="g")"), 2, {"no fmiVersion"});
    expect_error(doc({}, {}, R"(fmiVersion="1.0" modelName="m" guid="g")"), 2, {"fmiVersion='1.0'", "FMI 2.0"});
    expect_error(doc({}, {}, R"(fmiVersion="3.0" modelName="m" guid="g")"), 2, {"fmiVersion='3.0'", "not supported"});
    expect_error(doc({}, {}, R"(fmiVersion="2.01" modelName="m" guid="g")"), 2, {"fmiVersion='2.01'"});
}

TEST(ModelDescription, RequiresGuidAndModelName)
{
    expect_error(doc({}, {}, R"(fmiVersion="2.0" modelName="m")"), 2, {"no guid"});
    expect_error(doc({}, {}, R"(fmiVersion="2.0" modelName="m" guid="  ")"), 2, {"no guid"});
    expect_error(doc({}, {}, R"(fmiVersion="2.0" guid="g")"), 2, {"no modelName"});
}

TEST(ModelDescription, RequiresCoSimulation)
{
    expect_error(doc({}, {}, default_root, R"(<ModelExchange modelIdentifier="m"/>)"), 2,
                 {"not a co-simulation FMU", "ModelExchange"});
    expect_error(doc({}, {}, default_root, "<SomethingElse/>"), 2, {"no CoSimulation element"});
    expect_error(doc({}, {}, default_root, "<CoSimulation/>"), 3, {"no modelIdentifier"});
    expect_error(doc({}, {}, default_root, R"(<CoSimulation modelIdentifier="../evil"/>)"), 3,
                 {"'../evil'", "not a valid C identifier"});
    expect_error(doc({}, {}, default_root, R"(<CoSimulation modelIdentifier="m" canGetAndSetFMUstate="yes"/>)"), 3,
                 {"canGetAndSetFMUstate='yes'", "not a boolean"});
}

TEST(ModelDescription, ChecksDefaultExperimentNumbers)
{
    expect_error(doc({}, {}, default_root, default_cs, R"(<DefaultExperiment stepSize="fast"/>)"), 4,
                 {"stepSize='fast'", "not a number"});
}

TEST(ModelDescription, ChecksNamesAndValueReferences)
{
    expect_error(doc({var(R"(valueReference="0")")}, {}), first_variable_line, {"#1 has no name"});
    expect_error(doc({var(R"(name="a")")}, {}), first_variable_line, {"'a' has no valueReference"});
    expect_error(doc({var(R"(name="a" valueReference="-1")")}, {}), first_variable_line,
                 {"valueReference='-1'", "unsigned"});
    expect_error(doc({var(R"(name="a" valueReference="x")")}, {}), first_variable_line, {"valueReference='x'"});
    expect_error(doc({var(R"(name="a" valueReference="0")"), var(R"(name="a" valueReference="1")")}, {}),
                 first_variable_line + 1, {"'a' is declared twice", "first at line 6", "unique"});
}

TEST(ModelDescription, ChecksEnumeratedAttributes)
{
    expect_error(doc({var(R"(name="a" valueReference="0" causality="inout")")}, {}), first_variable_line,
                 {"causality='inout'", "unknown"});
    expect_error(doc({var(R"(name="a" valueReference="0" variability="sometimes")")}, {}), first_variable_line,
                 {"variability='sometimes'", "unknown"});
    expect_error(doc({var(R"(name="a" valueReference="0" initial="maybe")")}, {}), first_variable_line,
                 {"initial='maybe'", "unknown"});
}

TEST(ModelDescription, RequiresExactlyOneTypeElement)
{
    expect_error(doc({var(R"(name="a" valueReference="0")", "")}, {}), first_variable_line, {"'a' has no type element"});
    expect_error(doc({var(R"(name="a" valueReference="0")", "<Real/><Integer/>")}, {}), first_variable_line,
                 {"more than one type element", "<Real>", "<Integer>"});
    expect_error(doc({var(R"(name="a" valueReference="0")", "<Double/>")}, {}), first_variable_line,
                 {"unexpected element <Double>"});
}

TEST(ModelDescription, ValueReferencesAreUniquePerBaseType)
{
    // Real and Integer have separate spaces.
    EXPECT_NO_THROW(parse_ok(doc({var(R"(name="a" valueReference="0" causality="input")", R"(<Real start="0"/>)"),
                                  var(R"(name="b" valueReference="0" causality="input" variability="discrete")",
                                      R"(<Integer start="0"/>)")},
                                 {})));
    // Two inputs on one reference.
    expect_error(doc({var(R"(name="a" valueReference="7" causality="input")", R"(<Real start="0"/>)"),
                      var(R"(name="b" valueReference="7" causality="input")", R"(<Real start="1"/>)")},
                     {}),
                 first_variable_line + 1, {"'b' has valueReference 7", "shared with Real variable 'a' (line 6)",
                                           "at most one parameter or input", "own valueReference"});
    // Enumeration shares Integer's space.
    expect_error(doc({var(R"(name="a" valueReference="1" causality="parameter" variability="fixed")", R"(<Integer start="0"/>)"),
                      var(R"(name="b" valueReference="1" causality="input" variability="discrete")",
                          R"(<Enumeration declaredType="E" start="1"/>)")},
                     {}),
                 first_variable_line + 1, {"'b' has valueReference 1", "Integer variable 'a'"});
}

TEST(ModelDescription, AliasesNeedAtMostOneStart)
{
    // Output and local aliases without competing start values are legal.
    const model_description md = parse_ok(doc({var(R"(name="x" valueReference="3" causality="output")"),
                                               var(R"(name="x_alias" valueReference="3")"),
                                               var(R"(name="k" valueReference="3" causality="parameter" variability="fixed")",
                                                   R"(<Real start="2"/>)"),
                                               var(R"(name="k_alias" valueReference="3" causality="calculatedParameter" variability="fixed")")},
                                              {unknown(1)}));
    EXPECT_EQ(md.variables.size(), 4u);
    expect_error(doc({var(R"(name="a" valueReference="3" initial="exact")", R"(<Real start="1"/>)"),
                      var(R"(name="b" valueReference="3" initial="exact")", R"(<Real start="2"/>)")},
                     {}),
                 first_variable_line + 1, {"'b' has valueReference 3", "at most one alias may have a start value"});
    expect_error(doc({var(R"(name="a" valueReference="3")"), var(R"(name="time" valueReference="3" causality="independent")")},
                     {}),
                 first_variable_line + 1, {"'time'", "independent variable cannot be an alias"});
}

TEST(ModelDescription, ChecksCausalityVariabilityCombinations)
{
    struct bad {
        const char* attrs;
        const char* type;
        const char* fragment;
    };
    const bad cases[] = {
        {R"(causality="parameter" variability="continuous")", R"(<Real start="1"/>)", "a parameter is fixed or tunable"},
        {R"(causality="parameter" variability="discrete")", R"(<Real start="1"/>)", "a parameter is fixed or tunable"},
        {R"(causality="parameter" variability="constant")", R"(<Real start="1"/>)", "a parameter is fixed or tunable"},
        {R"(causality="calculatedParameter" variability="discrete")", "<Real/>", "a calculatedParameter is fixed or tunable"},
        {R"(causality="input" variability="constant")", R"(<Real start="1"/>)", "an input is discrete or continuous"},
        {R"(causality="input" variability="fixed")", R"(<Real start="1"/>)", "an input is discrete or continuous"},
        {R"(causality="input" variability="tunable")", R"(<Real start="1"/>)", "an input is discrete or continuous"},
        {R"(causality="output" variability="fixed")", "<Real/>", "an output is constant, discrete or continuous"},
        {R"(causality="output" variability="tunable")", "<Real/>", "an output is constant, discrete or continuous"},
        {R"(causality="independent" variability="discrete")", "<Real/>", "the independent variable is continuous"},
        {R"(causality="independent" variability="fixed")", "<Real/>", "the independent variable is continuous"},
    };
    for (const bad& c : cases) {
        SCOPED_TRACE(c.attrs);
        expect_error(doc({var(std::string(R"(name="v" valueReference="0" )") + c.attrs, c.type)}, {}),
                     first_variable_line, {"'v'", "not allowed by FMI 2.0", c.fragment});
    }
    // Only Real can be continuous — also when continuous is the default.
    expect_error(doc({var(R"(name="n" valueReference="0" causality="output")", "<Integer/>")}, {unknown(1)}),
                 first_variable_line, {"'n' is Integer", "(the default)", "set variability=\"discrete\""});
    expect_error(doc({var(R"(name="b" valueReference="0" causality="input" variability="continuous")",
                          R"(<Boolean start="true"/>)")},
                     {}),
                 first_variable_line, {"only Real variables can be continuous"});
    // Every legal combination parses.
    EXPECT_NO_THROW(parse_ok(doc({var(R"(name="a" valueReference="0" causality="output" variability="constant")", R"(<Real start="1"/>)"),
                                  var(R"(name="b" valueReference="1" causality="local" variability="constant")", R"(<Real start="1"/>)"),
                                  var(R"(name="c" valueReference="2" causality="parameter" variability="tunable")", R"(<Real start="1"/>)"),
                                  var(R"(name="d" valueReference="3" causality="calculatedParameter" variability="tunable")"),
                                  var(R"(name="e" valueReference="4" causality="local" variability="tunable")"),
                                  var(R"(name="f" valueReference="5" causality="input" variability="discrete")", R"(<Real start="1"/>)"),
                                  var(R"(name="g" valueReference="6" causality="output" variability="discrete")"),
                                  var(R"(name="h" valueReference="7" causality="local" variability="discrete")"),
                                  var(R"(name="i" valueReference="8" causality="local" variability="continuous")")},
                                 {unknown(1), unknown(7)})));
}

TEST(ModelDescription, ChecksTheInitialAttribute)
{
    expect_error(doc({var(R"(name="p" valueReference="0" causality="parameter" variability="fixed" initial="approx")",
                          R"(<Real start="1"/>)")},
                     {}),
                 first_variable_line, {"'p'", "initial=\"approx\" is not allowed", "only initial=\"exact\""});
    expect_error(doc({var(R"(name="c" valueReference="0" variability="constant" initial="calculated")", R"(<Real start="1"/>)")},
                     {}),
                 first_variable_line, {"initial=\"calculated\" is not allowed", "only initial=\"exact\""});
    expect_error(doc({var(R"(name="l" valueReference="0" variability="fixed" initial="exact")", R"(<Real start="1"/>)")},
                     {}),
                 first_variable_line, {"initial=\"exact\" is not allowed", "use approx or calculated"});
    expect_error(doc({var(R"(name="u" valueReference="0" causality="input" initial="exact")", R"(<Real start="1"/>)")},
                     {}),
                 first_variable_line, {"'u'", "an input has no initial attribute"});
    expect_error(doc({var(R"(name="t" valueReference="0" causality="independent" initial="calculated")")}, {}),
                 first_variable_line, {"independent variable has no initial attribute"});
    // approx/exact/calculated are all legal for an output.
    const model_description md = parse_ok(doc({var(R"(name="a" valueReference="0" causality="output" initial="approx")", R"(<Real start="1"/>)"),
                                               var(R"(name="b" valueReference="1" causality="output" initial="calculated")")},
                                              {unknown(1), unknown(2)}));
    EXPECT_EQ(md.variables[0].initial, initial_kind::approx);
    EXPECT_EQ(md.variables[1].initial, initial_kind::calculated);
}

TEST(ModelDescription, RequiresStartValues)
{
    expect_error(doc({var(R"(name="u" valueReference="0" causality="input")")}, {}), first_variable_line,
                 {"'u'", "an input needs a start value", "add start"});
    expect_error(doc({var(R"(name="k" valueReference="0" causality="parameter" variability="fixed")")}, {}),
                 first_variable_line, {"'k'", "a parameter needs a start value"});
    expect_error(doc({var(R"(name="y" valueReference="0" causality="output" initial="exact")")}, {unknown(1)}),
                 first_variable_line, {"'y'", "initial=\"exact\" needs a start value"});
    expect_error(doc({var(R"(name="g" valueReference="0" initial="approx")")}, {}), first_variable_line,
                 {"initial=\"approx\" needs a start value"});
    expect_error(doc({var(R"(name="c" valueReference="0" variability="constant")")}, {}), first_variable_line,
                 {"'c'", "initial=\"exact\" needs a start value"});
}

TEST(ModelDescription, ForbidsStartValuesWhereCalculated)
{
    expect_error(doc({var(R"(name="y" valueReference="0" causality="output")", R"(<Real start="1"/>)")}, {unknown(1)}),
                 first_variable_line, {"'y' has a start value but initial is \"calculated\"", "the default for",
                                       "remove start"});
    expect_error(doc({var(R"(name="y" valueReference="0" causality="output" initial="calculated")", R"(<Real start="1"/>)")},
                     {unknown(1)}),
                 first_variable_line, {"'y' has a start value but initial is \"calculated\""});
    expect_error(doc({var(R"(name="cp" valueReference="0" causality="calculatedParameter" variability="fixed")",
                          R"(<Real start="1"/>)")},
                     {}),
                 first_variable_line, {"'cp' has a start value", "calculated"});
    expect_error(doc({var(R"(name="time" valueReference="0" causality="independent")", R"(<Real start="0"/>)")}, {}),
                 first_variable_line, {"'time'", "independent variable must not have a start value"});
}

TEST(ModelDescription, ChecksStartValueSyntax)
{
    expect_error(doc({var(R"(name="b" valueReference="0" causality="input" variability="discrete")", R"(<Boolean start="yes"/>)")},
                     {}),
                 first_variable_line, {"'b'", "start='yes'", "not a Boolean"});
    expect_error(doc({var(R"(name="r" valueReference="0" causality="input")", R"(<Real start="abc"/>)")}, {}),
                 first_variable_line, {"'r'", "start='abc'", "not a number"});
    expect_error(doc({var(R"(name="i" valueReference="0" causality="input" variability="discrete")", R"(<Integer start="1.5"/>)")},
                     {}),
                 first_variable_line, {"'i'", "start='1.5'", "not a 32-bit integer"});
    expect_error(doc({var(R"(name="i" valueReference="0" causality="input" variability="discrete")",
                          R"(<Integer start="3000000000"/>)")},
                     {}),
                 first_variable_line, {"not a 32-bit integer"});
    for (const char* ok : {"true", "false", "1", "0"}) {
        SCOPED_TRACE(ok);
        EXPECT_NO_THROW(parse_ok(doc({var(R"(name="b" valueReference="0" causality="input" variability="discrete")",
                                          std::string("<Boolean start=\"") + ok + "\"/>")},
                                     {})));
    }
    EXPECT_NO_THROW(parse_ok(doc({var(R"(name="r" valueReference="0" causality="input")", R"(<Real start="-1.5e-3"/>)")}, {})));
}

TEST(ModelDescription, ChecksModelStructureOutputs)
{
    const std::vector<std::string> vars = {var(R"(name="u" valueReference="0" causality="input")", R"(<Real start="0"/>)"),
                                           var(R"(name="y" valueReference="1" causality="output")")};
    const int outputs_line = first_variable_line + 2 + 3; // </ModelVariables>, <ModelStructure>, <Outputs>
    expect_error(doc(vars, {unknown(0)}), outputs_line, {"index='0'", "1-based, 1..2"});
    expect_error(doc(vars, {unknown(3)}), outputs_line, {"index='3'", "1..2"});
    expect_error(doc(vars, {"      <Unknown index=\"two\"/>"}), outputs_line, {"index='two'"});
    expect_error(doc(vars, {"      <Unknown/>"}), outputs_line, {"index=''"});
    expect_error(doc(vars, {unknown(1)}), outputs_line, {"refers to 'u'", "causality is input", "only outputs"});
    expect_error(doc(vars, {unknown(2), unknown(2)}), outputs_line + 1, {"lists 'y' (index 2) twice"});
    expect_error(doc(vars, {}), first_variable_line + 1,
                 {"output variable 'y' is not listed in ModelStructure/Outputs", "<Unknown index=\"2\"/>"});
    EXPECT_EQ(parse_ok(doc(vars, {unknown(2)})).outputs, std::vector<unsigned>{2});
}

TEST(ModelDescription, ReadsFiles)
{
    try {
        parse_model_description("/nonexistent/modelDescription.xml");
        ADD_FAILURE() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/modelDescription.xml: cannot read"), std::string::npos)
            << e.what();
    }
}
