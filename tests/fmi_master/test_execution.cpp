// The master: analytic results of in-tree FMUs, multi-rate, all four types, transformations, Jacobi vs
// Gauss-Seidel, thread-count invariance, asynchronous FMUs, and error paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adas/core/error.h"
#include "adas/master/execution.h"
#include "adas/master/run.h"
#include "../support/test_system.h"

using namespace adas;
using adas::test::ssd_builder;
using adas::test::temp_dir;

namespace {

struct trace {
    std::vector<std::vector<std::string>> rows; // formatted probe values after every base step
};

/// Records every probe after initialisation and after every step.
class collector : public master::observer {
public:
    trace t;
    void started(const master::execution& ex) override { take(ex); }
    void stepped(const master::execution& ex) override { take(ex); }

private:
    void take(const master::execution& ex)
    {
        std::vector<std::string> row;
        for (const auto& p : ex.probes()) {
            std::string s;
            ex.format(p, s);
            row.push_back(s);
        }
        t.rows.push_back(std::move(row));
    }
};

trace run(const std::filesystem::path& ssd, master::execution_options opt = {})
{
    auto sys = ssp::load_system_structure(ssd);
    master::execution ex(sys, std::move(opt));
    collector c;
    master::observer* obs[] = {&c};
    master::run_to_end(ex, obs);
    return c.t;
}

ssd_builder chain()
{
    ssd_builder b;
    b.component("clock", "clock").component("gain", "gain", 1, {{"k", "2"}}).component("integ", "integrator");
    b.connect("clock.time", "gain.u").connect("gain.y", "integ.u");
    b.stop = 1.0;
    b.base_step = "0.01";
    return b;
}

} // namespace

TEST(Execution, ChainReproducesAnalyticJacobiResult)
{
    temp_dir d;
    auto ssd = chain().write(d);
    auto sys = ssp::load_system_structure(ssd);
    master::execution_options opt;
    opt.threads = 1;
    master::execution ex(sys, opt);
    const auto x = ex.add_probe("integ.x");
    ex.initialize();
    const double h = 0.01;
    for (int n = 1; n <= 100; ++n) {
        ex.step();
        // Jacobi: every FMU sees the others' outputs of the previous communication point,
        // so x_n = h^2 (n-1)(n-2), which tends to t^2.
        EXPECT_NEAR(ex.real(x), h * h * (n - 1) * (n - 2), 1e-12) << "step " << n;
    }
    EXPECT_TRUE(ex.finished());
    EXPECT_NEAR(to_seconds(ex.time()), 1.0, 1e-12);
    ex.terminate();
}

TEST(Execution, ChainReproducesAnalyticGaussSeidelResult)
{
    temp_dir d;
    auto ssd = chain().write(d);
    auto sys = ssp::load_system_structure(ssd);
    master::execution_options opt;
    opt.algorithm = "gauss-seidel";
    master::execution ex(sys, opt);
    const auto x = ex.add_probe("integ.x");
    ex.initialize();
    const double h = 0.01;
    for (int n = 1; n <= 100; ++n) {
        ex.step();
        // Gauss-Seidel in connection order: clock, gain, integrator each see this step's values: x_n = h^2 n(n+1).
        EXPECT_NEAR(ex.real(x), h * h * n * (n + 1), 1e-12) << "step " << n;
    }
    ex.terminate();
}

TEST(Execution, GaussSeidelOrderFollowsConnectionsNotDeclaration)
{
    temp_dir d;
    ssd_builder b;
    // Declared backwards: the order must still be clock → gain → integ.
    b.component("integ", "integrator").component("gain", "gain", 1, {{"k", "2"}}).component("clock", "clock");
    b.connect("clock.time", "gain.u").connect("gain.y", "integ.u");
    auto sys = ssp::load_system_structure(b.write(d));
    master::execution_options opt;
    opt.algorithm = "gauss-seidel";
    master::execution ex(sys, opt);
    ASSERT_EQ(ex.model().gs_order.size(), 3u);
    EXPECT_EQ(ex.model().slaves[ex.model().gs_order[0]].name, "clock");
    EXPECT_EQ(ex.model().slaves[ex.model().gs_order[2]].name, "integ");
}

TEST(Execution, LinearTransformationAppliesFactorAndOffset)
{
    temp_dir d;
    ssd_builder b;
    b.component("clock", "clock").component("integ", "integrator");
    b.connect("clock.time", "integ.u", std::make_pair(3.0, 0.5));
    b.stop = 0.1;
    auto sys = ssp::load_system_structure(b.write(d));
    master::execution ex(sys, {});
    const auto x = ex.add_probe("integ.x");
    ex.initialize();
    double expect = 0;
    for (int n = 0; n < 10; ++n) {
        expect += 0.01 * (3.0 * (0.01 * n) + 0.5); // u = 3 t + 0.5, held over each step
        ex.step();
        EXPECT_NEAR(ex.real(x), expect, 1e-12);
    }
}

TEST(Execution, StartValuesFromSspAndParamOverride)
{
    temp_dir d;
    ssd_builder b;
    b.component("integ", "integrator", 1, {{"x0", "5"}});
    b.stop = 0.05;
    auto ssd = b.write(d);
    {
        auto sys = ssp::load_system_structure(ssd);
        master::execution ex(sys, {});
        const auto x = ex.add_probe("integ.x");
        ex.initialize();
        EXPECT_DOUBLE_EQ(ex.real(x), 5.0);
    }
    {
        auto sys = ssp::load_system_structure(ssd);
        master::execution_options opt;
        opt.parameters = {"integ.x0=7.5", "integ.u=2"};
        master::execution ex(sys, opt);
        const auto x = ex.add_probe("integ.x");
        ex.initialize();
        EXPECT_DOUBLE_EQ(ex.real(x), 7.5);
        ex.step();
        EXPECT_NEAR(ex.real(x), 7.5 + 0.02, 1e-12);
    }
}

TEST(Execution, AllFourTypesTravelAlongConnections)
{
    temp_dir d;
    ssd_builder b;
    b.component("a", "counter").component("b", "counter");
    b.connect("a.count", "b.inc").connect("a.odd", "b.enable").connect("a.label", "b.prefix");
    b.stop = 0.05;
    auto sys = ssp::load_system_structure(b.write(d));
    master::execution_options opt;
    opt.algorithm = "gauss-seidel";
    master::execution ex(sys, opt);
    const auto bcount = ex.add_probe("b.count");
    const auto blabel = ex.add_probe("b.label");
    const auto aodd = ex.add_probe("a.odd");
    ex.initialize();
    // Gauss-Seidel: a steps first (count 1, 2, 3, ...); b adds a.count when a.odd.
    int expect = 0;
    for (int n = 1; n <= 5; ++n) {
        ex.step();
        if (n % 2 == 1) expect += n;
        EXPECT_EQ(ex.integer(bcount), expect) << n;
        EXPECT_EQ(ex.boolean(aodd), n % 2 == 1);
        EXPECT_EQ(ex.string(blabel), "n=" + std::to_string(n) + std::to_string(expect));
    }
}

namespace {
/// clock.time into an integrator ("integrator" or "async_integrator") that steps every 5 base steps of 10 ms, 0.2 s.
ssp::system_structure clock_into_slow_integrator(const temp_dir& d, const std::string& type)
{
    ssd_builder b;
    b.component("clock", "clock").component("slow", type, 5);
    b.connect("clock.time", "slow.u");
    b.stop = 0.2;
    return ssp::load_system_structure(b.write(d));
}

/// What that integrator shows after base step k: it stepped at k = 0, 5, 10, 15 over 5h with u = t_k, and a step's
/// result shows from the end of that step on.
double slow_integral_after(int k, double h)
{
    const int done = k / 5; // completed slow steps
    double x = 0;
    for (int j = 0; j < done; ++j) x += 5 * h * (5 * j * h);
    return x;
}
} // namespace

TEST(Execution, MultiRatePublishesAtTheEndOfTheSlowStep)
{
    temp_dir d;
    auto sys = clock_into_slow_integrator(d, "integrator");
    master::execution ex(sys, {});
    const auto x = ex.add_probe("slow.x");
    ex.initialize();
    const double h = 0.01;
    for (int k = 1; k <= 20; ++k) {
        ex.step();
        EXPECT_NEAR(ex.real(x), slow_integral_after(k, h), 1e-12) << "k=" << k;
    }
    EXPECT_EQ(ex.model().slaves[1].stats.steps, 4u);
    EXPECT_EQ(ex.model().slaves[0].stats.steps, 20u);
}

TEST(Execution, ASlowAsynchronousStepRunsOnAcrossBaseStepsAndPublishesAtItsEnd)
{
    temp_dir d;
    auto sys = clock_into_slow_integrator(d, "async_integrator");
    master::execution ex(sys, {});
    const auto x = ex.add_probe("slow.x");
    ex.initialize();
    const auto& slow = *ex.model().slaves[1].fmu;
    ASSERT_TRUE(slow.asynchronous());
    const double h = 0.01;
    for (int k = 1; k <= 20; ++k) {
        ex.step();
        // started at k-1 = 0, 5, 10, 15; collected in the base step before its result is published (k = 5, 10, ...):
        // in between the master has not waited for it
        EXPECT_EQ(slow.step_pending(), k % 5 != 0) << "k=" << k;
        EXPECT_NEAR(ex.real(x), slow_integral_after(k, h), 1e-12) << "k=" << k;
    }
    EXPECT_EQ(ex.model().slaves[1].stats.steps, 4u);
}

namespace {
ssd_builder wide_system()
{
    // Eight independent chains plus cross links, synchronous and asynchronous FMUs mixed.
    ssd_builder b;
    for (int i = 0; i < 8; ++i) {
        const std::string n = std::to_string(i);
        b.component("clock" + n, "clock");
        b.component("gain" + n, "gain", 1, {{"k", std::to_string(0.5 + i)}});
        b.component("int" + n, i % 2 ? "async_integrator" : "integrator", 1 + i % 3);
        b.component("dq" + n, "dahlquist", 1, {{"k", std::to_string(0.1 * (i + 1))}});
        b.connect("clock" + n + ".time", "gain" + n + ".u");
        b.connect("gain" + n + ".y", "int" + n + ".u");
    }
    b.stop = 0.5;
    b.base_step = "0.002";
    return b;
}
} // namespace

TEST(Execution, JacobiIsBitIdenticalForAnyThreadCount)
{
    temp_dir d;
    auto ssd = wide_system().write(d);
    master::execution_options one;
    one.threads = 1;
    const auto reference = run(ssd, one);
    ASSERT_EQ(reference.rows.size(), 251u);
    for (unsigned threads : {2u, 4u, 7u}) {
        master::execution_options opt;
        opt.threads = threads;
        const auto t = run(ssd, opt);
        ASSERT_EQ(t.rows.size(), reference.rows.size());
        for (std::size_t r = 0; r < t.rows.size(); ++r) ASSERT_EQ(t.rows[r], reference.rows[r]) << "threads " << threads << " row " << r;
    }
}

TEST(Execution, EveryScheduleGivesTheSameResults)
{
    temp_dir d;
    auto ssd = wide_system().write(d);
    master::execution_options one;
    one.threads = 1;
    one.how = master::schedule::inline_all;
    const auto reference = run(ssd, one);
    ASSERT_EQ(reference.rows.size(), 251u);
    for (auto how : {master::schedule::automatic, master::schedule::inline_all, master::schedule::overlapped}) {
        for (unsigned threads : {1u, 2u}) {
            master::execution_options opt;
            opt.threads = threads;
            opt.how = how;
            const auto t = run(ssd, opt);
            ASSERT_EQ(t.rows.size(), reference.rows.size());
            for (std::size_t r = 0; r < t.rows.size(); ++r)
                ASSERT_EQ(t.rows[r], reference.rows[r]) << "schedule " << int(how) << ", threads " << threads << ", row " << r;
        }
    }
}

TEST(Execution, TheScheduleOfEachFmuIsReported)
{
    temp_dir d;
    auto sys = ssp::load_system_structure(wide_system().write(d));
    for (auto how : {master::schedule::automatic, master::schedule::inline_all, master::schedule::overlapped}) {
        master::execution_options opt;
        opt.threads = 2;
        opt.how = how;
        master::execution ex(sys, opt);
        ex.initialize();
        for (int k = 0; k < 30; ++k) ex.step();
        for (std::size_t i = 0; i < ex.model().slaves.size(); ++i) {
            const auto& s = ex.model().slaves[i];
            const std::string_view got = ex.algo().schedule_of(i);
            if (how == master::schedule::overlapped) {
                EXPECT_EQ(got, "overlapped") << s.name;
            } else if (how == master::schedule::inline_all) {
                EXPECT_EQ(got, "inline") << s.name;
            } else if (s.fmu->asynchronous()) {
                EXPECT_EQ(got, "asynchronous") << s.name << ": it answers fmi2Pending";
            } else {
                // By measured cost: steps of microseconds stay inline unless the host stalls the probe steps, so
                // which of the two is not asserted (no timing assertions in tests).
                EXPECT_TRUE(got == "inline" || got == "overlapped") << s.name << ": " << got;
            }
        }
    }
    EXPECT_EQ(master::parse_schedule("auto"), master::schedule::automatic);
    EXPECT_EQ(master::parse_schedule("overlap"), master::schedule::overlapped);
    EXPECT_THROW(master::parse_schedule("parallel"), adas::error);
}

TEST(Execution, AsynchronousFmuGivesTheSameResultAsSynchronous)
{
    temp_dir d;
    ssd_builder s, a;
    s.component("clock", "clock").component("i", "integrator").connect("clock.time", "i.u");
    a.component("clock", "clock").component("i", "async_integrator").connect("clock.time", "i.u");
    s.stop = a.stop = 0.3;
    const auto ts = run(s.write(d, "s.ssd"));
    auto sys = ssp::load_system_structure(a.write(d, "a.ssd"));
    master::execution ex(sys, {});
    EXPECT_TRUE(ex.model().slaves[1].fmu->asynchronous());
    collector c;
    master::observer* obs[] = {&c};
    master::run_to_end(ex, obs);
    EXPECT_EQ(c.t.rows, ts.rows);
}

TEST(Execution, FailingFmuStopsTheRunNamingFmuFunctionAndTime)
{
    temp_dir d;
    ssd_builder b;
    b.component("clock", "clock").component("bad", "failer", 1, {{"fail_at", "0.05"}});
    b.stop = 1.0;
    auto sys = ssp::load_system_structure(b.write(d));
    master::execution ex(sys, {});
    collector c;
    master::observer* obs[] = {&c};
    try {
        master::run_to_end(ex, obs);
        FAIL() << "the run should fail";
    } catch (const error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("bad"), std::string::npos) << m;
        EXPECT_NE(m.find("fmi2DoStep"), std::string::npos) << m;
        EXPECT_NE(m.find("0.05"), std::string::npos) << m;
    }
    // Steps 0..4 completed (t = 0.01 … 0.05), plus the initial row.
    EXPECT_EQ(c.t.rows.size(), 6u);
}

namespace {
std::string construction_error(const ssd_builder& b, master::execution_options opt = {})
{
    temp_dir d;
    try {
        auto sys = ssp::load_system_structure(b.write(d));
        master::execution ex(sys, std::move(opt));
    } catch (const error& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST(Execution, UnknownVariableInConnectionIsReportedWithLine)
{
    ssd_builder b;
    b.component("clock", "clock").component("gain", "gain").connect("clock.tme", "gain.u");
    const auto m = construction_error(b);
    EXPECT_NE(m.find("system.ssd:"), std::string::npos) << m;
    EXPECT_NE(m.find("'tme'"), std::string::npos) << m;
}

TEST(Execution, TypeMismatchIsRefused)
{
    ssd_builder b;
    b.component("c", "counter").component("gain", "gain").connect("c.count", "gain.u");
    const auto m = construction_error(b);
    EXPECT_NE(m.find("type mismatch"), std::string::npos) << m;
    EXPECT_NE(m.find("Integer"), std::string::npos) << m;
}

TEST(Execution, ConnectionMustGoFromOutputToInput)
{
    ssd_builder b;
    b.component("g1", "gain").component("g2", "gain").connect("g1.u", "g2.u");
    EXPECT_NE(construction_error(b).find("not an output"), std::string::npos);
    ssd_builder c;
    c.component("g1", "gain").component("g2", "gain").connect("g1.y", "g2.y");
    EXPECT_NE(construction_error(c).find("not an input"), std::string::npos);
}

TEST(Execution, BadParametersAndPatternsAreReported)
{
    ssd_builder b;
    b.component("g", "gain");
    master::execution_options o1;
    o1.parameters = {"g.nope=1"};
    EXPECT_NE(construction_error(b, o1).find("no variable 'nope'"), std::string::npos);
    master::execution_options o2;
    o2.parameters = {"g.k=abc"};
    EXPECT_NE(construction_error(b, o2).find("not a Real"), std::string::npos);
    master::execution_options o3;
    o3.parameters = {"nodot"};
    EXPECT_NE(construction_error(b, o3).find("component.variable=value"), std::string::npos);
    master::execution_options o4;
    o4.record = {"zzz*"};
    EXPECT_NE(construction_error(b, o4).find("matches no variable"), std::string::npos);
    master::execution_options o5;
    o5.algorithm = "newton";
    EXPECT_NE(construction_error(b, o5).find("unknown master algorithm"), std::string::npos);
}

TEST(Execution, RecordPatternsSelectColumns)
{
    temp_dir d;
    auto sys = ssp::load_system_structure(chain().write(d));
    master::execution_options opt;
    opt.record = {"gain.*", "integ.x"};
    master::execution ex(sys, opt);
    std::vector<std::string> names;
    for (const auto& p : ex.probes()) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"gain.u", "gain.y", "gain.k", "integ.x"}));
}

TEST(Execution, APlusPatternAddsToTheOutputs)
{
    temp_dir d;
    auto sys = ssp::load_system_structure(chain().write(d));
    master::execution_options all;
    master::execution outputs(sys, all);
    std::vector<std::string> names;
    for (const auto& p : outputs.probes()) names.push_back(p.name);
    master::execution_options plus;
    plus.record = {"+gain.k"};
    master::execution ex(sys, plus);
    std::vector<std::string> with_k;
    for (const auto& p : ex.probes()) with_k.push_back(p.name);
    EXPECT_EQ(std::count(with_k.begin(), with_k.end(), "gain.k"), 1);
    EXPECT_EQ(std::count(names.begin(), names.end(), "gain.k"), 0);
    for (const auto& n : names) EXPECT_EQ(std::count(with_k.begin(), with_k.end(), n), 1) << n;
    EXPECT_EQ(with_k.size(), names.size() + 1);
    master::execution_options wrong;
    wrong.record = {"+gain.zzz"};
    ssd_builder b;
    b.component("gain", "gain");
    EXPECT_NE(construction_error(b, wrong).find("matches no variable"), std::string::npos);
}

TEST(Execution, AnExternalInputIsSetBetweenStepsAndReachesTheFmu)
{
    temp_dir d;
    ssd_builder b;
    b.component("clock", "clock").component("gain", "gain", 1, {{"k", "3"}}).component("g2", "gain");
    b.connect("clock.time", "g2.u");
    b.stop = 0.1;
    const auto sys = ssp::load_system_structure(b.write(d));
    master::execution ex(sys, {});
    EXPECT_THROW(ex.add_external_input("g2.u"), error);     // the end of a connection
    EXPECT_THROW(ex.add_external_input("gain.y"), error);   // an output
    EXPECT_THROW(ex.add_external_input("gain.nope"), error);
    const auto u = ex.add_external_input("gain.u");
    const auto y = ex.add_probe("gain.y");
    struct setter : master::observer {
        master::execution* ex;
        master::external_input in;
        master::probe y;
        std::vector<double> seen;
        void stepped(const master::execution& e) override
        {
            seen.push_back(e.real(y));
            ex->set_external(in, static_cast<double>(e.steps())); // u = the steps done; y = 3 u one step later
        }
    } obs;
    obs.ex = &ex;
    obs.in = u;
    obs.y = y;
    master::observer* list[] = {&obs};
    master::run_to_end(ex, list);
    ASSERT_EQ(obs.seen.size(), 10u);
    EXPECT_EQ(obs.seen[0], 0.0); // the start value of u
    for (std::size_t k = 1; k < obs.seen.size(); ++k) EXPECT_DOUBLE_EQ(obs.seen[k], 3.0 * static_cast<double>(k)) << k;
    EXPECT_THROW(ex.add_external_input("gain.u"), error); // after initialisation
}

TEST(PathRule, APathIsRelativeToTheFileThatNamesIt)
{
    using adas::master::resolve_path_value;
    temp_dir d;
    std::ofstream(d / "city") << "a file named like a built-in name";
    const auto base = d.path();
    EXPECT_EQ(resolve_path_value("adas.Path", "p.json", base), (base / "p.json").string());
    EXPECT_EQ(resolve_path_value("adas.Path", "../x/p.json", base), (base.parent_path() / "x" / "p.json").string());
    EXPECT_EQ(resolve_path_value("adas.Path", "/abs/p.json", base), "/abs/p.json");
    EXPECT_EQ(resolve_path_value("adas.Path", "", base), "");
    // a bare name is a built-in name unless such a file is there
    EXPECT_EQ(resolve_path_value("adas.PathOrName", "country", base), "country");
    std::filesystem::create_directory(d / "car"); // a folder of that name is no file
    EXPECT_EQ(resolve_path_value("adas.PathOrName", "car", base), "car");
    EXPECT_EQ(resolve_path_value("adas.PathOrName", "city", base), (base / "city").string());
    EXPECT_EQ(resolve_path_value("adas.PathOrName", "nets/a.sumocfg", base), (base / "nets" / "a.sumocfg").string());
    // other strings are not paths
    EXPECT_EQ(resolve_path_value("", "p.json", base), "p.json");
    EXPECT_EQ(resolve_path_value("other.Type", "p.json", base), "p.json");
}
