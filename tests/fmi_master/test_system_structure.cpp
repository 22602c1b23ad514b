// SSP loader: a full valid system, source resolution, and every error path with its file and line.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "adas/core/error.h"
#include "adas/ssp/system_structure.h"

namespace fs = std::filesystem;
using namespace adas::ssp;

namespace {

/// 1-based line of the first occurrence of `marker` in `text`.
int line_of(const std::string& text, const std::string& marker)
{
    auto pos = text.find(marker);
    EXPECT_NE(pos, std::string::npos) << "marker not in test text: " << marker;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

const char* const header = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="test"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:adas="http://adas-cosim.org/SSP/1">
)";

/// An .ssd with the given body inside <ssd:System name="sys">.
std::string ssd_with(const std::string& elements, const std::string& connections = "", const std::string& rest = "")
{
    return std::string(header) + "  <ssd:System name=\"sys\">\n    <ssd:Elements>\n" + elements +
           "    </ssd:Elements>\n" +
           (connections.empty() ? "" : "    <ssd:Connections>\n" + connections + "    </ssd:Connections>\n") +
           "  </ssd:System>\n" + rest + "</ssd:SystemStructureDescription>\n";
}

const char* const gain_and_integrator = R"(      <ssd:Component name="g" source="gain.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="i" source="integrator.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
          <ssd:Connector name="x" kind="output"/>
        </ssd:Connectors>
      </ssd:Component>
)";

class SystemStructure : public ::testing::Test {
protected:
    void SetUp() override
    {
        static int counter = 0;
        dir_ = fs::temp_directory_path() /
               ("adas_ssp_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        if (const char* p = std::getenv("ADAS_FMU_PATH")) saved_path_ = p;
        ::unsetenv("ADAS_FMU_PATH");
    }
    void TearDown() override
    {
        fs::remove_all(dir_);
        if (saved_path_) ::setenv("ADAS_FMU_PATH", saved_path_->c_str(), 1);
        else ::unsetenv("ADAS_FMU_PATH");
    }

    fs::path write(const std::string& name, const std::string& text)
    {
        fs::path p = dir_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }

    /// Loads `text` as `name` and expects an error at `file`:`line` whose message contains `what`.
    void expect_error(const std::string& text, int line, const std::string& what, const std::string& name = "sys.ssd",
                      std::string file = "")
    {
        fs::path p = write(name, text);
        if (file.empty()) file = p.string();
        try {
            load_system_structure(p);
            ADD_FAILURE() << "no error; expected " << what;
        } catch (const adas::error& e) {
            std::string msg = e.what();
            std::string where = file + ":" + std::to_string(line) + ": ";
            EXPECT_EQ(msg.rfind(where, 0), 0u) << "message: " << msg << "\nexpected to start with: " << where;
            EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg << "\nexpected to contain: " << what;
            EXPECT_NE(msg.find(" ("), std::string::npos) << "no hint what to do: " << msg;
            EXPECT_EQ(msg.back(), ')') << "no hint what to do: " << msg;
        }
    }

    fs::path dir_;
    std::optional<std::string> saved_path_;
};

TEST_F(SystemStructure, LoadsAFullSystem)
{
    write("params.ssv", R"(<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet version="1.0" name="shared" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters>
    <ssv:Parameter name="i.x0"><ssv:Real value="0.5"/></ssv:Parameter>
    <ssv:Parameter name="c.inc"><ssv:Integer value="3"/></ssv:Parameter>
    <ssv:Parameter name="c.enable"><ssv:Boolean value="false"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
)");
    const std::string text = std::string(header) + R"(  <ssd:System name="demo">
    <ssd:Elements>
      <ssd:Component name="g" type="application/x-fmu-sharedlibrary" source="fmus/gain.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real unit="m"/></ssd:Connector>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="k" kind="parameter"/>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="inline">
                <ssv:Parameters>
                  <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
        <ssd:Annotations>
          <ssc:Annotation type="com.example.other"><x:Whatever xmlns:x="urn:x"/></ssc:Annotation>
        </ssd:Annotations>
      </ssd:Component>
      <ssd:Component name="i" source="fmus/integrator.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
          <ssd:Connector name="x" kind="output"/>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="params.ssv" prefix="i."/>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="c" source="fmus/counter.fmu">
        <ssd:Connectors>
          <ssd:Connector name="inc" kind="input"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="count" kind="output"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="odd" kind="output"><ssc:Boolean/></ssd:Connector>
          <ssd:Connector name="label" kind="output"><ssc:String/></ssd:Connector>
          <ssd:Connector name="mode" kind="inout"><ssc:Enumeration name="Modes"/></ssd:Connector>
          <ssd:Connector name="total" kind="calculatedParameter"/>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="params.ssv" prefix="c."/>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="more">
                <ssv:Parameters>
                  <ssv:Parameter name="prefix"><ssv:String value="n="/></ssv:Parameter>
                  <ssv:Parameter name="mode"><ssv:Enumeration value="fast"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
        <ssd:Annotations>
          <ssc:Annotation type="org.adas-cosim.component"><adas:Component stepMultiple="10"/></ssc:Annotation>
        </ssd:Annotations>
      </ssd:Component>
      <ssd:SignalDictionaryReference name="ignored" dictionary="d"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="g" startConnector="y" endElement="i" endConnector="u">
        <ssc:LinearTransformation factor="2" offset="-1.5"/>
      </ssd:Connection>
      <ssd:Connection startElement="i" startConnector="x" endElement="g" endConnector="u"/>
      <ssd:Connection startElement="c" startConnector="count" endElement="c" endConnector="inc"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.5" stopTime="10">
    <ssd:Annotations>
      <ssc:Annotation type="org.adas-cosim.master"><adas:Master baseStep="0.002" record="+g.k  i.*"/></ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
)";
    fs::path p = write("demo.ssd", text);
    system_structure s = load_system_structure(p);

    EXPECT_EQ(s.file, p);
    EXPECT_EQ(s.name, "demo");
    EXPECT_EQ(s.record, (std::vector<std::string>{"+g.k", "i.*"}));
    ASSERT_EQ(s.components.size(), 3u);

    const component& g = s.components[0];
    EXPECT_EQ(g.name, "g");
    EXPECT_EQ(g.source, dir_ / "fmus" / "gain.fmu");
    EXPECT_EQ(g.line, line_of(text, "<ssd:Component name=\"g\""));
    EXPECT_EQ(g.step_multiple, 1);
    ASSERT_EQ(g.connectors.size(), 3u);
    EXPECT_EQ(g.connectors[0].name, "u");
    EXPECT_EQ(g.connectors[0].kind, connector_kind::input);
    EXPECT_EQ(g.connectors[0].type, value_type::real);
    EXPECT_EQ(g.connectors[0].line, line_of(text, "<ssd:Connector name=\"u\" kind=\"input\"><ssc:Real unit"));
    EXPECT_EQ(g.connectors[1].kind, connector_kind::output);
    EXPECT_EQ(g.connectors[2].kind, connector_kind::parameter);
    EXPECT_FALSE(g.connectors[2].type.has_value());
    ASSERT_EQ(g.parameters.size(), 1u);
    EXPECT_EQ(g.parameters[0].name, "k");
    EXPECT_EQ(g.parameters[0].type, value_type::real);
    EXPECT_EQ(g.parameters[0].value, "2.5");
    EXPECT_EQ(g.parameters[0].file, p.string());
    EXPECT_EQ(g.parameters[0].line, line_of(text, "<ssv:Real value=\"2.5\""));

    const component& i = s.components[1];
    EXPECT_EQ(i.source, dir_ / "fmus" / "integrator.fmu");
    ASSERT_EQ(i.parameters.size(), 1u); // only the "i." parameters of the shared .ssv, prefix stripped
    EXPECT_EQ(i.parameters[0].name, "x0");
    EXPECT_EQ(i.parameters[0].value, "0.5");
    EXPECT_EQ(i.parameters[0].file, (dir_ / "params.ssv").string());
    EXPECT_EQ(i.parameters[0].line, 4);

    const component& c = s.components[2];
    EXPECT_EQ(c.step_multiple, 10);
    ASSERT_EQ(c.connectors.size(), 6u);
    EXPECT_EQ(c.connectors[0].type, value_type::integer);
    EXPECT_EQ(c.connectors[2].type, value_type::boolean);
    EXPECT_EQ(c.connectors[3].type, value_type::string);
    EXPECT_EQ(c.connectors[4].type, value_type::enumeration);
    EXPECT_EQ(c.connectors[4].kind, connector_kind::inout);
    EXPECT_EQ(c.connectors[5].kind, connector_kind::calculated_parameter);
    ASSERT_EQ(c.parameters.size(), 4u); // in binding order: the .ssv's, then the inline ones
    EXPECT_EQ(c.parameters[0].name, "inc");
    EXPECT_EQ(c.parameters[0].type, value_type::integer);
    EXPECT_EQ(c.parameters[0].value, "3");
    EXPECT_EQ(c.parameters[1].name, "enable");
    EXPECT_EQ(c.parameters[1].type, value_type::boolean);
    EXPECT_EQ(c.parameters[1].value, "false");
    EXPECT_EQ(c.parameters[1].line, 6);
    EXPECT_EQ(c.parameters[2].name, "prefix");
    EXPECT_EQ(c.parameters[2].type, value_type::string);
    EXPECT_EQ(c.parameters[2].value, "n=");
    EXPECT_EQ(c.parameters[3].type, value_type::enumeration);
    EXPECT_EQ(c.parameters[3].value, "fast");

    ASSERT_EQ(s.connections.size(), 3u);
    const connection& first = s.connections[0];
    EXPECT_EQ(first.start_element, "g");
    EXPECT_EQ(first.start_connector, "y");
    EXPECT_EQ(first.end_element, "i");
    EXPECT_EQ(first.end_connector, "u");
    ASSERT_TRUE(first.transformation.has_value());
    EXPECT_DOUBLE_EQ(first.transformation->factor, 2.0);
    EXPECT_DOUBLE_EQ(first.transformation->offset, -1.5);
    EXPECT_EQ(first.line, line_of(text, "<ssd:Connection startElement=\"g\""));
    EXPECT_FALSE(s.connections[1].transformation.has_value());

    EXPECT_EQ(s.start_time, 0.5);
    EXPECT_EQ(s.stop_time, 10.0);
    ASSERT_TRUE(s.base_step.has_value());
    EXPECT_EQ(*s.base_step, std::chrono::milliseconds(2));

    EXPECT_EQ(s.find("c"), &s.components[2]);
    EXPECT_EQ(s.find("nope"), nullptr);
}

TEST_F(SystemStructure, AnyNamespacePrefixAndDefaults)
{
    // Different prefixes (and a default namespace) for the same SSP namespaces; nothing optional given.
    const std::string text = R"(<?xml version="1.0"?>
<SystemStructureDescription version="1.0" name="x" xmlns="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:c="http://ssp-standard.org/SSP1/SystemStructureCommon">
  <System name="plain">
    <Elements>
      <Component name="a" source="a.fmu"/>
      <Component name="b" source="b.fmu"/>
    </Elements>
    <Connections>
      <Connection startElement="a" startConnector="anything" endElement="b" endConnector="whatever">
        <c:LinearTransformation/>
      </Connection>
    </Connections>
  </System>
  <DefaultExperiment>
    <Annotations>
      <c:Annotation type="org.adas-cosim.master"><m:Master xmlns:m="urn:m" baseStep="20 ms"/></c:Annotation>
    </Annotations>
  </DefaultExperiment>
</SystemStructureDescription>
)";
    system_structure s = load_system_structure(write("plain.ssd", text));
    EXPECT_EQ(s.name, "plain");
    ASSERT_EQ(s.components.size(), 2u);
    EXPECT_TRUE(s.components[0].connectors.empty());
    ASSERT_EQ(s.connections.size(), 1u); // no declared connectors: any name goes (the master checks the FMU)
    ASSERT_TRUE(s.connections[0].transformation.has_value());
    EXPECT_EQ(s.connections[0].transformation->factor, 1.0);
    EXPECT_EQ(s.connections[0].transformation->offset, 0.0);
    EXPECT_FALSE(s.start_time.has_value());
    EXPECT_FALSE(s.stop_time.has_value());
    EXPECT_EQ(s.base_step, std::chrono::milliseconds(20));
}

TEST_F(SystemStructure, NoDefaultExperimentMeansNoTimes)
{
    system_structure s = load_system_structure(write("min.ssd", ssd_with(gain_and_integrator)));
    EXPECT_FALSE(s.start_time || s.stop_time || s.base_step);
    EXPECT_TRUE(s.connections.empty());
}

TEST_F(SystemStructure, ResolvesSourcesRelativeToTheSsd)
{
    write("sub/fmus/gain.fmu", "zip");
    const std::string text = ssd_with(R"(      <ssd:Component name="g" source="fmus/gain.fmu"/>
      <ssd:Component name="up" source="../up.fmu"/>
      <ssd:Component name="abs" source="/nonexistent/dir/abs.fmu"/>
      <ssd:Component name="uri" source="file:fmus/gain.fmu"/>
      <ssd:Component name="esc" source="fmus/ga%69n.fmu"/>
)");
    system_structure s = load_system_structure(write("sub/sys.ssd", text));
    ASSERT_EQ(s.components.size(), 5u);
    EXPECT_EQ(s.components[0].source, dir_ / "sub" / "fmus" / "gain.fmu");
    EXPECT_EQ(s.components[1].source, dir_ / "up.fmu"); // missing: kept, normalised
    EXPECT_EQ(s.components[2].source, fs::path("/nonexistent/dir/abs.fmu"));
    EXPECT_EQ(s.components[3].source, dir_ / "sub" / "fmus" / "gain.fmu");
    EXPECT_EQ(s.components[4].source, dir_ / "sub" / "fmus" / "gain.fmu");
}

TEST_F(SystemStructure, FallsBackToAdasFmuPath)
{
    write("lib1/other.fmu", "zip");
    write("lib2/gain.fmu", "zip");
    write("lib3/gain.fmu", "zip"); // later in the path: not chosen
    ::setenv("ADAS_FMU_PATH", ("/nonexistent::" + (dir_ / "lib1").string() + ":" + (dir_ / "lib2").string() + ":" +
                               (dir_ / "lib3").string())
                                  .c_str(),
             1);
    const std::string text = ssd_with(R"(      <ssd:Component name="g" source="../../build/fmus/gain.fmu"/>
      <ssd:Component name="m" source="../../build/fmus/missing.fmu"/>
)");
    system_structure s = load_system_structure(write("scen/examples/sys.ssd", text));
    EXPECT_EQ(s.components[0].source, dir_ / "lib2" / "gain.fmu");
    EXPECT_EQ(s.components[1].source, dir_ / "build" / "fmus" / "missing.fmu"); // not found anywhere: kept

    write("build/fmus/gain.fmu", "zip"); // next to the .ssd wins over the path
    s = load_system_structure(dir_ / "scen/examples/sys.ssd");
    EXPECT_EQ(s.components[0].source, dir_ / "build" / "fmus" / "gain.fmu");
}

// ---- errors: "<file>:<line>: <what> (<what to do>)" ----

TEST_F(SystemStructure, ReportsAMissingFile)
{
    fs::path p = dir_ / "none.ssd";
    try {
        load_system_structure(p);
        ADD_FAILURE() << "no error";
    } catch (const adas::error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(p.string() + ": cannot open", 0), 0u) << e.what();
    }
}

TEST_F(SystemStructure, ReportsMalformedXmlWithItsLine)
{
    std::string text = ssd_with(gain_and_integrator);
    text.insert(text.find("      <ssd:Component name=\"i\""), "      <ssd:Oops name=\"a\" <\n");
    expect_error(text, line_of(text, "<ssd:Oops"), "malformed XML");
}

TEST_F(SystemStructure, ReportsAMissingRequiredAttribute)
{
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu"/>
      <ssd:Component name="h"/>
)");
    expect_error(text, line_of(text, "name=\"h\""), "<ssd:Component> has no attribute 'source'");

    text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u"/>
        </ssd:Connectors>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "<ssd:Connector name=\"u\""), "has no attribute 'kind'");

    text = ssd_with(gain_and_integrator, "      <ssd:Connection startElement=\"g\" startConnector=\"y\" endElement=\"i\"/>\n");
    expect_error(text, line_of(text, "<ssd:Connection "), "has no attribute 'endConnector'");

    text = ssd_with(gain_and_integrator, "      <ssd:Connection startConnector=\"y\" endElement=\"i\" endConnector=\"u\"/>\n");
    expect_error(text, line_of(text, "<ssd:Connection "), "has no attribute 'startElement'");

    text = std::string(header) + "  <ssd:System>\n  </ssd:System>\n</ssd:SystemStructureDescription>\n";
    expect_error(text, line_of(text, "<ssd:System>"), "<ssd:System> has no attribute 'name'");
}

TEST_F(SystemStructure, ReportsADuplicateComponent)
{
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu"/>
      <ssd:Component name="h" source="h.fmu"/>
      <ssd:Component name="g" source="other.fmu"/>
)");
    expect_error(text, line_of(text, "source=\"other.fmu\""),
                 "duplicate component name 'g' (first on line " + std::to_string(line_of(text, "source=\"g.fmu\"")));
}

TEST_F(SystemStructure, ReportsADuplicateConnector)
{
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
          <ssd:Connector name="u" kind="output"/>
        </ssd:Connectors>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "kind=\"output\""), "duplicate connector 'u' in component 'g'");
}

TEST_F(SystemStructure, ReportsAnUnknownConnectorKind)
{
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="sideways"/>
        </ssd:Connectors>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "sideways"), "unknown kind 'sideways'");
}

TEST_F(SystemStructure, ReportsAnUnknownComponentInAConnection)
{
    std::string text = ssd_with(gain_and_integrator, R"(      <ssd:Connection startElement="g" startConnector="y" endElement="i" endConnector="u"/>
      <ssd:Connection startElement="nobody" startConnector="y" endElement="i" endConnector="u"/>
)");
    expect_error(text, line_of(text, "startElement=\"nobody\""), "unknown component 'nobody' in startElement");

    text = ssd_with(gain_and_integrator,
                    "      <ssd:Connection startElement=\"g\" startConnector=\"y\" endElement=\"j\" endConnector=\"u\"/>\n");
    expect_error(text, line_of(text, "<ssd:Connection "), "unknown component 'j' in endElement");
}

TEST_F(SystemStructure, ReportsAnUndeclaredConnector)
{
    std::string text = ssd_with(gain_and_integrator,
                                "      <ssd:Connection startElement=\"g\" startConnector=\"out\" endElement=\"i\" "
                                "endConnector=\"u\"/>\n");
    expect_error(text, line_of(text, "<ssd:Connection "), "component 'g' has no connector 'out'");
    try {
        load_system_structure(write("sys.ssd", text));
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("use one of: u, y"), std::string::npos) << e.what();
    }
}

TEST_F(SystemStructure, ReportsAnInputConnectedTwice)
{
    std::string text = ssd_with(gain_and_integrator, R"(      <ssd:Connection startElement="g" startConnector="y" endElement="i" endConnector="u"/>
      <ssd:Connection startElement="i" startConnector="x" endElement="g" endConnector="u"/>
      <ssd:Connection startElement="i" startConnector="x" endElement="i" endConnector="u"/>
)");
    expect_error(text, line_of(text, "startConnector=\"x\" endElement=\"i\""),
                 "i.u is already the end of the connection on line " +
                     std::to_string(line_of(text, "endElement=\"i\" endConnector=\"u\"")));
}

TEST_F(SystemStructure, ReportsConnectionsInTheWrongDirection)
{
    std::string text = ssd_with(gain_and_integrator,
                                "      <ssd:Connection startElement=\"i\" startConnector=\"u\" endElement=\"g\" "
                                "endConnector=\"u\"/>\n");
    expect_error(text, line_of(text, "<ssd:Connection "), "starts at i.u, which is an input");

    text = ssd_with(gain_and_integrator,
                    "      <ssd:Connection startElement=\"i\" startConnector=\"x\" endElement=\"g\" endConnector=\"y\"/>\n");
    expect_error(text, line_of(text, "<ssd:Connection "), "ends at g.y, which is an output");
}

TEST_F(SystemStructure, ReportsABadStepMultiple)
{
    for (std::string bad : {"0", "-2", "1.5", "ten", ""}) {
        std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:Annotations>
          <ssc:Annotation type="org.adas-cosim.component">
            <adas:Component stepMultiple=")" + bad + R"("/>
          </ssc:Annotation>
        </ssd:Annotations>
      </ssd:Component>
)");
        SCOPED_TRACE("stepMultiple=" + bad);
        expect_error(text, line_of(text, "<adas:Component"), "stepMultiple=\"" + bad + "\" of component 'g'");
    }
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:Annotations>
          <ssc:Annotation type="org.adas-cosim.component"><adas:Component/></ssc:Annotation>
        </ssd:Annotations>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "<adas:Component"), "has no attribute 'stepMultiple'");
}

TEST_F(SystemStructure, ReportsABadBaseStep)
{
    for (std::string bad : {"0", "fast", "2 minutes", "-1"}) {
        std::string text = ssd_with(gain_and_integrator, "", R"(  <ssd:DefaultExperiment stopTime="1">
    <ssd:Annotations>
      <ssc:Annotation type="org.adas-cosim.master"><adas:Master baseStep=")" + bad + R"("/></ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
)");
        SCOPED_TRACE("baseStep=" + bad);
        expect_error(text, line_of(text, "<adas:Master"), "baseStep");
    }
}

TEST_F(SystemStructure, ReportsBadExperimentTimes)
{
    std::string text = ssd_with(gain_and_integrator, "", "  <ssd:DefaultExperiment startTime=\"2\" stopTime=\"1\"/>\n");
    expect_error(text, line_of(text, "<ssd:DefaultExperiment"), "is before startTime");
    text = ssd_with(gain_and_integrator, "", "  <ssd:DefaultExperiment stopTime=\"soon\"/>\n");
    expect_error(text, line_of(text, "<ssd:DefaultExperiment"), "stopTime=\"soon\" is not a number");
}

TEST_F(SystemStructure, ReportsAMissingSsv)
{
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="nothere.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "<ssd:ParameterBinding source"), "parameter file 'nothere.ssv' not found");
}

TEST_F(SystemStructure, ReportsErrorsInsideAnSsvWithItsOwnNameAndLine)
{
    const std::string binding = R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="p.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
)";
    const std::string ssv_file = (dir_ / "p.ssv").string();

    std::string ssv = R"(<?xml version="1.0"?>
<ssv:ParameterSet version="1.0" name="p" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters>
    <ssv:Parameter name="k"><ssv:Real value="1"/>
  </ssv:Parameters>
</ssv:ParameterSet>
)";
    write("p.ssv", ssv);
    expect_error(ssd_with(binding), 5, "malformed XML", "sys.ssd", ssv_file);

    ssv = R"(<?xml version="1.0"?>
<ssv:ParameterSet version="1.0" name="p" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters>
    <ssv:Parameter name="k"><ssv:Real value="1"/></ssv:Parameter>
    <ssv:Parameter name="n"><ssv:Integer value="2.5"/></ssv:Parameter>
    <ssv:Parameter name="b"><ssv:Boolean value="yes"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
)";
    write("p.ssv", ssv);
    expect_error(ssd_with(binding), 5, "Integer value '2.5'", "sys.ssd", ssv_file);

    ssv = R"(<?xml version="1.0"?>
<ssv:ParameterSet version="1.0" name="p" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters>
    <ssv:Parameter name="k"/>
  </ssv:Parameters>
</ssv:ParameterSet>
)";
    write("p.ssv", ssv);
    expect_error(ssd_with(binding), 4, "parameter 'k' has no value", "sys.ssd", ssv_file);

    ssv = R"(<?xml version="1.0"?>
<ssv:ParameterSet version="1.0" name="p" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssv:Parameters>

    <ssv:Parameter name="k"><ssv:Real/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
)";
    write("p.ssv", ssv);
    expect_error(ssd_with(binding), 5, "<ssv:Real> has no attribute 'value'", "sys.ssd", ssv_file);

    write("p.ssv", "<?xml version=\"1.0\"?>\n<Other/>\n");
    expect_error(ssd_with(binding), 2, "not <ssv:ParameterSet>", "sys.ssd", ssv_file);
}

TEST_F(SystemStructure, ReportsBadInlineValuesInTheSsd)
{
    std::string text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="p">
                <ssv:Parameters>
                  <ssv:Parameter name="k"><ssv:Real value="two"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "value=\"two\""), "Real value 'two' is not a number");

    text = ssd_with(R"(      <ssd:Component name="g" source="g.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding/>
        </ssd:ParameterBindings>
      </ssd:Component>
)");
    expect_error(text, line_of(text, "<ssd:ParameterBinding/>"), "neither a source nor inline");
}

TEST_F(SystemStructure, ReportsUnsupportedStructure)
{
    std::string text = std::string(header) + "</ssd:SystemStructureDescription>\n";
    text.replace(text.find("version=\"1.0\" name"), 13, "version=\"2.0\"");
    expect_error(text, line_of(text, "<ssd:SystemStructureDescription"), "SSP version '2.0' is not supported");

    text = "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\"/>\n";
    expect_error(text, 2, "root element is <fmiModelDescription>");

    text = std::string(header) + "</ssd:SystemStructureDescription>\n";
    expect_error(text, line_of(text, "<ssd:SystemStructureDescription"), "no <ssd:System> element");

    text = ssd_with("      <ssd:Component name=\"g\" type=\"application/x-ssp-definition\" source=\"sub.ssd\"/>\n");
    expect_error(text, line_of(text, "<ssd:Component"), "has type 'application/x-ssp-definition'");

    text = ssd_with("      <ssd:System name=\"inner\"/>\n");
    expect_error(text, line_of(text, "<ssd:System name=\"inner\""), "nested <ssd:System> is not supported");

    text = ssd_with(gain_and_integrator, R"(      <ssd:Connection startElement="g" startConnector="y" endElement="i" endConnector="u">
        <ssc:BooleanMappingTransformation/>
      </ssd:Connection>
)");
    expect_error(text, line_of(text, "<ssc:BooleanMappingTransformation"), "is not supported");
}

TEST(SystemStructureNames, ToString)
{
    EXPECT_EQ(to_string(connector_kind::calculated_parameter), "calculatedParameter");
    EXPECT_EQ(to_string(connector_kind::inout), "inout");
    EXPECT_EQ(to_string(value_type::real), "Real");
    EXPECT_EQ(to_string(value_type::enumeration), "Enumeration");
}

} // namespace
