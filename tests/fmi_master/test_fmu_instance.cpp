// FMU instances against the real test FMUs (docs/test-fmus.md): values of every type, steps (also asynchronous),
// error messages, once-only FMUs, missing binaries and FMU state.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "adas/core/error.h"
#include "adas/fmi/fmu_instance.h"

namespace fs = std::filesystem;
using namespace adas;
using namespace adas::fmi;
using namespace std::chrono_literals;

namespace {

fs::path fmu_file(const std::string& name) { return fs::path(ADAS_TEST_FMU_DIR) / (name + ".fmu"); }
fs::path fmu_dir(const std::string& name) { return fs::path(ADAS_TEST_FMU_DIR) / name; }

/// setupExperiment at t = 0 without stop time, then through initialisation.
void initialize(fmu_instance& fmu)
{
    fmu.setup_experiment(sim_time{}, std::nullopt);
    fmu.enter_initialization_mode();
    fmu.exit_initialization_mode();
}

double get_real(fmu_instance& fmu, fmi2ValueReference vr)
{
    double v = 0;
    fmu.get_real(std::array{vr}, std::span(&v, 1));
    return v;
}

void set_real(fmu_instance& fmu, fmi2ValueReference vr, double v) { fmu.set_real(std::array{vr}, std::array{v}); }

/// The message of the adas::error `f` throws, or a test failure.
template <typename F>
std::string error_of(F&& f)
{
    try {
        f();
    } catch (const adas::error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no adas::error thrown";
    return {};
}

#define EXPECT_CONTAINS(text, fragment)                                                                            \
    EXPECT_NE(std::string(text).find(fragment), std::string::npos) << "message: " << (text) << "\nmissing: " << (fragment)

/// A private scratch directory, removed at the end of the test.
struct scratch_dir {
    fs::path path;
    scratch_dir()
    {
        std::string templ = (fs::temp_directory_path() / "adas-test-instance-XXXXXX").string();
        if (!::mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
        path = templ;
    }
    ~scratch_dir()
    {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

/// Collects what an instance logs, instead of printing it.
struct log_capture {
    struct record {
        std::string instance;
        fmi2Status status;
        std::string category, message;
    };
    std::mutex mutex;
    std::vector<record> records;
    log_sink sink()
    {
        return [this](const std::string& i, fmi2Status s, const std::string& c, const std::string& m) {
            std::lock_guard lock(mutex);
            records.push_back({i, s, c, m});
        };
    }
};

} // namespace

TEST(FmuInstance, GainFromZipAndFromDirectory)
{
    for (const fs::path& path : {fmu_file("gain"), fmu_dir("gain")}) {
        SCOPED_TRACE(path.string());
        auto pkg = fmu_package::open(path);
        fmu_instance gain(pkg, "gain1");
        EXPECT_EQ(gain.name(), "gain1");
        EXPECT_FALSE(gain.asynchronous());
        EXPECT_EQ(&gain.package(), pkg.get());
        const scalar_variable* u = gain.description().find("u");
        const scalar_variable* y = gain.description().find("y");
        const scalar_variable* k = gain.description().find("k");
        ASSERT_TRUE(u && y && k);

        gain.setup_experiment(sim_time{}, at_seconds(1.0));
        gain.enter_initialization_mode();
        set_real(gain, k->vr, 2.5);
        set_real(gain, u->vr, 2.0);
        gain.exit_initialization_mode();
        EXPECT_DOUBLE_EQ(get_real(gain, y->vr), 5.0);

        set_real(gain, u->vr, -4.0);
        gain.do_step(sim_time{}, 2ms);
        EXPECT_DOUBLE_EQ(get_real(gain, y->vr), -10.0);
        EXPECT_EQ(gain.time(), sim_time{2ms});
        gain.terminate();
    }
}

TEST(FmuInstance, TwoInstancesOfOneFmuAreIndependent)
{
    auto pkg = fmu_package::open(fmu_file("gain"));
    fmu_instance a(pkg, "a"), b(pkg, "b");
    for (fmu_instance* g : {&a, &b}) {
        g->setup_experiment(sim_time{}, std::nullopt);
        g->enter_initialization_mode();
    }
    set_real(a, 2, 3.0); // k
    set_real(b, 2, 5.0);
    a.exit_initialization_mode();
    b.exit_initialization_mode();
    set_real(a, 0, 1.0); // u
    set_real(b, 0, 1.0);
    a.do_step(sim_time{}, 1ms);
    b.do_step(sim_time{}, 1ms);
    EXPECT_DOUBLE_EQ(get_real(a, 1), 3.0);
    EXPECT_DOUBLE_EQ(get_real(b, 1), 5.0);
}

TEST(FmuInstance, CounterSetsAndGetsAllFourTypes)
{
    auto pkg = fmu_package::open(fmu_file("counter"));
    fmu_instance counter(pkg, "counter");
    const auto& md = counter.description();
    const fmi2ValueReference count = md.find("count")->vr, inc = md.find("inc")->vr, odd = md.find("odd")->vr,
                             enable = md.find("enable")->vr, label = md.find("label")->vr,
                             prefix = md.find("prefix")->vr, time = md.find("time")->vr;
    initialize(counter);

    counter.set_integer(std::array{inc}, std::array{3});
    counter.set_boolean(std::array{enable}, std::array<fmi2Boolean, 1>{fmi2True});
    counter.set_string(std::array{prefix}, std::array<fmi2String, 1>{"count is "});
    const sim_duration h = 20ms;
    sim_time t{};
    for (int i = 0; i < 3; ++i, t += h) counter.do_step(t, h);

    std::array<fmi2Integer, 1> ints{};
    std::array<fmi2Boolean, 1> bools{};
    std::array<std::string, 1> strings;
    counter.get_integer(std::array{count}, ints);
    counter.get_boolean(std::array{odd}, bools);
    counter.get_string(std::array{label}, strings);
    EXPECT_EQ(ints[0], 9);
    EXPECT_EQ(bools[0], fmi2True);
    EXPECT_EQ(strings[0], "count is 9");
    EXPECT_DOUBLE_EQ(get_real(counter, time), 0.06);
    EXPECT_EQ(counter.time(), sim_time{60ms});

    // Disabled: the count holds.
    counter.set_boolean(std::array{enable}, std::array<fmi2Boolean, 1>{fmi2False});
    counter.set_integer(std::array{inc}, std::array{1});
    counter.do_step(t, h);
    counter.get_integer(std::array{count}, ints);
    EXPECT_EQ(ints[0], 9);

    // One value per reference, or a clear error before the FMU is called.
    const std::string msg = error_of([&] { counter.get_integer(std::array{count, inc}, ints); });
    EXPECT_CONTAINS(msg, "FMU 'counter': fmi2GetInteger given 2 value references but 1 values");
    EXPECT_THROW(counter.set_real(std::array<fmi2ValueReference, 1>{time}, std::array{1.0, 2.0}), adas::error);
}

TEST(FmuInstance, IntegratorIntegrates)
{
    auto pkg = fmu_package::open(fmu_dir("integrator"));
    fmu_instance integ(pkg, "integ");
    integ.setup_experiment(sim_time{}, at_seconds(1.0));
    integ.enter_initialization_mode();
    set_real(integ, 2, 1.0); // x0
    integ.exit_initialization_mode();
    EXPECT_DOUBLE_EQ(get_real(integ, 1), 1.0);
    set_real(integ, 0, 2.0); // u
    sim_time t{};
    for (int i = 0; i < 10; ++i, t += 100ms) integ.do_step(t, 100ms);
    EXPECT_NEAR(get_real(integ, 1), 3.0, 1e-12);
    EXPECT_EQ(integ.time(), at_seconds(1.0));
}

TEST(FmuInstance, AsyncIntegratorAnswersPendingAndFinishes)
{
    auto pkg = fmu_package::open(fmu_file("async_integrator"));
    fmu_instance integ(pkg, "async");
    ASSERT_TRUE(integ.asynchronous());
    initialize(integ);
    set_real(integ, 0, 1.0);
    sim_time t{};
    const sim_duration h = 2ms;
    for (int i = 0; i < 500; ++i, t += h) {
        EXPECT_FALSE(integ.start_step(t, h)) << "step " << i << " did not answer fmi2Pending";
        integ.wait_step();
        EXPECT_EQ(integ.time(), t + h);
    }
    EXPECT_NEAR(get_real(integ, 1), 1.0, 1e-9);
    EXPECT_CONTAINS(error_of([&] { integ.wait_step(); }), "wait_step() without a pending step");
    // A step left pending is cancelled by the destructor.
    EXPECT_FALSE(integ.start_step(t, h));
}

TEST(FmuInstance, AsyncFmuStepsSynchronouslyWithoutStepFinished)
{
    auto pkg = fmu_package::open(fmu_file("async_integrator"));
    instance_options options;
    options.allow_async = false;
    fmu_instance integ(pkg, "sync", options);
    EXPECT_FALSE(integ.asynchronous());
    initialize(integ);
    set_real(integ, 0, 1.0);
    EXPECT_TRUE(integ.start_step(sim_time{}, 1ms));
    EXPECT_NEAR(get_real(integ, 1), 1e-3, 1e-15);
}

TEST(FmuInstance, FailerErrorNamesTheFmuFunctionAndTime)
{
    auto pkg = fmu_package::open(fmu_file("failer"));
    log_capture log;
    instance_options options;
    options.sink = log.sink();
    fmu_instance failer(pkg, "failer1", options);
    initialize(failer);
    failer.do_step(sim_time{}, 500ms);
    failer.do_step(sim_time{500ms}, 500ms);
    const std::string msg = error_of([&] { failer.do_step(sim_time{1s}, 500ms); });
    EXPECT_CONTAINS(msg, "FMU 'failer1': fmi2DoStep failed at t=1 s with fmi2Error: failing on purpose at t=1");
    EXPECT_EQ(failer.time(), sim_time{1s});

    std::lock_guard lock(log.mutex);
    ASSERT_FALSE(log.records.empty());
    EXPECT_EQ(log.records.back().instance, "failer1");
    EXPECT_EQ(log.records.back().status, fmi2Error);
    EXPECT_EQ(log.records.back().message, "failing on purpose at t=1");
}

TEST(FmuInstance, FailerDiscardAndFatal)
{
    auto pkg = fmu_package::open(fmu_dir("failer"));
    const fmi2ValueReference fail_at = pkg->description().find("fail_at")->vr;
    const fmi2ValueReference status = pkg->description().find("status")->vr;
    for (fmi2Status s : {fmi2Discard, fmi2Fatal}) {
        SCOPED_TRACE(status_name(s));
        instance_options options;
        options.sink = [](auto&&...) {};
        fmu_instance failer(pkg, "f", options);
        failer.setup_experiment(sim_time{}, std::nullopt);
        failer.enter_initialization_mode();
        set_real(failer, fail_at, 0.25);
        failer.set_integer(std::array{status}, std::array{static_cast<fmi2Integer>(s)});
        failer.exit_initialization_mode();
        failer.do_step(sim_time{}, 250ms);
        const std::string msg = error_of([&] { failer.do_step(sim_time{250ms}, 250ms); });
        EXPECT_CONTAINS(msg, "FMU 'f': fmi2DoStep failed at t=0.25 s with " + std::string(status_name(s)) +
                                 ": failing on purpose at t=0.25");
    }
}

TEST(FmuInstance, MissingSymbolIsNamed)
{
    auto pkg = fmu_package::open(fmu_file("bad_missing_symbol"));
    const std::string msg = error_of([&] { fmu_instance bad(pkg, "bad"); });
    EXPECT_CONTAINS(msg, "FMU 'bad'");
    EXPECT_CONTAINS(msg, "does not export fmi2GetString");
    EXPECT_CONTAINS(msg, (fmu_file("bad_missing_symbol") / "binaries/linux64/bad_missing_symbol.so").string());
    EXPECT_EQ(msg.find(pkg->root().string()), std::string::npos) << "names the temporary directory: " << msg;
}

TEST(FmuInstance, WrongGuidMakesInstantiateFail)
{
    auto pkg = fmu_package::open(fmu_file("bad_guid"));
    instance_options options;
    options.sink = [](auto&&...) {};
    const std::string msg = error_of([&] { fmu_instance bad(pkg, "guidless", options); });
    EXPECT_CONTAINS(msg, "FMU 'guidless': fmi2Instantiate returned NULL");
    EXPECT_CONTAINS(msg, "GUID");
    EXPECT_CONTAINS(msg, "check that the modelDescription GUID matches the binary");
}

TEST(FmuInstance, OnceOnlyFmuRefusesASecondInstance)
{
    auto pkg = fmu_package::open(fmu_file("once_only"));
    {
        fmu_instance first(pkg, "first");
        const std::string msg = error_of([&] { fmu_instance second(pkg, "second"); });
        EXPECT_CONTAINS(msg, "FMU 'second'");
        EXPECT_CONTAINS(msg, "canBeInstantiatedOnlyOncePerProcess");
        EXPECT_CONTAINS(msg, "instance 'first'");
        // Also when the same FMU is opened a second time.
        auto again = fmu_package::open(fmu_dir("once_only"));
        EXPECT_THROW(fmu_instance third(again, "third"), adas::error);
        initialize(first);
    }
    // Once the first is gone, a new one may live.
    fmu_instance next(pkg, "next");
    initialize(next);
}

TEST(FmuInstance, MissingBinaryIsExplained)
{
    scratch_dir dir;
    const fs::path copy = dir.path / "gain";
    fs::copy(fmu_dir("gain"), copy, fs::copy_options::recursive);
    fs::remove(copy / "binaries" / "linux64" / "gain.so");
    auto pkg = fmu_package::open(copy);
    const std::string msg = error_of([&] { fmu_instance gain(pkg, "nobin"); });
    EXPECT_CONTAINS(msg, "FMU 'nobin': binary " + (copy / "binaries/linux64/gain.so").string() +
                             " not found");
    EXPECT_CONTAINS(msg, "it was not built for Linux x86-64");
}

TEST(FmuInstance, DahlquistStateIsSavedAndRestored)
{
    auto pkg = fmu_package::open(fmu_file("dahlquist"));
    fmu_instance d(pkg, "dahlquist");
    const fmi2ValueReference x = d.description().find("x")->vr;
    initialize(d);
    EXPECT_DOUBLE_EQ(get_real(d, x), 1.0);
    const sim_duration h = 100ms;
    sim_time t{};
    for (int i = 0; i < 3; ++i, t += h) d.do_step(t, h);
    const double x3 = get_real(d, x);
    EXPECT_NEAR(x3, 0.9 * 0.9 * 0.9, 1e-12);

    fmi2FMUstate saved = d.get_state();
    ASSERT_NE(saved, nullptr);
    for (int i = 0; i < 4; ++i, t += h) d.do_step(t, h);
    EXPECT_LT(get_real(d, x), x3);
    EXPECT_EQ(d.time(), sim_time{700ms});

    d.set_state(saved);
    EXPECT_DOUBLE_EQ(get_real(d, x), x3);
    EXPECT_EQ(d.time(), sim_time{300ms});
    d.do_step(d.time(), h); // the FMU agrees it is back at 0.3 s
    EXPECT_NEAR(get_real(d, x), x3 * 0.9, 1e-12);

    d.free_state(saved);
    EXPECT_EQ(saved, nullptr);
}

TEST(FmuInstance, StateNeedsCanGetAndSetFmuState)
{
    scratch_dir dir;
    const fs::path copy = dir.path / "gain";
    fs::copy(fmu_dir("gain"), copy, fs::copy_options::recursive);
    std::string md;
    {
        std::ifstream in(copy / "modelDescription.xml");
        md.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string flag = "canGetAndSetFMUstate=\"true\"";
    ASSERT_NE(md.find(flag), std::string::npos);
    md.replace(md.find(flag), flag.size(), "canGetAndSetFMUstate=\"false\"");
    std::ofstream(copy / "modelDescription.xml") << md;

    fmu_instance gain(fmu_package::open(copy), "stateless");
    initialize(gain);
    const std::string msg = error_of([&] { gain.get_state(); });
    EXPECT_CONTAINS(msg, "FMU 'stateless': fmi2GetFMUstate is not available");
    EXPECT_CONTAINS(msg, "canGetAndSetFMUstate");
}

TEST(FmuInstance, LoggingOnDeliversInfoMessages)
{
    auto pkg = fmu_package::open(fmu_file("gain"));
    log_capture log;
    instance_options options;
    options.sink = log.sink();
    options.logging_on = true;
    {
        fmu_instance gain(pkg, "chatty", options);
        initialize(gain);
        // A call in the wrong state: the FMU logs why and answers fmi2Error, which the exception repeats.
        const std::string msg = error_of([&] { gain.setup_experiment(sim_time{}, std::nullopt); });
        EXPECT_CONTAINS(msg, "FMU 'chatty': fmi2SetupExperiment failed at t=0 s with fmi2Error: ");
        std::lock_guard lock(log.mutex);
        ASSERT_FALSE(log.records.empty());
        EXPECT_EQ(log.records.front().instance, "chatty");
        EXPECT_EQ(log.records.front().status, fmi2OK) << "loggingOn: the FMU's info messages reach the sink";
        EXPECT_EQ(log.records.back().status, fmi2Error);
        EXPECT_CONTAINS(msg, log.records.back().message);
    }
    EXPECT_EQ(std::string(status_name(fmi2Pending)), "fmi2Pending");
}
