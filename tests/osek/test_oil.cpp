// The OIL parser, validator and table generator (ecu_apps/osek/tools/oil_gen) and the oil-gen command line.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/osek/oil.h"
#include "support/process.h"
#include "support/temp_dir.h"

using namespace adas::osek;

namespace {
const char* good = R"(OIL_VERSION = "2.5" : "test";
IMPLEMENTATION std { TASK { UINT32 PRIORITY; }; };   /* skipped */
CPU ecu {
    OS os { STATUS = EXTENDED; ERRORHOOK = TRUE; PRETASKHOOK = FALSE; TRACE = TRUE; };
    APPMODE OSDEFAULTAPPMODE {};
    APPMODE Diag {};
    EVENT EvA { MASK = AUTO; };
    EVENT EvB { MASK = 0x1; };   // explicit: AUTO takes the next free bit
    RESOURCE Bus { RESOURCEPROPERTY = STANDARD; };
    COUNTER Sys { MAXALLOWEDVALUE = 1000; TICKSPERBASE = 1; MINCYCLE = 2; TIMER = 2; TICKTIME_US = 500; };
    TASK Low  { PRIORITY = 10; SCHEDULE = NON; ACTIVATION = 3; AUTOSTART = TRUE { APPMODE = Diag; }; RESOURCE = Bus; };
    TASK High { PRIORITY = 50; EVENT = EvA; EVENT = EvB; RESOURCE = Bus; STACKSIZE = 1000; };
    TASK Mid  { PRIORITY = 20; };
    ALARM Wake { COUNTER = Sys; ACTION = SETEVENT { TASK = High; EVENT = EvA; };
                 AUTOSTART = TRUE { ALARMTIME = 3; CYCLETIME = 4; APPMODE = OSDEFAULTAPPMODE; }; };
    ALARM Cb { COUNTER = Sys; ACTION = ALARMCALLBACK { ALARMCALLBACKNAME = "on_cb"; }; };
    ISR Rx { CATEGORY = 2; PRIORITY = 7; SOURCE = 24; };
    ISR Fast { CATEGORY = 1; PRIORITY = 9; SOURCE = 20; };
};
)";

oil_config load(const std::string& text) { return validate(parse_oil(text, "app.oil")); }

// The error message of a bad file.
std::string error_of(const std::string& text)
{
    try {
        load(text);
    } catch (const adas::error& e) {
        return e.what();
    }
    return "(no error)";
}

// A minimal file around `objects`.
std::string cpu(const std::string& objects) { return "OIL_VERSION = \"2.5\";\nCPU c {\n OS os {};\n" + objects + "};\n"; }
} // namespace

TEST(OilParser, ReadsObjectsAttributesAndNestedValues)
{
    const auto f = parse_oil(good, "app.oil");
    EXPECT_EQ(f.version, "2.5");
    EXPECT_EQ(f.cpu, "ecu");
    ASSERT_EQ(f.objects.size(), 14u);
    EXPECT_EQ(f.objects[7].type, "TASK");
    EXPECT_EQ(f.objects[7].name, "Low");
    EXPECT_EQ(f.objects[7].at.line, 11);
    EXPECT_EQ(f.objects[7].at.column, 5);
    const auto& autostart = f.objects[7].attributes[3];
    EXPECT_EQ(autostart.name, "AUTOSTART");
    EXPECT_EQ(autostart.value, "TRUE");
    ASSERT_EQ(autostart.children.size(), 1u);
    EXPECT_EQ(autostart.children[0].value, "Diag");
}

TEST(OilValidate, BuildsTheModelWithLevelsMasksAndModes)
{
    const auto c = load(good);
    EXPECT_TRUE(c.os.extended);
    EXPECT_TRUE(c.os.error_hook);
    EXPECT_TRUE(c.os.trace);
    EXPECT_EQ(c.appmodes, (std::vector<std::string>{"OSDEFAULTAPPMODE", "Diag"}));
    ASSERT_EQ(c.tasks.size(), 3u);
    EXPECT_FALSE(c.tasks[0].preemptive);
    EXPECT_EQ(c.tasks[0].activation, 3u);
    EXPECT_EQ(c.tasks[1].stack_size, 1000u); // rounded up to 8
    EXPECT_EQ(c.tasks[2].stack_size, 4096u); // default
    // Priorities 10, 50, 20 → levels 0, 2, 1.
    EXPECT_EQ(task_levels(c), (std::vector<std::uint32_t>{0, 2, 1}));
    // EvB = 0x1 explicitly, so AUTO gives EvA the next free bit.
    EXPECT_EQ(*c.events[0].mask, 0x2u);
    EXPECT_EQ(*c.events[1].mask, 0x1u);
    EXPECT_EQ(c.resources[0].name, "RES_SCHEDULER");
    EXPECT_EQ(c.alarms[0].cycletime, 4u);
    EXPECT_EQ(c.alarms[1].callback, "on_cb");
    // ISR slots by PRIORITY: Fast (9), Rx (7), the counter's timer (ISRPRIORITY default 1).
    const auto slots = isr_slots(c);
    ASSERT_EQ(slots.size(), 3u);
    EXPECT_EQ(slots[0].name, "Fast");
    EXPECT_EQ(slots[1].name, "Rx");
    EXPECT_EQ(slots[2].name, "Sys");
    EXPECT_EQ(slots[2].source, 5u) << "timer 2 is on VIC source 5";
    EXPECT_EQ(slots[2].slot, 2u);
    EXPECT_EQ(slots[2].counter, 0);
}

TEST(OilGenerate, WritesIdsTablesAndNames)
{
    const auto g = generate(load(good));
    for (const char* s : {"#define Low ((TaskType)0)", "#define High ((TaskType)1)", "DeclareTask(Mid);",
                          "#define RES_SCHEDULER ((ResourceType)0)", "#define Bus ((ResourceType)1)",
                          "#define EvA ((EventMaskType)0x2u)", "#define Wake ((AlarmType)0)", "#define Diag ((AppModeType)1)",
                          "#define OSTICKDURATION_Sys 500000ull", "#define OSMAXALLOWEDVALUE OSMAXALLOWEDVALUE_Sys",
                          "DeclareIsr(Rx);", "ALARMCALLBACK(on_cb);", "#define OSALARMTIME_Wake 3u",
                          "#define OSCYCLETIME_Wake 4u"})
        EXPECT_NE(g.header.find(s), std::string::npos) << s << "\n" << g.header;
    // Low: level 0, runs at the top level 2 (non-preemptive), 3 activations, basic, resources RES_SCHEDULER|Bus,
    // autostart in mode 1 (Diag). Bus's ceiling is High's level 2.
    for (const char* s : {"{OSEK_TASK_Low, 0, 2, 3, 0, stack_Low, 1024, 0x3u, 0x2u}", "{OSEK_TASK_High, 2, 2, 1, 1, stack_High, 250,",
                          "static uint32_t stack_High[250]", "    {2, -1, 0x0u}, /* Bus */", "{0, OSEK_ACTION_SETEVENT, 1, 0x2u, NULL, 0x1u, 3, 4, 0}",
                          "OSEK_ACTION_CALLBACK, 0, 0x0u, OSEK_ALARMCB_on_cb", "{1, 20, 0, -1, 2, 0x0u, OSEK_ISR_Fast, vector_Fast}",
                          "{2, 5, 2, 0, 0, 0x0u, NULL, vector_Sys}", "static void vector_Rx(void) { osek_isr2_run(1); }",
                          "static uint8_t queue_slots[3][5];", "ErrorHook, NULL, NULL, NULL, NULL"})
        EXPECT_NE(g.source.find(s), std::string::npos) << s << "\n" << g.source;
    // Category-2 sources for SuspendOSInterrupts: 24 (Rx) and 5 (the counter), not 20 (category 1).
    EXPECT_NE(g.source.find("0x1000020u, 2,"), std::string::npos) << g.source;
    const auto j = nlohmann::json::parse(g.names_json);
    EXPECT_EQ(j["tasks"][1]["name"], "High");
    EXPECT_EQ(j["isrs"][2]["name"], "Sys");
    EXPECT_EQ(j["alarms"][0]["period_ns"], 2'000'000);
    EXPECT_EQ(g.header.find("OSCYCLETIME_Cb"), std::string::npos) << "Cb is not autostarted: no schedule to publish";
}

namespace {
// Resources in ISRs, an internal resource and an ECC2 task.
const char* classes = R"(OIL_VERSION = "2.5";
CPU ecu {
    OS os {};
    EVENT Ev {};
    RESOURCE Grp { RESOURCEPROPERTY = INTERNAL; };
    RESOURCE Dev {};
    RESOURCE Pair {};
    TASK A { PRIORITY = 1; RESOURCE = Grp; RESOURCE = Dev; };
    TASK B { PRIORITY = 3; RESOURCE = Grp; };
    TASK C { PRIORITY = 5; };
    TASK E { PRIORITY = 3; EVENT = Ev; ACTIVATION = 4; };
    COUNTER Sys { TIMER = 0; ISRPRIORITY = 1; };
    ISR Low  { CATEGORY = 2; PRIORITY = 2; SOURCE = 20; RESOURCE = Dev; RESOURCE = Pair; };
    ISR Mid  { CATEGORY = 2; PRIORITY = 3; SOURCE = 21; RESOURCE = Pair; };
    ISR High { CATEGORY = 2; PRIORITY = 4; SOURCE = 22; RESOURCE = Dev; };
    ISR Top  { CATEGORY = 1; PRIORITY = 6; SOURCE = 23; };
};
)";
} // namespace

TEST(OilValidate, ReadsInternalResourcesIsrResourcesAndEcc2Tasks)
{
    const auto c = load(classes);
    ASSERT_EQ(c.resources.size(), 4u);
    EXPECT_TRUE(c.resources[1].internal);
    EXPECT_FALSE(c.resources[2].internal);
    EXPECT_EQ(c.isrs[0].resources, (std::vector<std::string>{"Dev", "Pair"}));
    EXPECT_EQ(c.tasks[3].activation, 4u) << "an extended task with ACTIVATION > 1 (ECC2)";
    // The internal resource's id comes after the standard ones: it is not in the kernel's table.
    EXPECT_EQ(resource_ids(c), (std::vector<std::uint32_t>{0, 3, 1, 2}));
}

TEST(OilGenerate, WritesInternalResourceLevelsAndInterruptCeilings)
{
    const auto g = generate(load(classes));
    EXPECT_NE(g.header.find("#define Grp ((ResourceType)3) /* INTERNAL"), std::string::npos) << g.header;
    EXPECT_NE(g.header.find("#define Dev ((ResourceType)1)\n"), std::string::npos) << g.header;
    // Levels: A 0, B and E 1, C 2. A runs at Grp's ceiling (B's level 1); its resources are RES_SCHEDULER|Dev.
    // E: 4 activations, extended. ISR levels: Sys 0, Low 1, Mid 2, High 3, Top 4 (slots in reverse).
    // Dev (Low, High; task A): ceiling = the top task level, ISR ceiling High's 3, masks Sys (source 4), Low,
    // Mid, High but not Top; Pair (Low, Mid): ISR ceiling 2, masks Sys, Low, Mid.
    for (const char* s : {"{OSEK_TASK_A, 0, 1, 1, 0, stack_A, 1024, 0x3u, 0x0u}", "{OSEK_TASK_B, 1, 1, 1, 0,", "{OSEK_TASK_E, 1, 1, 4, 1,",
                          "    {2, -1, 0x0u}, /* RES_SCHEDULER */", "    {2, 3, 0x700010u}, /* Dev */",
                          "    {2, 2, 0x300010u}, /* Pair */", "static struct osek_resource_dyn resource_dyn[3];",
                          "resources, resource_dyn, 3,", "{2, 20, 3, -1, 1, 0x6u, OSEK_ISR_Low, vector_Low}",
                          "{2, 22, 1, -1, 3, 0x2u, OSEK_ISR_High, vector_High}", "{1, 23, 0, -1, 4, 0x0u, OSEK_ISR_Top, vector_Top}",
                          "{2, 4, 4, 0, 0, 0x0u, NULL, vector_Sys}", "static uint8_t queue_slots[3][7];"})
        EXPECT_NE(g.source.find(s), std::string::npos) << s << "\n" << g.source;
    EXPECT_EQ(g.source.find("/* Grp */"), std::string::npos) << "internal resources are not in the kernel's table";
}

TEST(OilErrors, NameTheLineAndColumn)
{
    struct bad {
        std::string text, expected;
    };
    const std::vector<bad> cases{
        {"OIL_VERSION = \"2.5\";\nCPU c {\n OS os {}\n};\n", "app.oil:4:1: error: expected ';', found '}'"},
        {cpu(" TASK t { PRIORITY = 1; COLOR = RED; };\n"), "app.oil:4:25: error: unknown attribute COLOR in TASK"},
        {cpu(" TASK t { PRIORITY = x; };\n"), "app.oil:4:11: error: PRIORITY wants a number, not 'x'"},
        {cpu(" TASK t { SCHEDULE = FULL; };\n"), "app.oil:4:2: error: TASK t has no PRIORITY"},
        {cpu(" TASK t { PRIORITY = 1; RESOURCE = r; };\n"), "app.oil:4:25: error: RESOURCE r is not declared"},
        {cpu(" COUNTER c {};\n ALARM a { COUNTER = c;\n  ACTION = ACTIVATETASK { TASK = nobody; }; };\n"),
         "app.oil:6:27: error: TASK nobody is not declared"},
        {cpu(" EVENT e {};\n TASK t { PRIORITY = 1; };\n COUNTER c {};\n ALARM a { COUNTER = c; ACTION = SETEVENT { TASK = t; EVENT = e; }; };\n"),
         "app.oil:7:2: error: ALARM a sets EVENT e of TASK t, which does not list it"},
        {cpu(" TASK t { PRIORITY = 1; };\n TASK t { PRIORITY = 2; };\n"), "app.oil:5:2: error: TASK t: the name is already used by the TASK at line 4"},
        {cpu(" COUNTER a { TIMER = 0; };\n COUNTER b { TIMER = 1; };\n"), "app.oil:5:2: error: COUNTER b: TIMER 1 shares VIC source 4"},
        {cpu(" ISR i { SOURCE = 20; };\n ISR j { SOURCE = 20; };\n"), "app.oil:5:2: error: ISR j: VIC source 20 is already taken by i"},
        {cpu(" ISR i { SOURCE = 32; };\n"), "app.oil:4:10: error: SOURCE = 32 is out of range (0 … 31)"},
        {cpu(" TASK t { PRIORITY = 1; AUTOSTART = TRUE { APPMODE = Night; }; };\n"), "app.oil:4:44: error: APPMODE Night is not declared"},
        {cpu(" RESOURCE r { RESOURCEPROPERTY = LINKED; };\n"),
         "app.oil:4:15: error: RESOURCEPROPERTY = LINKED is not supported (allowed: STANDARD, INTERNAL)"},
        {cpu(" WIDGET w {};\n"), "app.oil:4:2: error: unknown object type WIDGET"},
        {cpu(" RESOURCE r {};\n ISR i { CATEGORY = 1; SOURCE = 20; RESOURCE = r; };\n"),
         "app.oil:5:2: error: ISR i: a category-1 ISR calls no OS services, so it cannot use RESOURCE r (make it CATEGORY = 2)"},
        {cpu(" ISR i { SOURCE = 20; RESOURCE = RES_SCHEDULER; };\n"), "app.oil:4:23: error: ISR i: RES_SCHEDULER is for tasks only"},
        {cpu(" ISR i { SOURCE = 20; RESOURCE = nope; };\n"), "app.oil:4:23: error: RESOURCE nope is not declared"},
        {cpu(" RESOURCE g { RESOURCEPROPERTY = INTERNAL; };\n ISR i { SOURCE = 20; RESOURCE = g; };\n"),
         "app.oil:5:23: error: ISR i: RESOURCE g is INTERNAL (internal resources belong to tasks; use a STANDARD one)"},
        {cpu(" RESOURCE g { RESOURCEPROPERTY = INTERNAL; };\n RESOURCE h { RESOURCEPROPERTY = INTERNAL; };\n"
             " TASK t { PRIORITY = 1; RESOURCE = g; RESOURCE = h; };\n"),
         "app.oil:6:39: error: TASK t lists a second INTERNAL resource h (it has g; a task has at most one)"},
        {cpu(" RESOURCE g { RESOURCEPROPERTY = INTERNAL; };\n TASK t { PRIORITY = 1; SCHEDULE = NON; RESOURCE = g; };\n"),
         "app.oil:5:41: error: TASK t is SCHEDULE = NON, which is already an internal resource"},
        {cpu(" ISR i { SOURCE = 20; RESOURCES = r; };\n"),
         "app.oil:4:23: error: unknown attribute RESOURCES in ISR (allowed here: CATEGORY, PRIORITY, SOURCE, RESOURCE)"},
        {"OIL_VERSION = \"2.5\";\n/* never closed\nCPU c {};\n", "app.oil:2:1: error: comment not closed"},
        {"OIL_VERSION = \"2.5\";\n#include <std.oil>\n", "app.oil:2:1: error: preprocessor directives"},
        {"OIL_VERSION = \"2.5\";\nCPU c {\n TASK t { PRIORITY = 1; };\n};\n", "app.oil:1:1: error: no OS object"},
    };
    for (const auto& c : cases) {
        const auto msg = error_of(c.text);
        EXPECT_EQ(msg.rfind(c.expected, 0), 0u) << "got:      " << msg << "\nexpected: " << c.expected << "\nfile:\n" << c.text;
    }
}

TEST(OilGenCli, WritesTheFilesAndReportsErrorsWithExitCode1)
{
    adas::test_support::temp_dir dir;
    const std::string tool = std::string(ADAS_TEST_BIN_DIR) + "/oil-gen";
    EXPECT_EQ(adas::test::run_command(tool + " --help").exit_code, 0);
    std::ofstream(dir / "good.oil") << good;
    const auto ok = adas::test::run_command(tool + " " + (dir / "good.oil").string() + " --out-dir " + (dir / "gen").string());
    ASSERT_EQ(ok.exit_code, 0) << ok.output;
    for (const char* f : {"os_cfg.h", "os_cfg.c", "os_cfg-names.json"}) EXPECT_TRUE(std::filesystem::exists(dir / "gen" / f)) << f;
    std::ofstream(dir / "bad.oil") << cpu(" TASK t { PRIORITY = 1; RESOURCE = r; };\n");
    const auto bad = adas::test::run_command(tool + " " + (dir / "bad.oil").string() + " --out-dir " + (dir / "gen2").string());
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("bad.oil:4:25: error: RESOURCE r is not declared"), std::string::npos) << bad.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "gen2" / "os_cfg.c"));
}

TEST(OilExamples, EveryOilFileOfTheRepositoryIsValid)
{
    std::size_t n = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(ADAS_TEST_SOURCE_DIR) + "/ecu_apps/osek"))
        if (e.path().extension() == ".oil") {
            EXPECT_NO_THROW(validate(parse_oil_file(e.path().string()))) << e.path();
            ++n;
        }
    EXPECT_GE(n, 10u);
}
