// fip-package: variable lists → modelDescription.xml that passes the master's validator, and resources/fip.json.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "adapter_support.h"
#include "adas/core/error.h"
#include "adas/fmi/model_description.h"
#include "support/process.h"
#include "support/test_system.h"
#include "tool_config.h"

using namespace adas;
namespace fs = std::filesystem;

namespace {

std::string fip_package() { return std::string(ADAS_TEST_BIN_DIR) + "/fip-package"; }

/// Writes `list` to dir/list.json and runs fip-package on it into dir/out.
test::command_result package(const test::temp_dir& dir, const std::string& list, const std::string& extra = {})
{
    std::ofstream(dir / "list.json") << list;
    return test::run_command(fip_package() + " --variables " + (dir / "list.json").string() + " --out " +
                             (dir / "out").string() + " --tool /bin/true " + extra);
}

const char* every_kind = R"({
  "name": "every_kind",
  "description": "one variable of each kind <&\">",
  "default_experiment": {"start": 0, "stop": 2.5, "step": 0.002},
  "variables": [
    {"name": "u", "type": "Real", "causality": "input", "unit": "m"},
    {"name": "k", "type": "Real", "causality": "parameter", "variability": "tunable", "start": 0.1},
    {"name": "y", "type": "Real", "causality": "output", "unit": "m"},
    {"name": "y0", "type": "Real", "causality": "output", "start": 1.5},
    {"name": "c", "type": "Real", "causality": "calculatedParameter"},
    {"name": "l", "type": "Real", "causality": "local"},
    {"name": "g", "type": "Real", "causality": "output", "variability": "constant", "start": 9.81},
    {"name": "time", "type": "Real", "causality": "independent"},
    {"name": "n", "type": "Integer", "causality": "output"},
    {"name": "m", "type": "Integer", "causality": "input", "vr": 10},
    {"name": "o", "type": "Integer", "causality": "input"},
    {"name": "b", "type": "Boolean", "causality": "input", "start": true},
    {"name": "bo", "type": "Boolean", "causality": "output"},
    {"name": "s", "type": "String", "causality": "parameter", "start": "a \"quoted\" <text>"},
    {"name": "so", "type": "String", "causality": "output"}
  ]
})";

} // namespace

TEST(FipPackage, GeneratedDescriptionPassesTheMastersValidator)
{
    test::temp_dir dir;
    const auto r = package(dir, every_kind);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto md = fmi::parse_model_description(dir / "out" / "modelDescription.xml");
    EXPECT_EQ(md.model_name, "every_kind");
    EXPECT_EQ(md.model_identifier, "every_kind");
    EXPECT_TRUE(md.can_run_asynchronously);
    EXPECT_TRUE(md.can_handle_variable_step);
    EXPECT_TRUE(md.needs_execution_tool);
    EXPECT_EQ(md.default_step, 0.002);
    EXPECT_EQ(md.description, "one variable of each kind <&\">");
    ASSERT_EQ(md.variables.size(), 15u);
    // Value references in order per type; a given one is kept and the numbering continues after it.
    EXPECT_EQ(md.find("u")->vr, 0u);
    EXPECT_EQ(md.find("time")->vr, 7u);
    EXPECT_EQ(md.find("n")->vr, 0u);
    EXPECT_EQ(md.find("m")->vr, 10u);
    EXPECT_EQ(md.find("o")->vr, 11u);
    EXPECT_EQ(md.find("so")->vr, 1u);
    // Defaults filled in by the FMI 2.0 rules.
    EXPECT_EQ(md.find("u")->variability_, fmi::variability::continuous);
    EXPECT_EQ(md.find("u")->start, "0");
    EXPECT_EQ(md.find("n")->variability_, fmi::variability::discrete);
    EXPECT_EQ(md.find("y")->initial, fmi::initial_kind::calculated);
    EXPECT_EQ(md.find("y0")->initial, fmi::initial_kind::exact);
    EXPECT_EQ(md.find("c")->initial, fmi::initial_kind::calculated);
    EXPECT_EQ(md.find("s")->start, "a \"quoted\" <text>");
    EXPECT_EQ(md.find("b")->start, "true");
    // Every output in ModelStructure/Outputs (the validator checks the rest).
    EXPECT_EQ(md.outputs.size(), 6u);

    // fip.json: the same table, read back by the adapter's own reader.
    const auto cfg = fip::adapter::load_tool_config(dir / "out" / "resources");
    EXPECT_EQ(cfg.guid, md.guid);
    ASSERT_EQ(cfg.variables.size(), md.variables.size());
    EXPECT_EQ(cfg.variables[9].vr, 10u);
    EXPECT_TRUE(cfg.variables[1].tunable);
    ASSERT_TRUE(cfg.launch);
    EXPECT_EQ(cfg.launch->command, (std::vector<std::string>{"/bin/true", "--fip", "${FIP_ENDPOINT}"}));
}

TEST(FipPackage, ToolFmusOfTheBuildPassTheValidator)
{
    for (const char* name : {"mass", "mass_tcp", "mass_bundled", "echo", "echo_crash"}) {
        SCOPED_TRACE(name);
        const auto md = fmi::parse_model_description(test::fmu_dir(name) / "modelDescription.xml");
        EXPECT_EQ(md.model_name, name);
        EXPECT_TRUE(md.can_run_asynchronously);
        EXPECT_TRUE(fs::exists(test::fmu_dir(name) / "binaries" / "linux64" / (md.model_identifier + ".so")));
    }
}

TEST(FipPackage, GuidIsDeterministicAndFollowsTheList)
{
    test::temp_dir a, b, c;
    ASSERT_EQ(package(a, every_kind).exit_code, 0);
    ASSERT_EQ(package(b, every_kind).exit_code, 0);
    std::string changed = every_kind;
    changed.replace(changed.find("\"start\": 0.1"), 12, "\"start\": 0.2");
    ASSERT_EQ(package(c, changed).exit_code, 0);
    const auto ga = fmi::parse_model_description(a / "out" / "modelDescription.xml").guid;
    EXPECT_EQ(ga, fmi::parse_model_description(b / "out" / "modelDescription.xml").guid);
    EXPECT_NE(ga, fmi::parse_model_description(c / "out" / "modelDescription.xml").guid);
    EXPECT_EQ(ga.size(), 38u);
    EXPECT_EQ(ga[15], '5') << "a version-5 (name-based SHA-1) UUID: " << ga;
}

TEST(FipPackage, MistakesInTheListAreReportedWithWhatToDo)
{
    struct bad_case {
        const char* list;
        const char* message;
    };
    const bad_case cases[] = {
        {R"({"name":"x","variables":[{"name":"p","causality":"parameter"}]})",
         "variable 'p': a parameter needs a start value (add \"start\": ...)"},
        {R"({"name":"x","variables":[{"name":"a","vr":1},{"name":"b","vr":1}]})",
         "variable 'b': valueReference 1 is already used by Real variable 'a'"},
        {R"({"name":"x","variables":[{"name":"a"},{"name":"a"}]})", "variable 'a' is declared twice"},
        {R"({"name":"x","variables":[{"name":"i","type":"Integer","causality":"output","variability":"continuous"}]})",
         "only a Real can be continuous"},
        {R"({"name":"x","variables":[{"name":"y","causality":"output","start":1,"initial":"calculated"}]})",
         "a start value with initial \"calculated\" is not allowed"},
        {R"({"name":"x","variables":[{"name":"a,b"}]})", "has characters other than"},
        {R"({"name":"x","variables":[{"name":"a","type":"Float"}]})", "unknown type \"Float\""},
        {R"({"name":"x","variables":[{"name":"a","typo":1}]})", "unknown key \"typo\""},
        {R"({"name":"9x","variables":[{"name":"a"}]})", "is not a C identifier"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.list);
        test::temp_dir dir;
        const auto r = package(dir, c.list);
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(dir / "out" / "modelDescription.xml"));
    }
}

TEST(FipPackage, BundleToolCopiesTheExecutable)
{
    test::temp_dir dir;
    std::ofstream(dir / "list.json") << every_kind;
    const auto r = test::run_command(fip_package() + " --variables " + (dir / "list.json").string() + " --out " +
                                     (dir / "out").string() + " --tool " + ADAS_TEST_BIN_DIR +
                                     "/fip-test-tool --bundle-tool --arg --work-us --arg 5 --env A=b");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "out" / "resources" / "fip-test-tool"));
    const auto cfg = fip::adapter::load_tool_config(dir / "out" / "resources");
    ASSERT_TRUE(cfg.launch);
    EXPECT_EQ(cfg.launch->command, (std::vector<std::string>{"${FMU_RESOURCES}/fip-test-tool", "--fip",
                                                             "${FIP_ENDPOINT}", "--work-us", "5"}));
    EXPECT_EQ(cfg.launch->env.at("A"), "b");
}

TEST(FipJson, ResourceUrisAreDecoded)
{
    using fip::adapter::resource_dir_from_uri;
    EXPECT_EQ(resource_dir_from_uri("file:///tmp/a%20b/100%25/resources"), "/tmp/a b/100%/resources");
    EXPECT_EQ(resource_dir_from_uri("file:/tmp/x/"), "/tmp/x/");
    EXPECT_EQ(resource_dir_from_uri("file://localhost/tmp/x"), "/tmp/x");
    EXPECT_THROW(resource_dir_from_uri("http://host/x"), error);
    EXPECT_THROW(resource_dir_from_uri("file://otherhost/x"), error);
    EXPECT_THROW(resource_dir_from_uri("file:///x%zz"), error);
}

TEST(FipJson, EnvironmentOverridesTheTimeouts)
{
    test::scoped_env call("FIP_TIMEOUT", "2.5"), connect("FIP_CONNECT_TIMEOUT", "0.25"), cpu("FIP_TOOL_CPU", "1");
    const auto cfg = fip::adapter::load_tool_config(test::fmu_dir("echo") / "resources");
    EXPECT_EQ(cfg.tune.call, std::chrono::milliseconds(2500));
    EXPECT_EQ(cfg.tune.startup, std::chrono::milliseconds(250));
    EXPECT_EQ(cfg.tune.tool_cpus, std::vector<int>{1});
    test::scoped_env spread("FIP_TOOL_CPU", "0,1");
    EXPECT_EQ(fip::adapter::load_tool_config(test::fmu_dir("echo") / "resources").tune.tool_cpus,
              (std::vector<int>{0, 1}));
    test::scoped_env bad("FIP_TIMEOUT", "soon");
    try {
        fip::adapter::load_tool_config(test::fmu_dir("echo") / "resources");
        FAIL();
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("FIP_TIMEOUT='soon' is not a positive number of seconds"),
                  std::string::npos);
    }
    for (const char* text : {"1e300", "inf", "nan", "-1", "0"}) {
        test::scoped_env out_of_range("FIP_TIMEOUT", text);
        EXPECT_THROW(fip::adapter::load_tool_config(test::fmu_dir("echo") / "resources"), error) << text;
    }
}

// Found by fuzz_fip_json (docs/fuzzing.md): a field of another JSON type (here a variable's name that is a number)
// made nlohmann::json's type_error escape the reader instead of an adas::error; a huge time-out overflowed.
TEST(FipJson, FieldsOfTheWrongJsonTypeAreErrors)
{
    test::temp_dir dir;
    const auto error_of = [&](const std::string& text) {
        std::ofstream(dir / "fip.json") << text;
        try {
            fip::adapter::load_tool_config(dir.path());
        } catch (const error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string head = R"({"fip_json_version": 1, "model_name": "m", "guid": "g", "launch": {"command": ["t"]}, )";
    EXPECT_NE(error_of(head + R"("variables": [{"name": 0, "type": "Real", "vr": 0, "causality": "input"}]})")
                  .find("fip.json: variable '?': \"name\" is missing or not a string"),
              std::string::npos);
    EXPECT_NE(error_of(head + R"("variables": [{"name": "u", "type": "Real", "vr": 0, "causality": "input", )"
                              R"("variability": 3}]})")
                  .find("fip.json: a field has the wrong JSON type: [json.exception.type_error.302] type must be "
                        "string, but is number (regenerate the FMU with fip-package)"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"fip_json_version": "1"})").find("a field has the wrong JSON type"), std::string::npos);
    // Found by fuzz_fip_json in the final campaign of 2026-12-12: a float version was converted to an int (UB).
    for (const char* version : {"1.22e25", "1.0", "-1e300"})
        EXPECT_NE(error_of(std::string(R"({"fip_json_version": )") + version + "}").find("fip_json_version is not 1"),
                  std::string::npos)
            << version;
    // Start values of the wrong type or range would be converted the same way when the FMU is instantiated.
    const auto var_with_start = [&](const char* type, const char* start) {
        return error_of(head + R"("variables": [{"name": "u", "type": ")" + type + R"(", "vr": 0, "causality": )"
                        R"("input", "start": )" + start + "}]}");
    };
    EXPECT_NE(var_with_start("Integer", "1e25").find("variable 'u': \"start\" must be an integer from -2147483648"),
              std::string::npos);
    EXPECT_NE(var_with_start("Integer", "4294967296").find("\"start\" must be an integer"), std::string::npos);
    EXPECT_NE(var_with_start("Integer", "18446744073709551615").find("\"start\" must be an integer"), std::string::npos);
    EXPECT_NE(var_with_start("Boolean", "2").find("\"start\" must be true, false, 0 or 1"), std::string::npos);
    EXPECT_NE(var_with_start("Real", "\"x\"").find("\"start\" must be a number"), std::string::npos);
    EXPECT_NE(var_with_start("String", "3").find("\"start\" must be a string"), std::string::npos);
    for (const char* ok : {"-2147483648", "2147483647"}) EXPECT_EQ(var_with_start("Integer", ok), "no error") << ok;
    EXPECT_EQ(var_with_start("Boolean", "true"), "no error");
    EXPECT_NE(error_of(head + R"("variables": [], "timeouts": {"call_s": 1e300}})")
                  .find("timeouts.call_s must be a positive number of seconds, at most a year"),
              std::string::npos);
}

TEST(FipJson, SubstitutionsExpandOnlyKnownNames)
{
    using fip::adapter::expand;
    EXPECT_EQ(expand("${FMU_RESOURCES}/tool --fip ${FIP_ENDPOINT} ${HOME} $x ${", {{"FMU_RESOURCES", "/r"},
                                                                                 {"FIP_ENDPOINT", "unix:/s"}}),
              "/r/tool --fip unix:/s ${HOME} $x ${");
}
